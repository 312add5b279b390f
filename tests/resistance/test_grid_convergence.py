#!/usr/bin/python3
"""The three-grid verification (icefoam.grid_convergence) on series whose answer is known:
S(h) = S0 + C h^p on h = 1, sqrt(2), 2 returns p and S0 (to round-off), and its GCI is Fs times
the fine grid's true relative error |S1 - S0| / S1; an alternating series is oscillatory (its
uncertainty half the range of the three), one
whose differences grow with refinement divergent; a ratio of 1 is refused.
Usage: test_grid_convergence.py"""
import math

from icefoam import grid_convergence as gc
from icefoam import testing

r = math.sqrt(2)
for p in (1.0, 2.0, 0.7):
    S = [100.0 + 5.0 * h ** p for h in (1.0, r, 2.0)]
    v = gc.three_grids(*S, r)
    gci = gc.SAFETY_FACTOR * abs(S[0] - 100.0) / S[0]
    testing.check(v["kind"] == "monotonic" and abs(v["p"] - p) < 1e-9 and abs(v["extrapolated"] - 100.0) < 1e-9
                  and abs(v["gci_fine"] - gci) < 1e-12,
                  "S0 + C h^%g: order, S0 and GCI recovered" % p,
                  "p %.12g, S_ext %.12g, GCI %.4g" % (v["p"], v["extrapolated"], v["gci_fine"]))
v = gc.three_grids(1.0, 1.2, 0.9, r)
testing.check(v["kind"] == "oscillatory" and "p" not in v and abs(v["oscillation_uncertainty"] - 0.15) < 1e-12,
              "an alternating series is oscillatory, its uncertainty half its range", "R %.3f" % v["R"])
v = gc.three_grids(1.0, 1.5, 1.6, r)
testing.check(v["kind"] == "divergent", "a series whose differences grow with refinement diverges", "R %.3f" % v["R"])
try:
    gc.three_grids(1.0, 1.1, 1.2, 1.0)
    testing.check(False, "a refinement ratio of 1 is refused")
except ValueError as e:
    testing.check("> 1" in str(e), "a refinement ratio of 1 is refused", str(e))
testing.finish()
