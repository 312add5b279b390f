#!/usr/bin/python3
"""Whether the live level's coupling interval (the fluid step) changes the ice resistance
(issue 14): the smoke case at fluid_level live with its fluid step (flow_max_dt auto,
0.4 sqrt(h/g) = 0.18 s at h = 2 m) and with half of it, each an ensemble of --members random
packings (packing random, packing_seed 1, 2, ...: the smoke case's HCP sheet has no packing to
vary, and a single run's mean moves by tens of per cent under any perturbation, the chaos of
its few breaking events). Each packing runs at both steps, so the change is judged pair by
pair: the mean of the packings' changes against three standard errors of that mean (from the
changes' spread), the change that --members 3 s smoke runs can resolve. Members run one at a time (each is a fluid rank beside
a DEM rank). Prints a markdown table; with --out PAGE it replaces the script's section there
(docs/validation/fluid_levels.md).
Usage: bench_live_fluid_step.py [--members 4] [--out-runs runs/live_fluid_step] [--report-only]
                                [--out docs/validation/fluid_levels.md]"""
import argparse
import math
import os
import sys

import numpy as np

from icefoam import matrix, paths, report, ship_run
from icefoam.hull_cfd import run as hull_run

CASE = "ship_smoke"
CELL_SIZE = float(ship_run.MODEL_DEFAULTS["flow_cell_size"][0])   # the runner's CFD mesh (m)
AUTO_DT = hull_run.auto_max_dt(CELL_SIZE)    # run_hull.py's default fluid step at that mesh
STEPS = (("auto", AUTO_DT), ("half", 0.5 * AUTO_DT))
LIVE = [("fluid_level", "live"), ("live_warmup", "12"), ("run_time", "3"), ("packing", "random")]


def member_dir(out, step, k):
    return os.path.join(out, step, "m%d" % k)


def pairs(step, k):
    dt = dict(STEPS)[step]
    return LIVE + [("packing_seed", str(k + 1))] + ([] if step == "auto" else [("flow_max_dt", repr(dt))])


def ensemble(values):
    """(mean, standard error of the mean) of the members' values."""
    v = np.array(values)
    return v.mean(), (v.std(ddof=1) / math.sqrt(len(v)) if len(v) > 1 else float("nan"))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--members", type=int, default=4)
    ap.add_argument("--out-runs", default=os.path.join(paths.ROOT, "runs", "live_fluid_step"))
    ap.add_argument("--report-only", action="store_true")
    ap.add_argument("--out", help="page whose bench_live_fluid_step.py section to replace")
    a = ap.parse_args()
    failed = []
    if not a.report_only:
        queue = [("%s m%d" % (step, k), member_dir(a.out_runs, step, k),
                  lambda step=step, k=k: matrix.member_command(member_dir(a.out_runs, step, k), CASE, pairs(step, k), 1))
                 for k in range(a.members) for step, _ in STEPS]
        failed = matrix.run_members(queue, 1, "bench_live_fluid_step")
    rows = ["| fluid step | packing | mean ice resistance since first contact (kN) | max (kN) | bonds broken | wall s |",
            "|---|---|---|---|---|---|"]
    means = {}
    for step, dt in STEPS:
        for k in range(a.members):
            m = matrix.read_member(member_dir(a.out_runs, step, k))
            if m is None:
                rows.append("| %.4g s (%s) | %d | (not run) | | | |" % (dt, step, k + 1))
                continue
            means.setdefault(step, {})[k] = m["mean_ice_resistance_N"]
            rows.append("| %.4g s (%s) | %d | %.1f | %.1f | %d | %.0f |" % (
                dt, step, k + 1, m["mean_ice_resistance_N"] / 1e3, m["max_ice_resistance_N"] / 1e3, m["bonds_broken"],
                m["wall_s"]))
    lines = []
    for step, dt in STEPS:
        if len(means.get(step, {})) > 1:
            mean, se = ensemble(list(means[step].values()))
            lines.append("- fluid step %.4g s (%s): ensemble mean %.1f +- %.1f kN (%d packings)" % (
                dt, step, mean / 1e3, se / 1e3, len(means[step])))
    pairs_done = [k for k in range(a.members) if all(k in means.get(step, {}) for step, _ in STEPS)]
    if len(pairs_done) > 1:
        change = np.array([means["half"][k] - means["auto"][k] for k in pairs_done])
        mean, se = ensemble(change)
        lines.append("- halving the fluid step changes the mean by %s kN, packing by packing; on average %+.1f +- "
                     "%.1f kN (%+.0f %% of the mean at the step auto), %.1f standard errors: %s the tolerance of "
                     "three" % (", ".join("%+.1f" % (c / 1e3) for c in change), mean / 1e3, se / 1e3,
                                100 * mean / np.mean([means["auto"][k] for k in pairs_done]), abs(mean) / se,
                                "within" if abs(mean) <= 3 * se else "OUTSIDE"))
    text = ("The smoke case (`cases/ship_smoke`, 24 x 44 m, one layer of 1.5 m spheres, here randomly packed) at "
            "`fluid_level live`, `live_warmup 12`, 3 s of DEM, one fluid rank beside one DEM rank, members one at "
            "a time; the mean and maximum since first contact (the run ends before the whole bow is in).\n\n"
            + "\n".join(rows) + "\n\n" + "\n".join(lines))
    print(text)
    if a.out:
        report.write_section(a.out, "bench_live_fluid_step.py", text)
    if failed:
        sys.exit("bench_live_fluid_step: %d run(s) failed: %s" % (len(failed), ", ".join(failed)))


if __name__ == "__main__":
    main()
