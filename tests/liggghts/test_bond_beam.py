#!/usr/bin/python3
"""A chain of bonded spheres is an Euler-Bernoulli beam of bending stiffness E*I_bond.
Cantilever with an end load: tip deflection FL^3/(3EI). Simply supported beam with a
central load (three-point bending): FL^3/(48EI).
Tolerance 1 %: the chain differs from the continuous beam by its midpoint-rule sum of
bond rotations (L0^2/(4L^2) = 0.06 % for 20 bonds), by the shear compliance of the
bonds ((N-1)/(k_s A) against L^3/(3EI): 0.12 %), and by geometric non-linearity at
deflection/length = 1 % (~1e-4); the run is damped until the residual motion is below 0.1 %.
Usage: test_bond_beam.py LIGGGHTS_ICE_BINARY"""
import math
import os
import sys

from icefoam import liggghts as lr
from icefoam import testing

binary = sys.argv[1]
E, RATIO = 1e9, 2.5
D, RHO = 0.75, 900.0
N = 21                                 # spheres; 20 bonds
L = (N - 1) * D
R = D / 2
EI = E * math.pi * R**4 / 4
MASS = RHO * math.pi * D**3 / 6
OMEGA1 = 1.875**2 * math.sqrt(EI / (MASS / D * L**4))   # first cantilever mode
GAMMA = 2 * OMEGA1 * MASS                               # about critical for that mode
DT = 1e-4

CASES = {
    # name: (expected deflection per unit load, support commands, loaded atom)
    "cantilever": (L**3 / (3 * EI), """
group clamp id 1
group free subtract all clamp
fix integ free nve/sphere
""", N),
    "three-point": (L**3 / (48 * EI), """
group pin id 1
group roller id {n}
fix integ all nve/sphere
fix pin pin setforce 0 0 0
fix roller roller setforce NULL 0 0
""".format(n=N), (N + 1) // 2),
}

for name, (compliance, supports, loaded) in CASES.items():
    force = 0.01 * L / compliance      # deflection of 1 % of the span
    script = lr.preamble((-1, L + 1, -1, 1, -2, 2)) + """
lattice sc {d}
region line block -0.5 {n} -0.5 0.5 -0.5 0.5 units lattice
create_atoms 1 region line
set group all diameter {d} density {rho}
timestep {dt}
fix bonds all bond/parallel youngs_modulus {E} stiffness_ratio {ratio} tensile_strength 1e9 shear_strength 1e9
{supports}
group load id {loaded}
fix push load addforce 0 0 {f}
fix damp all viscous {gamma}
variable dz equal z[{loaded}]
variable vz equal vz[{loaded}]
fix out all print 500 "$(step) ${{dz}} ${{vz}}" file tip.txt screen no
run {steps}
""".format(d=D, n=N - 0.5, rho=RHO, dt=DT, E=E, ratio=RATIO, supports=supports, loaded=loaded,
           f=-force, gamma=GAMMA, steps=int(12 * 2 * math.pi / OMEGA1 / DT))
    wd, _ = lr.run(binary, script)
    tip = lr.read_table(os.path.join(wd, "tip.txt"))
    deflection = -tip[-1, 1]
    drift = abs(tip[-1, 1] - tip[-5, 1]) / deflection
    if drift > 1e-3:
        testing.fail("%s: not settled, deflection still changes by %.2e" % (name, drift))
    testing.check_close("%s: deflection under %.0f N" % (name, force), deflection, force * compliance, 0.01)

testing.finish()
