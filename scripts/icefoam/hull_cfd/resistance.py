"""Water resistance of a hullCalmWater run from its forces function object output
(plot_hull_resistance.py, run_hull.py, grid_study.py and the calm-water test read it here)."""
import json
import math
import os

import numpy as np

from .. import materials
from ..openfoam import read_forces


def ittc(V, L, S, rho=materials.DEFAULT["rho_water"], nu=1e-6):
    """ITTC-1957 friction: (R_F, C_F, Re) of a plate of length L and wetted area S at speed V."""
    Re = V * L / nu
    CF = 0.075 / (math.log10(Re) - 2) ** 2
    return 0.5 * rho * V ** 2 * S * CF, CF, Re


def resistance(case, window=None):
    """Dict: t, R, Rp, Rv (full ship), mean over the last window."""
    t, fx, px, vx = read_forces(case)
    # hydrostatic x-force of the discrete hull at rest (meshInfo.json, from mesh_hull): the
    # forces function object's one-point quadrature of p = -rho g z on warped snapped faces;
    # zero for the exact closed hull and constant under the rigid surge, so it is removed
    f0 = 0.0
    ip = os.path.join(case, "meshInfo.json")
    if os.path.exists(ip):
        f0 = json.load(open(ip)).get("hydrostatic_force_half", [0.0])[0]
    fx, px = fx - f0, px - f0
    R, Rp, Rv = -2 * fx, -2 * px, -2 * vx
    if window is None:
        window = 0.25 * t[-1]
    s = t >= t[-1] - window
    return dict(t=t, R=R, Rp=Rp, Rv=Rv, window=window, hydrostatic_offset_full=-2 * f0,
                mean=float(np.mean(R[s])), mean_p=float(np.mean(Rp[s])), mean_v=float(np.mean(Rv[s])))
