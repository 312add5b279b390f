"""Reads the particle dumps that LIGGGHTS's dump custom/vtk writes (legacy ASCII
POLYDATA: POINTS, then POINT_DATA with a FIELD of named arrays)."""
import glob
import os
import re

import numpy as np


def read(path):
    """Returns {'x': (n, 3) positions, name: (n,) or (n, k) array for every field array}."""
    tokens = open(path).read().split()
    out = {}
    i = tokens.index("POINTS")
    n = int(tokens[i + 1])
    out["x"] = np.array(tokens[i + 3:i + 3 + 3 * n], dtype=float).reshape(n, 3)
    i = tokens.index("FIELD", i)
    arrays = int(tokens[i + 2])
    i += 3
    for _ in range(arrays):
        name, width, count = tokens[i], int(tokens[i + 1]), int(tokens[i + 2])
        if count != n:
            raise ValueError("%s: array %s has %d tuples for %d points" % (path, name, count, n))
        values = np.array(tokens[i + 4:i + 4 + width * n], dtype=float)
        out[name] = values.reshape(n, width) if width > 1 else values
        i += 4 + width * n
    return out


def series(folder, prefix="ice_"):
    """[(step, path)] of the dumps prefix<step>.vtk in folder, by step."""
    found = []
    for path in glob.glob(os.path.join(folder, prefix + "*.vtk")):
        m = re.fullmatch(re.escape(prefix) + r"(\d+)\.vtk", os.path.basename(path))
        if m:
            found.append((int(m.group(1)), path))
    return sorted(found)
