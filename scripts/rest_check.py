#!/usr/bin/python3
"""Spurious currents of a hullCalmWater case run at rest (scripts/run_hull.py --speed-kn 0).
Options: rest_check.py --help (scripts/icefoam/hull_cfd/rest_check.py)."""
import sys

from icefoam.hull_cfd import rest_check

if __name__ == "__main__":
    sys.exit(rest_check.main())
