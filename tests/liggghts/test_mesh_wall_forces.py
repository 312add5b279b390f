#!/usr/bin/python3
"""The force that fix mesh/surface/stress reports on the hull is equal and opposite to
the wall forces on the particles:
 - spheres resting on a plate under gravity: the plate carries their weight
   (to 1e-6, the residual of the damped settling);
 - a plate moving at constant speed pushes free spheres (no gravity): the impulse on
   the plate, summed step by step, equals minus the particles' momentum gain (1e-6).
Usage: test_mesh_wall_forces.py LIGGGHTS_ICE_BINARY"""
import math
import os
import sys

import numpy as np

from icefoam import liggghts as lr
from icefoam import testing

binary = sys.argv[1]


def plate_stl(path, corners):
    """Two triangles, normal by the right-hand rule of the corner order."""
    a, b, c, d = [np.array(p, float) for p in corners]
    with open(path, "w") as f:
        f.write("solid plate\n")
        for tri in ((a, b, c), (a, c, d)):
            n = np.cross(tri[1] - tri[0], tri[2] - tri[0])
            n /= np.linalg.norm(n)
            f.write(" facet normal %g %g %g\n  outer loop\n" % tuple(n))
            for p in tri:
                f.write("   vertex %g %g %g\n" % tuple(p))
            f.write("  endloop\n endfacet\n")
        f.write("endsolid plate\n")


DT = 1e-4
MASS = 900 * math.pi * 0.75**3 / 6

# spheres resting on a horizontal plate at z = 0
wd = __import__("tempfile").mkdtemp(prefix="ice_mesh_")
plate_stl(os.path.join(wd, "plate.stl"), [(-5, -5, 0), (5, -5, 0), (5, 5, 0), (-5, 5, 0)])
script = lr.preamble((-6, 6, -6, 6, -2, 4)) + """
lattice sc 1.0 origin 0 0 0.4
region row block -2 2 -2 2 0.3 0.5 units box
create_atoms 1 region row units box
set group all diameter 0.75 density 900
timestep {dt}
fix plate all mesh/surface/stress file plate.stl type 1
fix wall all wall/gran model hertz tangential history mesh n_meshes 1 meshes plate
fix integ all nve/sphere
fix grav all gravity 9.81 vector 0 0 -1
fix damp all viscous 500
run 30000
variable n equal count(all)
print "LOAD $(f_plate[3]) ATOMS $(count(all))"
""".format(dt=DT)
wd, out = lr.run(binary, script, workdir=wd)
load = float(out.split("LOAD")[-1].split()[0])
natoms = int(out.split("ATOMS")[-1].split()[0])
testing.check_close("plate load = weight of %d resting spheres" % natoms, -load, natoms * MASS * 9.81, 1e-6)

# a vertical plate at x = -1 moving +x at 1 m/s into a free row of spheres
wd = __import__("tempfile").mkdtemp(prefix="ice_mesh_")
plate_stl(os.path.join(wd, "push.stl"), [(-1, -3, -2), (-1, 3, -2), (-1, 3, 2), (-1, -3, 2)])
steps = 8000
script = lr.preamble((-3, 12, -4, 4, -3, 3)) + """
create_atoms 1 single 0.0 0 0 units box
create_atoms 1 single 1.5 0.2 0 units box
create_atoms 1 single 3.0 -0.2 0.1 units box
set group all diameter 0.75 density 900
timestep {dt}
fix push all mesh/surface/stress file push.stl type 1
fix wall all wall/gran model hertz tangential history mesh n_meshes 1 meshes push
fix drive all move/mesh mesh push linear 1 0 0
fix integ all nve/sphere
variable px equal vcm(all,x)*mass(all)
fix log all print 1 "$(step) ${{px}} $(f_push[1])" file push.txt screen no
run {steps}
""".format(dt=DT, steps=steps)
wd, out = lr.run(binary, script, workdir=wd)
log = lr.read_table(os.path.join(wd, "push.txt"))
momentum_gain = log[-1, 1] - log[0, 1]
impulse_on_plate = log[:, 2].sum() * DT
if momentum_gain <= 0:
    testing.fail("the moving plate did not push the spheres")
testing.check_close("impulse on the moving plate = -momentum gain of the spheres", -impulse_on_plate, momentum_gain, 1e-6)
testing.finish()
