#!/usr/bin/python3
"""The submerged volume of a sphere is computed twice, in C++ (fix fluid/force's buoyancy,
coupling/include/ice_coupling/force_models.h) and in Python (the hydrostatic position of a
new sheet, icefoam.ice_sheet.submerged_volume). Both evaluated on the same (r, h): dry,
submerged, at the centre level and in the band between, for several radii; they must agree
to round-off (relative 1e-14 of the sphere's volume).
Usage: test_cap_volume_python.py CAP_VOLUME_VALUES_BINARY"""
import math
import subprocess
import sys

import numpy as np

from icefoam import ice_sheet, testing

r = np.repeat([0.375, 0.75, 1.5], 41)
h = r * np.tile(np.linspace(-1.2, 1.2, 41), 3)       # centre height above the surface
text = "".join("%r %r\n" % (a, b) for a, b in zip(r, h))
cpp = np.array(subprocess.run([sys.argv[1]], input=text, capture_output=True, text=True, check=True).stdout.split(),
               dtype=float)
py = np.array([ice_sheet.submerged_volume(b, a) for a, b in zip(r, h)])   # (centre z, radius), surface z = 0
err = np.max(np.abs(cpp - py) / (4.0 / 3.0 * math.pi * r ** 3))
testing.check(len(cpp) == len(r) and err <= 1e-14,
              "C++ and Python submerged volumes agree on %d (r, h): max difference %.1e of the sphere's volume "
              "(tol 1e-14)" % (len(r), err))
testing.check(abs(cpp[0] / (4.0 / 3.0 * math.pi * r[0] ** 3) - 1.0) < 1e-15 and cpp[40] == 0.0,
              "a submerged sphere has its whole volume under water, a dry one none")
testing.finish()
