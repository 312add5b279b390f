#!/usr/bin/python3
"""Runs the accuracy study of the ice resistance (issue 15) and writes its results.

One factor of the model at a time changed from the present model (the rows of
scripts/icefoam/sensitivity.py: bond damping, bond radius, rupture criterion, bond
stiffness ratio and modulus, rolling friction, drag, speed, fluid level, packing, sheet
width), each row an ensemble of --members packings (packing_seed 1, 2, ...) of the base case
(cases/ship_5kn_1.5m_coarse: about 6 min per member on one core), run --jobs at a time on
--np ranks each. Members already complete are skipped, stopped ones resumed (SIGTERM or
Ctrl-C stops every member resumably). Each row's bonds are also broken in three-point
bending (scripts/bench_flexural_strength.py, strips of the base case's ice and of the full
case's, three packings) for the model ice's flexural strength and effective modulus. Writes
the results section of --page (docs/validation/accuracy.md), the table beside it
(accuracy.json) and its figure (figures/accuracy_sensitivity.png).

Usage: run_sensitivity.py [--rows base damping_0.24 ...] [--members 3] [--np 1] [--jobs 2]
                          [--base-case ship_5kn_1.5m_coarse] [--out runs/sensitivity]
                          [--page docs/validation/accuracy.md] [--full RUN_DIR] [--report-only]"""
import argparse
import os
import sys

from icefoam import case, matrix, paths, sensitivity


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--rows", nargs="+", choices=sensitivity.ROW_IDS, default=sensitivity.ROW_IDS)
    ap.add_argument("--base-case", default=sensitivity.BASE_CASE,
                    help="the case under cases/ the rows change (default %s)" % sensitivity.BASE_CASE)
    ap.add_argument("--members", type=int, default=3, help="packings per row (default 3)")
    ap.add_argument("--np", type=int, default=1, help="MPI ranks per member (default 1)")
    ap.add_argument("--jobs", type=int, default=2, help="members side by side (default 2)")
    ap.add_argument("--out", default=os.path.join(paths.ROOT, "runs", "sensitivity"), help="run folders")
    ap.add_argument("--page", default=os.path.join(paths.ROOT, "docs", "validation", "accuracy.md"))
    ap.add_argument("--full", default=os.path.join(paths.CASES, "ship_5kn_1.5m"),
                    help="a complete run of the full case to set the coarse one beside (default cases/ship_5kn_1.5m)")
    ap.add_argument("--report-only", action="store_true", help="only gather the results and write them")
    a = ap.parse_args()
    if not os.path.isfile(os.path.join(paths.CASES, a.base_case, "DEM", "in.liggghts")):
        ap.error("--base-case %s: no cases/%s/DEM/in.liggghts" % (a.base_case, a.base_case))
    matrix.check_ensemble_arguments(ap, a)
    failed = []
    if not a.report_only:
        try:
            failed = sensitivity.run(a.out, a.rows, a.members, a.np, a.jobs, a.base_case)
        except case.CaseError as e:
            sys.exit("run_sensitivity: error: %s" % e)
    sensitivity.bend(a.out, a.rows, a.base_case)
    table = sensitivity.gather(a.out, sensitivity.ROW_IDS, a.members, a.base_case)
    sensitivity.write(a.page, table, matrix.read_member(a.full), a.base_case)
    print("run_sensitivity: results in %s" % a.page)
    matrix.main_summary(a.out, failed)
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
