#!/usr/bin/python3
"""The rolling friction of the ice model (materials.in ice_rolling_friction, the epsd2 model
that cases/common/DEM/in.ice_contact switches on for the particle pairs and hands the hull
wall as rolling_model): a sphere set sliding at V0 on a mesh plate under gravity; friction
mu = 0.15 makes it roll without slip after V0 / (g (7/2 mu - 5/2 mu_r)): 0.19 s at mu_r = 0
(at 5/7 V0), 0.37 s at mu_r = 0.1.
 - mu_r = 0.1: the resisting moment mu_r R m g decelerates it at a = (5/7) mu_r g
   (m a = F, I alpha = -F R - mu_r R m g, a = alpha R, I = 2/5 m R^2), fitted over
   0.45-0.95 s, within 1e-3 (the Hertz overlap shortens the lever arm by about 1e-4 R);
 - mu_r = 0 (the default): it rolls on at 5/7 V0, within 1e-3.
Usage: test_rolling_friction.py LIGGGHTS_ICE_BINARY"""
import os
import sys
import tempfile

import numpy as np

from icefoam import liggghts as lr
from icefoam import stl, testing

binary = sys.argv[1]
G, R, V0, MU_R = 9.81, 0.375, 1.0, 0.1


def roll(mu_r):
    """Times and x speeds of the sphere set sliding from x = -4 at V0."""
    wd = tempfile.mkdtemp(prefix="ice_roll_")
    a, b, c, d = (-5, -2, 0), (5, -2, 0), (5, 2, 0), (-5, 2, 0)    # normal +z
    stl.write_stl(os.path.join(wd, "plate.stl"), [(a, b, c), (a, c, d)], "plate")
    script = "variable ice_rolling_friction index %g\n" % mu_r + lr.preamble((-6, 6, -3, 3, -1, 2)) + """
create_atoms 1 single -4 0 {R} units box
set group all diameter {d} density 900
velocity all set {v} 0 0
timestep 1e-4
fix plate all mesh/surface/stress file plate.stl type 1
fix wall all wall/gran model hertz tangential history rolling_friction ${{rolling_model}} mesh n_meshes 1 meshes plate
fix integ all nve/sphere
fix grav all gravity {g} vector 0 0 -1
variable vx equal vcm(all,x)
fix log all print 100 "$(step*dt) ${{vx}}" file roll.txt screen no
run 10000
""".format(R=R, d=2 * R, v=V0, g=G)
    wd, out = lr.run(binary, script, workdir=wd)
    table = lr.read_table(os.path.join(wd, "roll.txt"))
    return table[:, 0], table[:, 1]


t, v = roll(MU_R)
fit = (t >= 0.45) & (t <= 0.95)
slope = np.polyfit(t[fit], v[fit], 1)[0]
testing.check_close("deceleration with mu_r %g against (5/7) mu_r g" % MU_R, -slope, 5.0 / 7.0 * MU_R * G, 1e-3)

t, v = roll(0.0)
testing.check_close("speed after 1 s without rolling friction against 5/7 V0", v[-1], 5.0 / 7.0 * V0, 1e-3)
testing.finish()
