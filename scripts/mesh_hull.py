#!/usr/bin/python3
"""Mesh a half domain (y >= 0) around a hull STL for the hullCalmWater (or hullDoubleBody) case.
Options: mesh_hull.py --help (scripts/icefoam/hull_cfd/mesh.py)."""
import sys

from icefoam.hull_cfd import mesh

if __name__ == "__main__":
    sys.exit(mesh.main())
