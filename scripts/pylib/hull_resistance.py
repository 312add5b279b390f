"""Water resistance of a hullCalmWater run from its forces function object output
(scripts/cfd/plot_resistance, run_hull, grid_study and the calm-water test read it here)."""
import glob
import json
import math
import os
import re

import numpy as np


def read_forces(case):
    """(t, total_x, pressure_x, viscous_x) of the half-domain hull, sorted, restarts merged."""
    files = sorted(glob.glob(os.path.join(case, "postProcessing", "forces", "*", "force*.dat")),
                   key=lambda p: float(os.path.basename(os.path.dirname(p))))
    if not files:
        raise SystemExit(f"no postProcessing/forces/*/force.dat in {case}: has the case run?")
    rows = {}
    for fn in files:
        with open(fn) as f:
            for line in f:
                if line.startswith("#") or not line.strip():
                    continue
                v = line.replace("(", " ").replace(")", " ").split()
                rows[float(v[0])] = [float(v[1]), float(v[4]), float(v[7])]
    t = np.array(sorted(rows))
    F = np.array([rows[k] for k in t])
    return t, F[:, 0], F[:, 1], F[:, 2]


def case_params(case):
    p = {}
    with open(os.path.join(case, "system", "caseParameters")) as f:
        for m in re.finditer(r"^(\w+)\s+([-0-9.eE+]+);", f.read(), re.M):
            p[m.group(1)] = float(m.group(2))
    return p


def ittc(V, L, S, rho=1025.0, nu=1e-6):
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
