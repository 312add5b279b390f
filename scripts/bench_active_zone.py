#!/usr/bin/python3
"""What the active zone (active_zone yes, fix active/zone) saves and whether the answer
changes (issue 16): the same packings with and without it, all else equal.
 - the coarse case (cases/ship_5kn_1.5m_coarse): the accuracy study's rows absorber_15
   (absorbing edges) and absorber_15_zone (the same with the active zone), --members
   packings each, run --jobs at a time on one core (scripts/run_sensitivity.py's members:
   complete ones are reused, stopped ones resumed);
 - with --full, the paper case (cases/ship_5kn_1.5m, packing seed 1) on --np ranks, one
   after the other so that each has the cores to itself: absorbing edges without and with
   the active zone.
For each run: mean and maximum ice resistance over the averaging window, broken bonds, the
loop time of LIGGGHTS, what the fix reports (asleep at the end, woken by the zone and by
load, rebuilds forced), and how the far field moves: the rms speed over the window's dumps of
the ice that starts between the zone's side and the absorbing band (FAR_Y).
It adds, for the record, the runs of the zone before rest_for (commit a62d053: atoms fell
asleep at the first check that found them slow) where they are: the coarse members in
--before (default runs/sensitivity/absorber_15_zone_instant), the paper case's in
runs/active_zone/ship_5kn_1.5m/absorber_15_zone_instant. Prints a markdown table; with
--out PAGE it replaces the script's section there (docs/validation/dem_cost.md).
Usage: bench_active_zone.py [--members 2] [--jobs 2] [--full] [--np 2] [--report-only]
                            [--out docs/validation/dem_cost.md]"""
import argparse
import glob
import json
import math
import os
import re
import shutil
import sys

import numpy as np

from icefoam import liggghts, matrix, paths, report, sensitivity, ship_run

WITHOUT, WITH = "absorber_15", "absorber_15_zone"
FULL_CASE = "ship_5kn_1.5m"
FULL_OUT = os.path.join(paths.ROOT, "runs", "active_zone")
BEFORE_SUFFIX = "_instant"  # the runs of the zone before rest_for
BEFORE = os.path.join(paths.ROOT, "runs", "sensitivity", WITH + BEFORE_SUFFIX)
FAR_Y = (32.0, 45.0)  # |y| (m) of the far field: beyond the zone's side (B/2 + l_c = 31.2 m), short of the bands


def full_dir(row):
    return os.path.join(FULL_OUT, FULL_CASE, row)


def run_full(np_):
    """The paper case with and without the active zone, one after the other."""
    queue = [("%s %s" % (FULL_CASE, row), full_dir(row),
              lambda row=row: matrix.member_command(full_dir(row), FULL_CASE, sensitivity.pairs(row, 0, FULL_CASE),
                                                    np_))
             for row in (WITH, WITHOUT)]
    return matrix.run_members(queue, 1, "bench_active_zone")


def loop_seconds(dem):
    """LIGGGHTS's loop time of the run and its resumptions (the last run of each log; the run 0
    before it takes microseconds)."""
    times = [liggghts.loop_time(log) for log in glob.glob(os.path.join(dem, "log.liggghts*"))]
    return sum(t[0] for t in times if t)


def zone_report(dem):
    """(asleep at the end, woken by zone, woken by load, put to sleep, rebuilds forced) of the
    fix's last message in the run's logs, or None without the active zone."""
    found = None
    for log in sorted(glob.glob(os.path.join(dem, "log.liggghts*"))):
        for m in re.finditer(r"Fix active/zone: (\d+) atoms asleep at the end; this run woke (\d+) by the zone and "
                             r"(\d+) by load, put (\d+) to sleep, and forced (\d+) rebuilds", open(log).read()):
            found = tuple(int(g) for g in m.groups())
    return found


def far_field_speed(dem):
    """rms speed (m/s) over the averaging window's dumps of the ice that starts at FAR_Y from
    the track, or None without dumps in the window."""
    with open(os.path.join(dem, "post", "summary.json")) as f:
        summary = json.load(f)
    with open(os.path.join(dem, "post", "run.json")) as f:
        dt = float(json.load(f)["parameters"]["dt"])
    dumps = sorted(glob.glob(os.path.join(dem, "post", "ice_[0-9]*.vtk")),
                   key=lambda p: int(re.search(r"(\d+)\.vtk$", p).group(1)))
    start = liggghts.read_vtk(dumps[0])
    y0 = dict(zip(start["id"].astype(int), start["x"][:, 1]))
    squares = []
    for path in dumps:
        t = int(re.search(r"(\d+)\.vtk$", path).group(1)) * dt
        if not summary["t_bow_in_s"] <= t <= summary["t_far_edge_s"]:
            continue
        frame = liggghts.read_vtk(path)
        far = np.array([FAR_Y[0] < abs(y0[i]) < FAR_Y[1] for i in frame["id"].astype(int)])
        squares.append((frame["v"][far] ** 2).sum(axis=1))
    return math.sqrt(np.concatenate(squares).mean()) if squares else None


def cost_points(dem):
    """(atoms awake, wall seconds per simulated second) between consecutive thermo lines of
    the run's main log (the columns of in.ship_in_ice's thermo_style: step t cpu ... atoms
    ... asleep)."""
    rows = [[float(x) for x in line.split()] for line in open(os.path.join(dem, "log.liggghts"), errors="replace")
            if ship_run.thermo_step(line) is not None]
    rows = [r for r in rows if r[0] > 0]
    return [(r[4] - 0.5 * (r[10] + q[10]), (r[2] - q[2]) / (r[1] - q[1]))
            for q, r in zip(rows, rows[1:]) if r[1] > q[1] and r[2] > q[2]]


def plot_cost(path, runs):
    """Wall time per simulated second against the atoms awake, every thermo interval of the
    runs ((label, dem) pairs) a point."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(6.5, 4.5))
    for label, dem in runs:
        pts = cost_points(dem)
        if pts:
            ax.plot([p[0] for p in pts], [p[1] for p in pts], "o", ms=3, label=label)
    ax.set_xlabel("atoms awake (mean over the interval)")
    ax.set_ylabel("wall s per simulated s")
    ax.set_xlim(left=0)
    ax.set_ylim(bottom=0)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def row_line(label, folder):
    """(the member's results with its loop time, or None; its table line)."""
    m = matrix.read_member(folder)
    if m is None:
        return None, "| %s | (not run) | | | | | | | |" % label
    dem = os.path.join(folder, "DEM")
    m["loop_s"] = loop_seconds(dem)
    z = zone_report(dem)
    zone = "-" if z is None else "%d / %d / %d / %d / %d" % z
    far = far_field_speed(dem)
    return m, "| %s | %.3f +- %.3f | %.2f | %d | %.1f | %s | %d | %.0f (%d) | %s |" % (
        label, m["mean_ice_resistance_N"] / 1e6, m["mean_standard_error_N"] / 1e6, m["max_ice_resistance_N"] / 1e6,
        m["bonds_broken"], m["damage_half_width_m"], "-" if far is None else "%.3f" % far, m["particles"],
        m["loop_s"], m["cores"], zone)


def difference_line(name, a, b):
    """The change of the mean from a to b against the combined standard error."""
    if a is None or b is None:
        return None
    d = b["mean_ice_resistance_N"] - a["mean_ice_resistance_N"]
    se = math.hypot(a["mean_standard_error_N"], b["mean_standard_error_N"])
    return "%s: mean %+.3f MN (%+.0f %%), %.1f combined standard errors; LIGGGHTS time x%.2f" % (
        name, d / 1e6, 100 * d / a["mean_ice_resistance_N"], abs(d) / se,
        b["loop_s"] / a["loop_s"])


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--members", type=int, default=2, help="packings of the coarse case per setting (default 2)")
    ap.add_argument("--jobs", type=int, default=2, help="coarse members side by side (default 2)")
    ap.add_argument("--full", action="store_true", help="also the paper case, without and with the active zone")
    ap.add_argument("--np", type=int, default=2, help="ranks of each paper-case run (default 2)")
    ap.add_argument("--out-runs", default=os.path.join(paths.ROOT, "runs", "sensitivity"),
                    help="the coarse members' folders (those of scripts/run_sensitivity.py)")
    ap.add_argument("--before", default=BEFORE, help="the coarse members of the zone before rest_for, if there")
    ap.add_argument("--report-only", action="store_true", help="only gather the results and write them")
    ap.add_argument("--out", help="page whose bench_active_zone.py section to replace")
    a = ap.parse_args()
    failed = []
    if not a.report_only:
        failed += sensitivity.run(a.out_runs, [WITHOUT, WITH], a.members, 1, a.jobs)
        if a.full:
            failed += run_full(a.np)
    rows = ["| run | mean ice resistance (MN) | max (MN) | bonds broken | damage half width (m) | "
            "far field rms speed (m/s) | particles | LIGGGHTS loop s (ranks) | "
            "asleep at end / woken by zone / by load / put to sleep / rebuilds forced |",
            "|---|---|---|---|---|---|---|---|---|"]
    notes, complete = [], []   # complete: (label, DEM folder) of every run with results
    # (run, folder without, folder with, what "with" is): each run without is listed once
    runs = [("coarse, packing %d" % (k + 1), sensitivity.member_dir(a.out_runs, WITHOUT, k),
             sensitivity.member_dir(a.out_runs, WITH, k), "with the active zone") for k in range(a.members)]
    if os.path.isdir(a.before):
        runs += [("coarse, packing %d" % (k + 1), sensitivity.member_dir(a.out_runs, WITHOUT, k),
                  os.path.join(a.before, "m%d" % k), "with the zone before rest_for") for k in range(a.members)]
    if a.full or os.path.isdir(full_dir(WITHOUT)):
        runs.append(("paper case, packing 1", full_dir(WITHOUT), full_dir(WITH), "with the active zone"))
    if os.path.isdir(full_dir(WITH + BEFORE_SUFFIX)):
        runs.append(("paper case, packing 1", full_dir(WITHOUT), full_dir(WITH + BEFORE_SUFFIX),
                     "with the zone before rest_for"))
    listed = {}
    for label, without, with_zone, variant in runs:
        found = []
        for name, folder in (("without", without), (variant, with_zone)):
            if folder in listed:
                found.append(listed[folder])
                continue
            m, line = row_line("%s, %s" % (label, name), folder)
            rows.append(line)
            if m is not None:
                complete.append(("%s, %s" % (label, name), os.path.join(folder, "DEM")))
            listed[folder] = m
            found.append(m)
        note = difference_line("%s, %s" % (label, variant), *found)
        if note:
            notes.append("- " + note)
    figures = []
    if a.out:
        cost_png = os.path.join(os.path.dirname(os.path.abspath(a.out)), "figures", "active_zone_cost.png")
        plot_cost(cost_png, complete)
        figures.append("![wall time per simulated second against the atoms awake](figures/active_zone_cost.png)")
    if a.out:
        for row, name, words in ((WITHOUT, "without", "without the active zone"), (WITH, "with", "with the active zone"),
                                 (WITH + BEFORE_SUFFIX, "with_before_rest_for", "with the zone before rest_for")):
            shot = os.path.join(full_dir(row), "DEM", "post", "ice_snapshots.png")
            if os.path.isfile(shot):
                target = os.path.join(os.path.dirname(os.path.abspath(a.out)), "figures", "active_zone_%s.png" % name)
                shutil.copy(shot, target)
                figures.append("![paper case, %s](figures/%s)" % (words, os.path.basename(target)))
    text = ("Absorbing edges of 15 m (`absorber_width 15`) in both runs of a pair; the pair differs only in "
            "`active_zone`. Mean +- the standard error of the window's batch means (one packing each). Runs of a "
            "pair shared the machine with each other (coarse) or ran alone one after the other (paper case).\n\n"
            + "\n".join(rows) + "\n\n" + "\n".join(notes)
            + ("\n\nThe cost against the ice awake (each point one thermo interval of a run), then the paper "
               "case's top views, coloured by fragment:\n\n"
               + "\n\n".join(figures) if figures else ""))
    print(text)
    if a.out:
        report.write_section(a.out, "bench_active_zone.py", text)
    if failed:
        sys.exit("bench_active_zone: %d run(s) failed: %s" % (len(failed), ", ".join(failed)))


if __name__ == "__main__":
    main()
