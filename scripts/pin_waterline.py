#!/usr/bin/python3
"""Keep the calm waterline z = 0 a plane of cell faces after snappyHexMesh.
Options: pin_waterline.py --help (scripts/icefoam/hull_cfd/waterline.py)."""
import sys

from icefoam.hull_cfd import waterline

if __name__ == "__main__":
    sys.exit(waterline.main())
