#!/usr/bin/python3
"""Lindqvist's formula, checked against limits that follow from its derivation and
against the ice-tank resistance of the paper's hull (Ni et al. 2020, Sec. 3).
Usage: test_lindqvist.py"""
import math

from icefoam import lindqvist as lq
from icefoam import testing
from icefoam.case import KNOT
from icefoam.materials import DEFAULT as M

hull = dict(length=124.0, breadth=22.0, draught=7.8, stem_angle=20.0, waterline_angle=34.0)
r0 = lq.resistance(thickness=1.5, speed=0.0, friction=0.0, **hull)
# frictionless crushing is the vertical-wedge load 0.5 sigma h^2 tan(phi)
exact = 0.5 * 0.5e6 * 1.5**2 * math.tan(math.radians(20))
testing.check(abs(r0["crushing"] / exact - 1) < 1e-12, "crushing, mu = 0: 0.5 sigma_b h^2 tan(phi)",
      "%.6g vs %.6g N" % (r0["crushing"], exact))
# frictionless submersion is the buoyancy work term alone
exact = (M["rho_water"] - M["rho_ice"]) * M["gravity"] * 1.5 * 22 * 7.8 * (22 + 7.8) / (22 + 2 * 7.8)
testing.check(abs(r0["submersion"] / exact - 1) < 1e-12, "submersion, mu = 0: (rho_w - rho_i) g h B T(B+T)/(B+2T)",
      "%.6g vs %.6g N" % (r0["submersion"], exact))
psi = math.degrees(math.atan(math.tan(math.radians(20)) / math.sin(math.radians(34))))
testing.check(abs(r0["normal_angle"] - psi) < 1e-12, "normal angle psi = atan(tan(phi)/sin(alpha))", "%.3f deg" % psi)
# scaling laws: crushing ~ h^2, bending ~ h^1.5, submersion ~ h (mu = 0)
r1 = lq.resistance(thickness=3.0, speed=0.0, friction=0.0, **hull)
for part, power in (("crushing", 2.0), ("bending", 1.5), ("submersion", 1.0)):
    ratio = r1[part] / r0[part]
    testing.check(abs(ratio / 2**power - 1) < 1e-12, "%s scales as h^%g" % (part, power), "ratio %.6f" % ratio)
# speed factor: linear in v
rv = [lq.resistance(thickness=1.5, speed=v * KNOT, **hull)["total"] for v in (0, 3, 5, 7)]
slope1, slope2 = (rv[2] - rv[1]) / 2, (rv[3] - rv[2]) / 2
testing.check(abs(slope1 / slope2 - 1) < 1e-12, "resistance rises linearly with speed", "%.4g, %.4g N/kn" % (slope1, slope2))
# the paper's ice tank: about 2.0 MN at 5 kn in 1.5 m ice. An empirical formula with
# textbook ice properties should land within a factor of 2.
r5 = lq.resistance(thickness=1.5, speed=5 * KNOT, friction=0.15, **hull)["total"]
testing.check(1.0e6 < r5 < 4.0e6, "5 kn, 1.5 m: within a factor 2 of the ice tank's 2.0 MN", "%.3g N" % r5)
testing.finish()
