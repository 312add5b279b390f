"""Spurious currents of a hullCalmWater case run at rest (scripts/run_hull.py --speed-kn 0).

    scripts/rest_check.py --case run/h4 [--time 10] [--json out.json]

Reads C (writeCellCentres, run here if missing), U, alpha.water, p of the given (default
latest) time and prints: max |U| in water (alpha > 0.5) and in air, rms in water, max |U| in
water farther than 20 m from the hull bounding box, where the water maximum sits, the
largest |z| of a mixed cell (0.01 < alpha < 0.99), the water volume change, and the
hydrostatic error |p + rho g z| / (rho g |z|) in deep water (z < -2h, > 20 m from the hull).
"""
import argparse
import json
import os
import subprocess

import numpy as np

from .. import materials, paths
from ..openfoam import read_internal_field

ENV = paths.OPENFOAM_ENV
RHO, G = materials.DEFAULT["rho_water"], materials.DEFAULT["gravity"]


def times(case):
    out = []
    for d in os.listdir(case):
        try:
            out.append((float(d), d))
        except ValueError:
            pass
    return sorted(out)


def analyse(case, tname=None):
    ts = times(case)
    if tname is None:
        tname = ts[-1][1]
    c0 = ts[0][1]
    if not os.path.exists(os.path.join(case, c0, "C")):
        with open(os.path.join(case, "log.writeCellCentres"), "w") as f:
            subprocess.run(["bash", "-c", f'. "{ENV}" && postProcess -func writeCellCentres -time {c0}'],
                           cwd=case, stdout=f, stderr=subprocess.STDOUT, check=True)
    C = read_internal_field(os.path.join(case, c0, "C"))
    n = len(C)
    U = read_internal_field(os.path.join(case, tname, "U"))
    m = np.linalg.norm(U, axis=1) if U.ndim == 2 else np.full(n, np.linalg.norm(U))
    a = read_internal_field(os.path.join(case, tname, "alpha.water"))
    a = a if a.ndim else np.full(n, float(a))
    info = json.load(open(os.path.join(case, "meshInfo.json")))
    lo, hi = info["hull_bbox"]
    h = info["cell_size"]
    dx = np.maximum(0, np.maximum(C[:, 0] - hi[0], lo[0] - C[:, 0]))
    dy = np.maximum(0, C[:, 1] - hi[1])
    dz = np.maximum(0, lo[2] - C[:, 2])
    dist = np.sqrt(dx ** 2 + dy ** 2 + dz ** 2)
    water = a > 0.5
    far = water & (dist > 20)
    mixed = (a > 0.01) & (a < 0.99)
    iw = np.argmax(np.where(water, m, -1))
    r = dict(case=case, time=float(tname), cells=n,
             u_water_max=float(m[water].max()), u_water_rms=float(np.sqrt(np.mean(m[water] ** 2))),
             u_far_max=float(m[far].max()) if far.any() else 0.0,
             u_air_max=float(m[~water].max()) if (~water).any() else 0.0,
             at=[round(float(v), 2) for v in C[iw]],
             mixed_cells=int(mixed.sum()), mixed_zmax=float(np.max(np.abs(C[mixed, 2]))) if mixed.any() else 0.0)
    pp = os.path.join(case, tname, "p")
    if os.path.exists(pp):
        p = read_internal_field(pp)
        deep = water & (C[:, 2] < -2 * h) & (dist > 20)
        ph = -RHO * G * C[deep, 2]
        r["p_hydro_err"] = float(np.max(np.abs(p[deep] - ph) / ph)) if deep.any() else 0.0
    vf = os.path.join(case, "postProcessing", "waterVolume", "0", "volFieldValue.dat")
    if os.path.exists(vf):
        vol = np.loadtxt(vf)
        r["volume_rel_change"] = float(np.max(np.abs(vol[:, 1] - vol[0, 1])) / vol[0, 1])
    return r


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--case", required=True)
    ap.add_argument("--time", default=None, help="time directory (default latest)")
    ap.add_argument("--json", default=None)
    a = ap.parse_args(argv)
    r = analyse(os.path.abspath(a.case), a.time)
    print(json.dumps(r))
    if a.json:
        with open(a.json, "w") as f:
            json.dump(r, f, indent=1)
