#!/usr/bin/python3
"""Grid study of the calm-water resistance (Ni et al. 2020, Table 2 style).

    scripts/grid_study.py --stl hull.stl --sizes 4 2.83 2 --speed-kn 5 --max-co 0.5 [--np 2] [--out DIR]
    scripts/grid_study.py --stl hull.stl --sizes 4 2.83 2 1.41 1 --double-body [--out DIR]

For each basic size h: scripts/mesh_hull.py, scripts/run_hull.py, mean resistance
over the last --window s (default last quarter; --double-body: the converged steady R).
Writes DIR/grid_study.csv and prints a table: h, cells, R, deviation from the finest mesh,
wall time, wall s per simulated s (--double-body: SIMPLE iterations); then, for every three
sizes of one refinement ratio (within 2 %), the ITTC verification of R and its
pressure and viscous parts (icefoam.grid_convergence: convergence ratio, order, Richardson
extrapolation, GCI of the finest of the three), also in DIR/grid_convergence.json.
"""
import argparse
import itertools
import json
import os
import subprocess

from icefoam import grid_convergence, paths
from icefoam.hull_cfd import resistance

ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
ap.add_argument("--stl", required=True)
ap.add_argument("--sizes", type=float, nargs="+", required=True, help="basic cell sizes h [m], 3 or more")
ap.add_argument("--speed-kn", type=float, default=5.0)
ap.add_argument("--ramp", type=float, default=30.0, help="ramp from rest [s] (default 30: a 10 s ramp leaves a slow swing past 60 s, docs/reference/hull_cfd.md)")
ap.add_argument("--end", type=float, default=100.0, help="end time [s] (default 100)")
ap.add_argument("--window", type=float, default=None)
ap.add_argument("--np", type=int, default=1)
ap.add_argument("--max-co", type=float, default=None, help="max Courant number (default: run_hull's)")
ap.add_argument("--double-body", action="store_true", help="the steady double body (mesh_hull --double-body)")
ap.add_argument("--out", default="grid_study")
ap.add_argument("--report-only", action="store_true", help="redo the tables from the cases already in --out")
a = ap.parse_args()
os.makedirs(a.out, exist_ok=True)


def measured(case, h):
    """The table's row of a case that has run: R, its parts, cells, wall time, iterations or
    wall s per simulated s."""
    run = json.load(open(os.path.join(case, "runInfo.json")))
    if a.double_body:
        return dict(h=h, cells=run["cells"], R=run["R"], Rp=run["R_pressure"], Rv=run["R_viscous"],
                    wall_s=run["solver_wall_s"], per=run["steps"])
    r = resistance.resistance(case, a.window)
    return dict(h=h, cells=run["cells"], R=r["mean"], Rp=r["mean_p"], Rv=r["mean_v"],
                wall_s=run["solver_wall_s"], per=run["wall_s_per_sim_s"])


rows = []
for h in sorted(a.sizes, reverse=True):
    case = os.path.join(a.out, f"h{h:g}")
    if not a.report_only:
        subprocess.run([os.path.join(paths.SCRIPTS, "mesh_hull.py"), "--stl", a.stl, "--cell-size", str(h),
                        "--case", case, "--force"] + (["--double-body"] if a.double_body else []), check=True)
        runh = [os.path.join(paths.SCRIPTS, "run_hull.py"), "--case", case, "--speed-kn", str(a.speed_kn),
                "--np", str(a.np), "--no-reconstruct"]
        if not a.double_body:
            runh += ["--ramp", str(a.ramp), "--end", str(a.end)] + (["--max-co", str(a.max_co)] if a.max_co else [])
        subprocess.run(runh, check=True)
    rows.append(measured(case, h))
fin = rows[-1]["R"]
with open(os.path.join(a.out, "grid_study.csv"), "w") as f:
    per = "iterations" if a.double_body else "wall_s_per_sim_s"
    f.write(f"h_m,cells,R_N,R_pressure_N,R_viscous_N,deviation_from_finest,wall_s,{per}\n")
    print(f"{'h [m]':>6} {'cells':>8} {'R [kN]':>8} {'dev':>7} {'wall [s]':>9} {'iter' if a.double_body else 's/sim s':>8}")
    for r in rows:
        dev = (r["R"] - fin) / abs(fin)
        f.write(f"{r['h']:g},{r['cells']},{r['R']:.6g},{r['Rp']:.6g},{r['Rv']:.6g},{dev:.4f},{r['wall_s']},{r['per']}\n")
        print(f"{r['h']:6g} {r['cells']:8d} {r['R'] / 1e3:8.1f} {dev * 100:6.1f}% {r['wall_s']:9.0f} {r['per']:8.4g}")
triples = []
for coarse, medium, fine in itertools.combinations(rows, 3):     # rows go from coarse to fine
    r21, r32 = medium["h"] / fine["h"], coarse["h"] / medium["h"]
    if abs(r21 / r32 - 1) > 0.02:
        continue
    for key, name in (("R", "total"), ("Rp", "pressure"), ("Rv", "viscous")):
        v = grid_convergence.three_grids(fine[key], medium[key], coarse[key], 0.5 * (r21 + r32))
        triples.append(dict(h=[fine["h"], medium["h"], coarse["h"]], part=name, **v))
with open(os.path.join(a.out, "grid_convergence.json"), "w") as f:
    json.dump(triples, f, indent=1)
print(f"\n{'grids h [m]':>16} {'part':>9} {'R':>7} {'kind':>12} {'p':>6} {'extrapolated [kN]':>18} {'GCI fine':>9} "
      f"{'U (oscill.)':>11}")
for t in triples:
    nan = float("nan")
    print(f"{'/'.join('%g' % h for h in t['h']):>16} {t['part']:>9} {t['R']:7.3f} {t['kind']:>12} "
          f"{t.get('p', nan):6.2f} {t.get('extrapolated', nan) / 1e3:18.2f} {100 * t.get('gci_fine', nan):8.2f}% "
          f"{100 * t.get('oscillation_uncertainty', nan):10.2f}%")
