#!/usr/bin/python3
"""Set up and run a case made by scripts/mesh_hull.py.
Options: run_hull.py --help (scripts/icefoam/hull_cfd/run.py)."""
import sys

from icefoam.hull_cfd import run

if __name__ == "__main__":
    sys.exit(run.main())
