#!/usr/bin/python3
"""Energy of a spinning bonded pair (issue 20, item 4): fix bond/parallel turns the
shear-force and bending-moment histories about the bond axis by the spheres' mean spin
every step. A first-order turn, v + theta n x v, lengthens them by sqrt(1 + theta^2)
per step, a steady energy source; the exact turn keeps their length.
Two 0.75 m spheres bonded end to end (no contacts, no gravity) both spin at 20 rad/s
about the bond axis while they vibrate in the bond's bending mode (equal and opposite
spins of 0.1 rad/s across the axis: the centres stay put, the bending moment turns with
the spin, and nothing else exchanges energy with the spin about the axis). Over 20 000
steps of 2e-4 s (0.44 of the bond limit, theta = 4e-3 per step) the total energy,
kinetic + rotational + bond strain energy, keeps its mean: last quarter against first
quarter within 1e-3 of the vibration's energy (the first-order turn gained about 0.1).
Usage: test_bond_spin.py LIGGGHTS_ICE_BINARY"""
import math
import os
import sys

from icefoam import liggghts as lr
from icefoam import testing

import bonded_pair

binary = sys.argv[1]
SPIN, W, DT, STEPS = 20.0, 0.1, 2e-4, 20000
D, RHO = 0.75, 900.0
INERTIA = 0.4 * RHO * math.pi / 6 * D**3 * (D / 2)**2

script = bonded_pair.pair() + """
timestep {dt}
fix bonds all bond/parallel youngs_modulus 1e9 stiffness_ratio 2.5 tensile_strength 1e12 shear_strength 1e12
fix integ all nve/sphere
fix s1 first move rotate 0 0 0 {spin} 0 {mw} {period:.15g}
fix s2 second move rotate 0.75 0 0 {spin} 0 {w} {period:.15g}
run 1
unfix s1
unfix s2
compute spin all erotate/sphere
variable energy equal ke+c_spin+f_bonds[5]
fix log all print 20 "$(step) ${{energy}}" file energy.txt screen no
run {steps}
""".format(dt=DT, spin=SPIN, w=W, mw=-W, period=2 * math.pi / math.hypot(SPIN, W), steps=STEPS)
wd, _ = lr.run(binary, script)
step, e = lr.read_table(os.path.join(wd, "energy.txt")).T
vibration = INERTIA * W**2
first, last = e[step <= step[0] + 0.25 * STEPS].mean(), e[step >= step[0] + 0.75 * STEPS].mean()
print("energy %.12g J at the start (spin %.6g J), vibration %.4g J; mean of the last quarter minus the first %.4g J"
      % (e[0], e[0] - vibration, vibration, last - first))
testing.check_within("energy drift over the run, in units of the vibration's energy", (last - first) / vibration, 0.0, 1e-3)
testing.finish()
