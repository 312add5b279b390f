#!/usr/bin/python3
"""A bonded two-layer ice sheet (HCP, 0.75 m spheres, 900 kg/m^3) released 2 cm above
its equilibrium in still water (1025 kg/m^3) settles at its hydrostatic draft: submerged volume / volume =
rho_i/rho_w (2 %), centre height at the static equilibrium of the spheres' caps (2 %
of the thickness); over a long run it neither drifts nor spins up (kinetic and rotational energy settle
below 1 % of its weight times 1 cm), and no bond breaks.
Usage: test_floating_sheet.py LIGGGHTS_ICE_BINARY"""
import math
import os
import re
import sys


from icefoam import liggghts as lr
from icefoam import testing

binary = sys.argv[1]
R, RHO_I, RHO_W = 0.375, 900.0, 1025.0
LAYER = 0.75 * math.sqrt(8.0 / 3.0) / 2      # HCP layer spacing (lattice hcp 0.75)


def cap(h):
    """Submerged volume of a sphere whose centre is h above the surface."""
    s = min(max(R - h, 0.0), 2 * R)
    return math.pi * s * s * (3 * R - s) / 3


# equilibrium: sum of caps = mass / rho_w, for the two layers at z0 and z0 + LAYER
target = 2 * RHO_I / RHO_W * 4.0 / 3.0 * math.pi * R**3
lo, hi = -2.0, 1.0
for _ in range(100):
    z0 = 0.5 * (lo + hi)
    lo, hi = (z0, hi) if cap(z0) + cap(z0 + LAYER) > target else (lo, z0)
z_centre = z0 + 0.5 * LAYER

script = lr.preamble((-2, 13, -2, 12, -4, 3), procs="2 1 1") + """
lattice hcp 0.75 origin 0 0 0
region sheet block 0 13 0 5 -0.1 0.6 units lattice
create_atoms 1 region sheet
set group all diameter 0.75 density 900
displace_atoms all move 0 0 {dz} units box
timestep 7e-5
fix bonds all bond/parallel youngs_modulus 1e9 stiffness_ratio 2.5 tensile_strength 3e6 shear_strength 3e6 gap 0.0075
fix integ all nve/sphere
fix grav all gravity 9.81 vector 0 0 -1
fix water all fluid/force still_water level 0 density 1025 gravity 9.81 drag 0.5 update_every 20 hold field
compute spin all erotate/sphere
variable zc equal xcm(all,z)
variable xc equal xcm(all,x)
variable yc equal xcm(all,y)
variable vsub equal f_water[5]
variable ke equal ke
variable rot equal c_spin
fix log all print 1000 "$(time) ${{zc}} ${{xc}} ${{yc}} ${{vsub}} ${{ke}} ${{rot}} $(f_bonds[2])" file sheet.txt screen no
thermo 20000
run 300000
""".format(dz=z_centre - 0.5 * LAYER + 0.02)
wd, out = lr.run(binary, script, nprocs=2, timeout=1200)
log = lr.read_table(os.path.join(wd, "sheet.txt"))
natoms = int(re.search(r"Created (\d+) atoms", out).group(1))
volume = natoms * 4.0 / 3.0 * math.pi * R**3
tail = log[log[:, 0] > 0.8 * log[-1, 0]]
testing.check_close("submerged fraction (last 20 %% of %.0f s)" % log[-1, 0], tail[:, 4].mean() / volume, RHO_I / RHO_W, 0.02)
err = abs(tail[:, 1].mean() - z_centre) / (2 * R + LAYER)
testing.check(err < 0.02, "draft: centre height %.4f m vs equilibrium %.4f m: %.2e of the thickness (tol 2e-2)"
        % (tail[:, 1].mean(), z_centre, err))
drift = math.hypot(log[-1, 2] - log[0, 2], log[-1, 3] - log[0, 3])
testing.check(drift < 1e-2, "horizontal drift %.2e m (tol 1e-2 m)" % drift)
energy_scale = natoms * RHO_I * 4.0 / 3.0 * math.pi * R**3 * 9.81 * 0.01   # weight x 1 cm
quarter = log[:, 0] / log[-1, 0]
second, last = log[(quarter > 0.25) & (quarter <= 0.5)], log[quarter > 0.75]
for name, col in (("kinetic", 5), ("rotational", 6)):
    # peaks over the last quarter against the second: settling, not spinning up
    growing = last[:, col].max() > max(second[:, col].max(), 1e-6 * energy_scale)
    small = last[:, col].max() < 1e-2 * energy_scale
    testing.check(small and not growing, "%s energy: peak %.3e J in the last quarter, %.3e J in the second "
            "(1 %% of weight x 1 cm = %.3e J)" % (name, last[:, col].max(), second[:, col].max(), 1e-2 * energy_scale))
testing.check(log[-1, 7] == 0, "no bond breaks in still water (%d broke)" % log[-1, 7])
testing.finish()
