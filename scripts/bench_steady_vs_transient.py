#!/usr/bin/python3
"""Steady double body against the VOF transient on the same mesh (issue 5, item 5).

    scripts/bench_steady_vs_transient.py [--cell-size 2] [--speed-kn 5] [--surface-aspect A] [--out DIR]

Meshes the make_hull hull twice (mesh_hull, and mesh_hull --double-body: the same cells
below z = 0), runs the transient (run_hull --ramp 30 --end 40 --max-co 0.5, 40 s = the plateau
at 5 kn on h = 2 m, docs/reference/hull_cfd.md) and the steady double body, each serially and on 2 ranks,
and prints a table: wall time, cell-steps per s, R (pressure, viscous) of the steady run
against the transient's mean over its last 5 s, and the near-surface velocity of the two
fields in the ship frame (|U_steady - U_transient| / V, rms over the water cells within 60 m
behind, 30 m ahead and 30 m beside the hull, in bands of depth; and the mean surge disturbance
u + V of the top cell layer ahead of, beside and behind the hull, and of the water in the top metre
one breadth ahead of the stem: x_stem < x < x_stem + B, y < B/2, the target of issue 18). Writes
DIR/steady_vs_transient.json; --compare-only redoes the comparison of the runs in DIR.
"""
import argparse
import json
import os
import subprocess

import numpy as np

from icefoam import paths
from icefoam.case import KNOT
from icefoam.hull_cfd import mesh, resistance
from icefoam.openfoam import cell_centres, read_internal_field


DEPTH_BANDS = ((-2, 0), (-4, -2), (-8, -4), (-16, -8))    # m; h = 2 m cells: one to four layers


def run(args):
    print("+", " ".join(args), flush=True)
    subprocess.run(args, check=True)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--cell-size", type=float, default=2.0)
    ap.add_argument("--speed-kn", type=float, default=5.0)
    ap.add_argument("--end", type=float, default=40.0, help="transient end time [s] (default 40)")
    ap.add_argument("--surface-aspect", type=int, default=mesh.SURFACE_ASPECT,
                    help=f"mesh_hull --surface-aspect (default {mesh.SURFACE_ASPECT}, mesh_hull's)")
    ap.add_argument("--out", default="steady_vs_transient")
    ap.add_argument("--compare-only", action="store_true", help="compare the runs already in --out")
    a = ap.parse_args()
    out = os.path.abspath(a.out)
    os.makedirs(out, exist_ok=True)
    stl, vof, dbody = (os.path.join(out, n) for n in ("hull.stl", "transient", "steady"))
    if a.compare_only:
        rows = json.load(open(os.path.join(out, "steady_vs_transient.json")))["runs"]
    else:
        rows = run_all(a, stl, vof, dbody)
    compare(a, out, rows, vof, dbody)


def run_all(a, stl, vof, dbody):
    run([os.path.join(paths.SCRIPTS, "make_hull.py"), "--out", stl])
    for case, extra in ((vof, []), (dbody, ["--double-body"])):
        run([os.path.join(paths.SCRIPTS, "mesh_hull.py"), "--stl", stl, "--cell-size", str(a.cell_size), "--case", case,
             "--force", "--surface-aspect", str(a.surface_aspect)] + extra)
    rows = {}
    for np_ in (1, 2):
        run([os.path.join(paths.SCRIPTS, "run_hull.py"), "--case", vof, "--speed-kn", str(a.speed_kn), "--ramp", "30",
             "--end", str(a.end), "--max-co", "0.5", "--np", str(np_)])
        r = resistance.resistance(vof, 5.0)
        rows[f"transient np {np_}"] = dict(json.load(open(os.path.join(vof, "runInfo.json"))),
                                           R=r["mean"], R_pressure=r["mean_p"], R_viscous=r["mean_v"])
        run([os.path.join(paths.SCRIPTS, "run_hull.py"), "--case", dbody, "--speed-kn", str(a.speed_kn), "--np", str(np_)])
        rows[f"steady np {np_}"] = json.load(open(os.path.join(dbody, "runInfo.json")))
    return rows


def compare(a, out, rows, vof, dbody):
    V = a.speed_kn * KNOT
    Cv, Cs = cell_centres(vof), cell_centres(dbody)
    index = {tuple(np.round(c, 3)): i for i, c in enumerate(Cv)}
    match = np.array([index[tuple(np.round(c, 3))] for c in Cs])    # subsetMesh keeps the cells
    Uv = read_internal_field(os.path.join(vof, "%g" % a.end, "U"))[match] - np.array([V, 0.0, 0.0])
    last = max((d for d in os.listdir(dbody) if d.isdigit() and int(d) > 0), key=int)
    Us = read_internal_field(os.path.join(dbody, last, "U"))
    lo, hi = json.load(open(os.path.join(vof, "meshInfo.json")))["hull_bbox"]
    box = (Cs[:, 0] > lo[0] - 60) & (Cs[:, 0] < hi[0] + 30) & (Cs[:, 1] < hi[1] + 30)
    uinf = np.array([-V, 0.0, 0.0])
    bands = []
    for z0, z1 in DEPTH_BANDS:
        s = box & (Cs[:, 2] > z0 - 0.01) & (Cs[:, 2] < z1 - 0.01)
        rms = lambda d: float(np.sqrt(np.mean(np.sum(d ** 2, axis=1))) / V)   # noqa: E731
        bands.append(dict(z=[z0, z1], cells=int(s.sum()), difference=rms(Us[s] - Uv[s]),
                          disturbance_transient=rms(Uv[s] - uinf), disturbance_steady=rms(Us[s] - uinf)))
    top = Cs[:, 2] > DEPTH_BANDS[0][0] - 0.01
    near = Cs[:, 1] < hi[1] + 30
    B = 2 * hi[1]
    regions = []
    for name, s in (("ahead, 0-30 m", (Cs[:, 0] > hi[0]) & (Cs[:, 0] < hi[0] + 30) & top & near),
                    ("beside", (Cs[:, 0] >= lo[0]) & (Cs[:, 0] <= hi[0]) & top & near),
                    ("behind, 0-60 m", (Cs[:, 0] < lo[0]) & (Cs[:, 0] > lo[0] - 60) & top & near),
                    ("top metre, one breadth ahead", (Cs[:, 0] > hi[0]) & (Cs[:, 0] < hi[0] + B)
                     & (Cs[:, 1] < B / 2) & (Cs[:, 2] > -1))):
        if not s.any():
            continue
        regions.append(dict(region=name, cells=int(s.sum()), surge_transient=float(np.mean(Uv[s, 0]) / V + 1),
                            surge_steady=float(np.mean(Us[s, 0]) / V + 1)))
    result = dict(cell_size=a.cell_size, surface_aspect=a.surface_aspect, speed_kn=a.speed_kn, transient_end=a.end,
                  runs=rows, near_surface=bands, top_layer=regions)
    with open(os.path.join(out, "steady_vs_transient.json"), "w") as f:
        json.dump(result, f, indent=1)

    ref = rows["transient np 1"]
    print(f"\nh = {a.cell_size:g} m, surface aspect {a.surface_aspect}, {a.speed_kn:g} kn; transient R = mean over {a.end - 5:g}-{a.end:g} s")
    print("| run | cells | steps | wall | cell-steps per s | R | pressure | viscous | R / transient |")
    print("|---|---|---|---|---|---|---|---|---|")
    for name, r in rows.items():
        print(f"| {name} | {r['cells']} | {r['steps']} | {r['solver_wall_s']:.0f} s | {r['cell_steps_per_s']:.3g} | "
              f"{r['R'] / 1e3:.2f} kN | {r['R_pressure'] / 1e3:.2f} | {r['R_viscous'] / 1e3:.2f} | "
              f"{r['R'] / ref['R']:.3f} |")
    print("\n| depth | cells | rms |U_steady - U_transient| / V | rms disturbance / V, transient | steady |")
    print("|---|---|---|---|---|")
    for b in bands:
        print(f"| {b['z'][0]:g} to {b['z'][1]:g} m | {b['cells']} | {b['difference']:.3f} | "
              f"{b['disturbance_transient']:.3f} | {b['disturbance_steady']:.3f} |")
    print(f"\n| top cell layer ({DEPTH_BANDS[0][0]:g} to 0 m), y < half-breadth + 30 m (the last: see above) | cells | "
          "mean (u + V) / V, transient | steady |")
    print("|---|---|---|---|")
    for g in regions:
        print(f"| {g['region']} | {g['cells']} | {g['surge_transient']:+.3f} | {g['surge_steady']:+.3f} |")


if __name__ == "__main__":
    main()
