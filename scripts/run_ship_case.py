#!/usr/bin/python3
"""Runs a ship-in-level-ice case: makes the hull STL and the ice sheet, runs LIGGGHTS
(liggghts-ice) on the case's DEM/in.liggghts, then post-processes the ice resistance
(time history, mean and maximum after the whole bow is in the ice, plots).

The case's DEM/in.liggghts is the one source of its parameters: its
'variable NAME index VALUE' lines are read here for the hull and the ice sheet,
and --var NAME VALUE overrides them for both (as liggghts -var does).

Installs and builds what is missing first (scripts/setup).

Usage: run_ship_case.py CASE_DIR [--np N] [--var NAME VALUE]... [--post-only] [--no-setup]"""
import argparse
import os
import subprocess
import sys

from icefoam import paths, ship_run


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("case")
    parser.add_argument("--np", type=int, default=int(os.environ.get("ICEFOAM_NP", "2")), help="MPI ranks (default 2)")
    parser.add_argument("--var", nargs=2, action="append", default=[], metavar=("NAME", "VALUE"))
    parser.add_argument("--post-only", action="store_true", help="only post-process an existing run")
    parser.add_argument("--no-setup", action="store_true", help="skip scripts/setup (install and build what is missing)")
    args = parser.parse_args()
    if not (args.post_only or args.no_setup) and subprocess.run([os.path.join(paths.SCRIPTS, "setup")]).returncode:
        sys.exit("run_ship_case: scripts/setup failed")
    ship_run.run(args.case, args.np, [tuple(v) for v in args.var], args.post_only)


if __name__ == "__main__":
    main()
