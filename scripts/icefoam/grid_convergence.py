"""Verification of a solution on three systematically refined grids, as ITTC 7.5-03-01-01
(2017) and Celik et al. (2008, J. Fluids Eng. 130, 078001) state it.

S1, S2, S3 are the solution on the fine, medium and coarse grid, r = h2/h1 = h3/h2 the
constant refinement ratio:
  epsilon_21 = S2 - S1, epsilon_32 = S3 - S2, convergence ratio R = epsilon_21 / epsilon_32:
  0 < R < 1 monotonic convergence, -1 < R < 0 oscillatory, |R| >= 1 divergence;
  observed order p = ln(epsilon_32 / epsilon_21) / ln r (monotonic only);
  Richardson extrapolation S_ext = S1 - epsilon_21 / (r^p - 1);
  grid convergence index of the fine grid GCI = Fs |epsilon_21 / S1| / (r^p - 1), Fs = 1.25;
  oscillatory convergence: the uncertainty is half the range of the three, U = (S_U - S_L) / 2
  (ITTC 7.5-03-01-01, Sec. 2.2), here as a fraction of S1.
"""
import math

SAFETY_FACTOR = 1.25   # Fs for three grids (Roache; Celik et al. 2008)


def three_grids(fine, medium, coarse, ratio):
    """Dict: epsilon_21, epsilon_32, R, kind ('monotonic', 'oscillatory', 'divergent'); for a
    monotonic series also p, the extrapolated value and the fine grid's GCI, for an oscillatory
    one its uncertainty (both fractions of S1)."""
    if not ratio > 1:
        raise ValueError("the refinement ratio must be > 1, got %g" % ratio)
    e21, e32 = medium - fine, coarse - medium
    out = dict(epsilon_21=e21, epsilon_32=e32)
    if e32 == 0:
        out.update(R=math.inf if e21 else 0.0, kind="divergent" if e21 else "monotonic")
        return out
    R = e21 / e32
    out["R"] = R
    if 0 < R < 1:
        p = math.log(e32 / e21) / math.log(ratio)
        out.update(kind="monotonic", p=p, extrapolated=fine - e21 / (ratio ** p - 1),
                   gci_fine=SAFETY_FACTOR * abs(e21 / fine) / (ratio ** p - 1))
    elif R == 0:
        out.update(kind="monotonic", p=math.inf, extrapolated=fine, gci_fine=0.0)
    elif -1 < R < 0:
        out.update(kind="oscillatory",
                   oscillation_uncertainty=0.5 * (max(fine, medium, coarse) - min(fine, medium, coarse)) / abs(fine))
    else:
        out["kind"] = "divergent"
    return out
