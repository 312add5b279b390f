#!/usr/bin/python3
"""The DEM's cost against the sheet's size (issue 16): the first --run-time seconds of a ship
case (the ship starts 2 m from the ice edge and meets it at 0.78 s) on sheets of several
widths, one rank each, one run at a time, so that nothing else shares the core: the coarse
case (cases/ship_5kn_1.5m_coarse, one random layer of 1.5 m spheres) and the paper case
(cases/ship_5kn_1.5m, two random layers of 0.75 m). For each run: particles, sheet area,
LIGGGHTS's loop time per simulated second and per particle-step, and the packing's wall
time. Prints a markdown table and, with --out PAGE, replaces the script's section there
(docs/validation/dem_cost.md) and draws figures/dem_cost_scaling.png beside it.
Usage: bench_cost_scaling.py [--run-time 1] [--out-runs runs/cost_scaling] [--report-only]
                             [--out docs/validation/dem_cost.md]"""
import argparse
import json
import os
import re
import sys

from icefoam import case, liggghts, matrix, paths, report

# (case, widths in m): the paper case's sheet is 120 m wide, the coarse one's too
SHEETS = (("ship_5kn_1.5m_coarse", (40, 80, 120, 160)), ("ship_5kn_1.5m", (40, 80, 120)))


def run_dir(out, name, width):
    return os.path.join(out, name, "w%d" % width)


def packing_seconds(dem):
    """Wall time of the packing (scripts/make_level_ice.py: 'wrote ice.data (T s)' in log.ice), or None."""
    try:
        m = re.search(r"wrote ice\.data \(([0-9.]+) s\)", open(os.path.join(dem, "log.ice"), errors="replace").read())
    except OSError:
        return None
    return float(m.group(1)) if m else None


def plot(path, points):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(6.5, 4.5))
    for name, marker in (("ship_5kn_1.5m_coarse", "o"), ("ship_5kn_1.5m", "s")):
        pts = [p for p in points if p["case"] == name]
        ax.plot([p["particles"] for p in pts], [p["loop_s_per_s"] for p in pts], marker + "-", label="%s (%s)" % (
            name, ", ".join("%d m" % p["width_m"] for p in pts)))
    ax.set_xlabel("particles")
    ax.set_ylabel("LIGGGHTS wall s per simulated s (1 rank)")
    ax.set_xlim(left=0)
    ax.set_ylim(bottom=0)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--run-time", type=float, default=1.0, help="simulated seconds of each run (default 1)")
    ap.add_argument("--out-runs", default=os.path.join(paths.ROOT, "runs", "cost_scaling"))
    ap.add_argument("--report-only", action="store_true")
    ap.add_argument("--out", help="page whose bench_cost_scaling.py section to replace")
    a = ap.parse_args()
    failed = []
    if not a.report_only:
        queue = [("%s %d m" % (name, w), run_dir(a.out_runs, name, w),
                  lambda name=name, w=w: matrix.member_command(
                      run_dir(a.out_runs, name, w), name, [("sheet_width", str(w)), ("run_time", repr(a.run_time))], 1))
                 for name, widths in SHEETS for w in widths]
        failed = matrix.run_members(queue, 1, "bench_cost_scaling")
    rows = ["| case | sheet (m) | particles | simulated (s) | LIGGGHTS loop (s) | per simulated s | "
            "per particle-step (us) | packing (s) |", "|---|---|---|---|---|---|---|---|"]
    points = []
    for name, widths in SHEETS:
        for w in widths:
            dem = os.path.join(run_dir(a.out_runs, name, w), "DEM")
            try:
                with open(os.path.join(dem, "post", "run.json")) as f:
                    record = json.load(f)
                with open(os.path.join(dem, "ice.json")) as f:
                    particles = json.load(f)["particles"]
            except OSError:
                rows.append("| %s | %d wide | (not run) | | | | | |" % (name, w))
                continue
            loop = liggghts.loop_time(os.path.join(dem, "log.liggghts"))
            params = record["parameters"]
            length, t = case.number(params, "sheet_length"), case.number(params, "run_time")
            steps = round(t / case.number(params, "dt"))
            p = dict(case=name, width_m=w, particles=particles, loop_s_per_s=loop[0] / t)
            points.append(p)
            packing = packing_seconds(dem)
            rows.append("| %s | %g x %d | %d | %g | %.1f | %.1f | %.2f | %s |" % (
                name, length, w, particles, t, loop[0], p["loop_s_per_s"], 1e6 * loop[0] / (steps * particles),
                "-" if packing is None else "%.0f" % packing))
    text = ("The first %g s of each case (contact from 0.78 s), one rank, one run at a time, the ship cases' "
            "defaults otherwise (still water, tethered edges, no active zone).\n\n" % a.run_time + "\n".join(rows))
    if a.out and points:
        png = os.path.join(os.path.dirname(os.path.abspath(a.out)), "figures", "dem_cost_scaling.png")
        plot(png, points)
        text += "\n\n![LIGGGHTS wall time per simulated second against particles](figures/dem_cost_scaling.png)"
    print(text)
    if a.out:
        report.write_section(a.out, "bench_cost_scaling.py", text)
    if failed:
        sys.exit("bench_cost_scaling: %d run(s) failed: %s" % (len(failed), ", ".join(failed)))


if __name__ == "__main__":
    main()
