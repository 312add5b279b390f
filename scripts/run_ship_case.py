#!/usr/bin/python3
"""Runs a ship-in-level-ice case: checks every input, makes the hull STL and the ice
sheet, runs LIGGGHTS (liggghts-ice) on the case's DEM/in.liggghts, then post-processes
the ice resistance (time history, mean and maximum after the whole bow is in the ice,
plots) into DEM/post/.

The case's DEM/in.liggghts is the one source of its parameters: its
'variable NAME index VALUE' lines, with cases/common/materials.in, and --var NAME VALUE
overrides them for both LIGGGHTS and the Python side (as liggghts -var does). Every
value is checked first (--list-variables shows them all, with units and ranges); bad
input stops the run with exit status 2 and a message, before anything is written.

A run refuses to replace an earlier run's results unless --force. SIGTERM or Ctrl-C
stops every rank; --resume continues a stopped run from its last whole restart file.

Installs and builds what is missing first (scripts/setup).

Usage: run_ship_case.py CASE_DIR [--np N] [--preset NAME] [--var NAME VALUE]... [--force | --resume | --post-only]
                        [--no-setup] | --list-variables"""
import argparse
import os
import subprocess
import sys

from icefoam import case, case_interface, paths, ship_run


def split_vars(argv):
    """(the arguments without the --var NAME VALUE triples, [(NAME, VALUE)]): taken apart
    before argparse, which would read a VALUE such as -1e-4 as an option."""
    rest, pairs, i = [], [], 0
    while i < len(argv):
        if argv[i] == "--var":
            if len(argv) - i < 3:
                sys.exit("run_ship_case: --var needs NAME VALUE")
            pairs.append((argv[i + 1], argv[i + 2]))
            i += 3
        else:
            rest.append(argv[i])
            i += 1
    return rest, pairs


def main():
    argv, overrides = split_vars(sys.argv[1:])
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("case", nargs="?")
    parser.add_argument("--np", type=int, default=int(os.environ.get("ICEFOAM_NP", "2")), help="MPI ranks (default 2)")
    parser.add_argument("--var", nargs=2, metavar=("NAME", "VALUE"), help="override a case variable (repeatable)")
    parser.add_argument("--preset", help="a named set of model variables (%s); --var overrides them" % ", ".join(
        "%s: %s" % (k, "; ".join("%s %s" % p for p in v[1])) for k, v in sorted(case.PRESETS.items())))
    parser.add_argument("--force", action="store_true", help="replace an earlier run's results")
    parser.add_argument("--resume", action="store_true", help="continue a stopped run from its last restart file")
    parser.add_argument("--post-only", action="store_true", help="only post-process an existing run")
    parser.add_argument("--no-setup", action="store_true", help="skip scripts/setup (install and build what is missing)")
    parser.add_argument("--list-variables", action="store_true", help="print the case variables (markdown) and exit")
    args = parser.parse_args(argv)
    if args.list_variables:
        print(case_interface.markdown())
        return
    if not args.case:
        parser.error("the case folder is missing")
    if sum((args.force, args.resume, args.post_only)) > 1:
        parser.error("--force, --resume and --post-only exclude each other")
    if not (args.post_only or args.no_setup) and subprocess.run([os.path.join(paths.SCRIPTS, "setup")]).returncode:
        sys.exit("run_ship_case: scripts/setup failed")
    try:
        ship_run.run(args.case, args.np, case.with_preset(args.preset, overrides), args.post_only, args.force,
                     args.resume)
    except case.CaseError as e:
        print("run_ship_case: error: %s" % e, file=sys.stderr)
        sys.exit(2)


if __name__ == "__main__":
    main()
