#!/usr/bin/python3
"""Two bonded spheres loaded in tension, shear, torsion and bending at a constant
rate: the bond load follows the parallel-bond stiffness and the bond ruptures when
sigma = F_n/A + |M_b| R/I or tau = |F_s|/A + |M_t| R/J reaches its strength.
Usage: test_bond_pair.py LIGGGHTS_ICE_BINARY"""
import math
import os
import sys


from icefoam import liggghts as lr
from icefoam import testing

binary = sys.argv[1]
E, RATIO, SIGMA_T, TAU_S = 1e9, 2.5, 3e6, 3e6
D = 0.75
L0 = D
R = D / 2                        # bond radius, lambda = 1
A, I = math.pi * R**2, math.pi * R**4 / 4
J = 2 * I
KN = E / L0                      # normal stiffness per area
KS = KN / RATIO
LA = LB = L0 / 2                 # lever arms to the bond mid plane
DT = 1e-5
RATE = 0.5                       # m/s or rad/s
TOL = 0.01                       # the 1 %

# mode: (fix move for atom 2, displacement per unit rate*time, expected loads on atom 1,
#        predicted rupture displacement, rupture kind column)
MODES = {
    "tension": ("linear %g 0 0" % RATE, {"fx": KN * A}, SIGMA_T / KN, "tension"),
    "shear": ("linear 0 %g 0" % RATE, {"fy": KS * A}, TAU_S / KS, "shear"),
    "torsion": ("rotate 0.75 0 0 1 0 0 %.12g" % (2 * math.pi / RATE), {"tqx": KS * J}, TAU_S / (KS * R), "shear"),
    "bending": ("rotate 0.75 0 0 0 0 1 %.12g" % (2 * math.pi / RATE),
                {"tqz": KN * I - KS * A * LA * LB, "fy": -KS * A * LB}, SIGMA_T / (KN * R), "tension"),
}

for mode, (move, stiffness, rupture, kind) in MODES.items():
    steps = int(1.3 * rupture / (RATE * DT))
    script = lr.preamble((-2, 3, -2, 2, -2, 2)) + """
create_atoms 1 single 0 0 0 units box
create_atoms 1 single 0.75 0 0 units box
set group all diameter 0.75 density 900
group second id 2
timestep {dt}
fix bonds all bond/parallel youngs_modulus {E} stiffness_ratio {ratio} tensile_strength {st} shear_strength {ss}
fix drive second move {move}
variable broken equal f_bonds[2]
variable tension equal f_bonds[3]
variable shear equal f_bonds[4]
fix log all print 1 "$(step) ${{broken}} ${{tension}} ${{shear}}" file breaks.txt screen no
dump d all custom 20 dump.bond id x y z fx fy fz tqx tqy tqz
run {steps}
""".format(dt=DT, E=E, ratio=RATIO, st=SIGMA_T, ss=TAU_S, move=move, steps=steps)
    wd, _ = lr.run(binary, script)

    breaks = lr.read_table(os.path.join(wd, "breaks.txt"))
    broke = breaks[breaks[:, 1] > 0]
    if len(broke) == 0:
        testing.fail("%s: the bond never broke within %d steps" % (mode, steps))
    step_break = broke[0, 0]
    # the bond breaks in the first step whose displacement exceeds the strength
    testing.check_close("%s: rupture displacement" % mode, step_break * RATE * DT, rupture, TOL)
    col = 2 if kind == "tension" else 3
    if broke[0, col] != 1:
        testing.fail("%s: expected a %s rupture, got tension=%d shear=%d" % (mode, kind, broke[0, 2], broke[0, 3]))

    for quantity, k in stiffness.items():
        ratios = []
        for step, atoms in lr.read_dump(os.path.join(wd, "dump.bond")):
            disp = step * RATE * DT
            if 0.2 * rupture < disp < 0.95 * rupture:
                ratios.append(atoms[quantity][0] / (k * disp))
        if not ratios:
            testing.fail("%s: no dump frames before rupture" % mode)
        testing.check_close("%s: %s / (stiffness x displacement), worst frame" % (mode, quantity),
                 max(ratios, key=lambda q: abs(q - 1)), 1.0, TOL)
    # after rupture the spheres carry no load
    last = lr.read_dump(os.path.join(wd, "dump.bond"))[-1][1]
    loads = max(abs(last[q][0]) for q in ("fx", "fy", "fz", "tqx", "tqy", "tqz"))
    if loads > 1e-6:
        testing.fail("%s: atom 1 still loaded after rupture (%g)" % (mode, loads))

testing.finish()
