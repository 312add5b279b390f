"""Reading the internal field of an ASCII OpenFOAM field file (volScalarField or
volVectorField, uniform or nonuniform), as the calm-water scripts and tests need it."""
import re

import numpy as np


def read_internal_field(path):
    """The internalField of the file at path: an array (n,) or (n, 3); a uniform value as
    one scalar or vector."""
    with open(path) as f:
        text = f.read()
    m = re.search(r"internalField\s+(uniform|nonuniform)\s+", text)
    if not m:
        raise ValueError("%s: no ASCII internalField" % path)
    rest = text[m.end():]
    if m.group(1) == "uniform":
        return np.array([float(v) for v in rest[: rest.index(";")].strip("() \n").split()])
    m2 = re.match(r"List<(\w+)>\s*(\d+)\s*\(", rest)
    n = int(m2.group(2))
    body = rest[m2.end():]
    body = body[: body.index(")\n;")] if m2.group(1) != "scalar" else body[: body.index(")")]
    return np.array(body.replace("(", " ").replace(")", " ").split(), dtype=float).reshape(n, -1).squeeze()
