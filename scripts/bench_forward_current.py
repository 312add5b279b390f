#!/usr/bin/python3
"""The current ahead of the bow in the VOF transient: one-factor experiments (issue 18, item 4).

    scripts/bench_forward_current.py [--cell-size 4] [--variants base air_x10 ...] [--out DIR] [--report-only]

Meshes the make_hull hull (mesh_hull --cell-size H, once per set of mesh options the variants
name), copies the mesh per variant, changes the one thing the variant names in the copy's
dictionaries, runs it (run_hull --speed-kn 5
--ramp 30 --end 60 --write-interval 2, serial) and measures, at every write, in the earth frame:
  water: the mean u / V of the water cells (alpha > 0.5) with -h < z < 0 (the top cell layer of
         cubes, four of flat cells) 0-30 m ahead of the hull's bounding box and within 30 m of
         its side;
  air:   the mean (and largest) u / V of the air cells (alpha < 0.01) with 0 < z < 2h there;
  mixed: the share of cells within 2h of z = 0, from 50 m behind the hull to 50 m ahead, with
         0.01 < alpha < 0.99 (the interface's smearing).
The variants (VARIANTS) are the candidate causes of docs/open_items.md item 5, each a change of
one setting. Writes DIR/forward_current.json and the section "forward current" of
docs/validation/steady_vs_transient.md; --report-only redoes both from the runs in DIR.
"""
import argparse
import json
import os
import re
import shutil
import subprocess
import sys

import numpy as np

from icefoam import paths, report
from icefoam.case import KNOT
from icefoam.hull_cfd import resistance
from icefoam.openfoam import cell_centres, read_internal_field

PAGE = os.path.join(paths.ROOT, "docs", "validation", "steady_vs_transient.md")
SPEED_KN, RAMP, END, WRITE = 5.0, 30.0, 60.0, 2.0
AHEAD, SIDE, MIXED_REACH = 30.0, 30.0, 50.0      # m: the measuring boxes (module doc)


def edit(path, pattern, replacement):
    """Replaces the one match of pattern in the file (an error if there is none)."""
    text = open(path).read()
    new, n = re.subn(pattern, replacement, text, count=1, flags=re.M)
    if n != 1:
        sys.exit(f"bench_forward_current: {path}: '{pattern}' not found")
    open(path, "w").write(new)


def air_x10(case):
    """A density ratio of 84 instead of 837."""
    edit(os.path.join(case, "constant", "transportProperties"), r"(air\s*\{[^}]*rho\s+)1\.225;", r"\g<1>12.25;")


def harmonic_rauf(case):
    """The face coefficient rAUf of the p_rgh equation (and of the buoyancy flux): the harmonic
    mean of the two cells' 1/A, not the linear one (1/A is named (1|A(U)) with correctPhi no)."""
    edit(os.path.join(case, "system", "fvSchemes"), r"^(\s*default\s+linear;)",
         r"\g<1>\n    interpolate((1|A(U))) harmonic;")


def uncorrected(case):
    """The p_rgh Laplacian discretised as the buoyancy flux's snGrad(rho) is (a balanced force on
    non-orthogonal faces)."""
    f = os.path.join(case, "system", "fvSchemes")
    edit(f, r"^(\s*default\s+)Gauss linear limited corrected 0\.5;", r"\g<1>Gauss linear uncorrected;")
    edit(f, r"^(snGradSchemes\s*\{\s*default\s+)limited corrected 0\.5;", r"\g<1>uncorrected;")


# name: (what it changes, mesh_hull options, the dictionary edit)
CUBES = ("--surface-aspect", "1")
VARIANTS = {
    "base": ("the template, cubes at the free surface (before 2026-12-25)", CUBES, None),
    "air_x10": ("cubes, air ten times denser (12.25 kg/m^3)", CUBES, air_x10),
    "harmonic_rAUf": ("cubes, rAUf the harmonic mean of 1/A", CUBES, harmonic_rauf),
    "uncorrected": ("cubes, every Laplacian and snGrad uncorrected", CUBES, uncorrected),
    "surface_aspect_2": ("free-surface cells h x h x h/2", ("--surface-aspect", "2"), None),
    "surface_aspect_4": ("free-surface cells h x h x h/4 (mesh_hull's default)", ("--surface-aspect", "4"), None),
    "surface_aspect_8": ("free-surface cells h x h x h/8", ("--surface-aspect", "8"), None),
}


def run(args, log=None):
    print("+", " ".join(args), flush=True)
    if log is None:
        subprocess.run(args, check=True)
    else:
        with open(log, "w") as f:
            subprocess.run(args, check=True, stdout=f, stderr=subprocess.STDOUT)


def measure(case, h):
    """The module doc's water, air and mixed numbers at every write time of the case; for a run
    that did not finish, the time it stopped at instead."""
    info = json.load(open(os.path.join(case, "meshInfo.json")))
    cells, (lo, hi) = info["cells"], info["hull_bbox"]
    if not os.path.exists(os.path.join(case, "runInfo.json")):
        log = open(os.path.join(case, "log.iceInterFoam")).read()
        times = re.findall(r"^Time = (\S+)", log, re.M)
        return dict(cells=cells, stopped_at=float(times[-1]) if times else 0.0, steps=len(times))
    C = cell_centres(case)
    V = SPEED_KN * KNOT
    ahead = (C[:, 0] > hi[0]) & (C[:, 0] < hi[0] + AHEAD) & (C[:, 1] < hi[1] + SIDE)
    top = ahead & (C[:, 2] > -h) & (C[:, 2] < 0)
    above = ahead & (C[:, 2] > 0) & (C[:, 2] < 2 * h)
    band = (np.abs(C[:, 2]) < 2 * h) & (C[:, 0] > lo[0] - MIXED_REACH) & (C[:, 0] < hi[0] + MIXED_REACH)
    rows = []
    for t in sorted((d for d in os.listdir(case) if re.fullmatch(r"[0-9.]+", d) and float(d) > 0), key=float):
        U = read_internal_field(os.path.join(case, t, "U"))
        a = read_internal_field(os.path.join(case, t, "alpha.water"))
        w, air = top & (a > 0.5), above & (a < 0.01)
        rows.append(dict(time=float(t), water=float(U[w, 0].mean() / V) if w.any() else None,
                         air=float(U[air, 0].mean() / V) if air.any() else None,
                         air_max=float(U[air, 0].max() / V) if air.any() else None,
                         mixed=float(np.mean((a[band] > 0.01) & (a[band] < 0.99)))))
    r = resistance.resistance(case, 10.0)
    return dict(cells=cells, writes=rows, R_50_60=r["mean"],
                wall_s=json.load(open(os.path.join(case, "runInfo.json")))["solver_wall_s"])


def at(rows, t, key):
    v = next((r[key] for r in rows if abs(r["time"] - t) < 1e-6), None)
    return "-" if v is None else f"{v:+.2f}" if key != "mixed" else f"{100 * v:.0f} %"


def trend(rows, t0, t1):
    """Slope of the top water's u / V over t0..t1 per 10 s, and the rms of the residual about that line."""
    pts = np.array([(r["time"], r["water"]) for r in rows if t0 <= r["time"] <= t1 and r["water"] is not None])
    if len(pts) < 3:
        return "-", "-"
    k, c = np.polyfit(pts[:, 0], pts[:, 1], 1)
    res = pts[:, 1] - (k * pts[:, 0] + c)
    return f"{10 * k:+.3f}", f"{np.sqrt(np.mean(res ** 2)):.3f}"


def write_report(a, results):
    lines = [f"h = {a.cell_size:g} m, {SPEED_KN:g} kn, `run_hull --ramp {RAMP:g} --end {END:g} --write-interval "
             f"{WRITE:g}`, serial, one run at a time. Top water = mean earth-frame u / V of the water cells with "
             f"-h < z < 0, 0-{AHEAD:g} m ahead of the hull within {SIDE:g} m of its side; air = the air cells with "
             f"0 < z < 2h there (mean, largest); mixed = share of interface cells within 2h of z = 0 "
             f"from {MIXED_REACH:g} m behind to {MIXED_REACH:g} m ahead of the hull; slope and scatter of the top "
             "water's u / V over 40-60 s (per 10 s; rms about the line).", "",
             "| variant | cells | top water 20 / 40 / 60 s | slope 40-60 s | scatter | air 40 s, mean (max) | "
             "air 60 s | mixed 20 / 60 s | R 50-60 s | wall |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for name, r in results.items():
        if "stopped_at" in r:
            lines.append(f"| {name}: {VARIANTS[name][0]} | {r['cells']} | diverged: stopped at t = "
                         f"{r['stopped_at']:.3g} s, step {r['steps']} | | | | | | | |")
            continue
        w = r["writes"]
        k, s = trend(w, 40, 60)
        lines.append(f"| {name}: {VARIANTS[name][0]} | {r['cells']} | "
                     f"{at(w, 20, 'water')} / {at(w, 40, 'water')} / {at(w, 60, 'water')} | {k} | {s} | "
                     f"{at(w, 40, 'air')} ({at(w, 40, 'air_max')}) | {at(w, 60, 'air')} ({at(w, 60, 'air_max')}) | "
                     f"{at(w, 20, 'mixed')} / {at(w, 60, 'mixed')} | {r['R_50_60'] / 1e3:.1f} kN | {r['wall_s']:.0f} s |")
    report.write_section(PAGE, "forward current", "\n".join(lines))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--cell-size", type=float, default=4.0, help="mesh basic size h [m] (default 4)")
    ap.add_argument("--variants", nargs="+", choices=list(VARIANTS), default=list(VARIANTS))
    ap.add_argument("--out", default="runs/forward_current")
    ap.add_argument("--report-only", action="store_true", help="measure the runs already in --out")
    a = ap.parse_args()
    out = os.path.abspath(a.out)
    os.makedirs(out, exist_ok=True)
    stl = os.path.join(out, "hull.stl")
    if not a.report_only and not os.path.exists(stl):
        run([os.path.join(paths.SCRIPTS, "make_hull.py"), "--out", stl], os.path.join(out, "log.make_hull"))
    path = os.path.join(out, "forward_current.json")
    results = json.load(open(path))["variants"] if os.path.exists(path) else {}
    for name in a.variants:
        case = os.path.join(out, name)
        _, mesh_options, change = VARIANTS[name]
        if not a.report_only:
            mesh = os.path.join(out, "mesh" + "".join(mesh_options).replace("--", "_"))
            if not os.path.isdir(os.path.join(mesh, "constant", "polyMesh")):
                run([os.path.join(paths.SCRIPTS, "mesh_hull.py"), "--stl", stl, "--cell-size", str(a.cell_size),
                     "--case", mesh, "--force", *mesh_options], os.path.join(out, f"log.mesh_{name}"))
            if os.path.exists(case):
                shutil.rmtree(case)
            shutil.copytree(mesh, case)
            if change:
                change(case)
            try:
                run([os.path.join(paths.SCRIPTS, "run_hull.py"), "--case", case, "--speed-kn", str(SPEED_KN),
                     "--ramp", str(RAMP), "--end", str(END), "--write-interval", str(WRITE)],
                    os.path.join(out, f"log.{name}"))
            except subprocess.CalledProcessError:
                pass
        results[name] = measure(case, a.cell_size)
        with open(path, "w") as f:
            json.dump(dict(cell_size=a.cell_size, variants=results), f, indent=1)
    write_report(a, {n: results[n] for n in VARIANTS if n in results})


if __name__ == "__main__":
    main()
