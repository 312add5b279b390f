#!/usr/bin/python3
"""fix bond/parallel weibull_modulus: Weibull-distributed bond strengths.
 - Two bonded spheres pulled apart at a constant rate break at the displacement
   w sigma_t / k_n, with w the bond's strength factor computed here from the documented
   formula (splitmix64 hash of seed and tags, w = (-ln(1 - u))^(1/m) / Gamma(1 + 1/m)),
   for several seeds.
 - On a lattice of 5 400 bonds the factors have mean 1 and the Weibull
   coefficient of variation sqrt(Gamma(1 + 2/m) / Gamma(1 + 1/m)^2 - 1), within five
   standard errors, and 1 and 2 ranks draw the same factors for the same atom tags
   (the same statistics to the printed digit).
 - weibull_modulus between 0 and 1 is refused with a clear error.
Usage: test_bond_strength_spread.py LIGGGHTS_ICE_BINARY"""
import math
import os
import re
import sys

from icefoam import liggghts as lr
from icefoam import testing

binary = sys.argv[1]
E, SIGMA_T = 1e9, 3e6
D = 0.75
KN = E / D
DT, RATE = 1e-5, 0.5
M = 5.0
MASK = (1 << 64) - 1


def splitmix64(z):
    z = (z + 0x9E3779B97F4A7C15) & MASK
    z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & MASK
    z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & MASK
    return z ^ (z >> 31)


def strength_factor(seed, tag_a, tag_b, m):
    z = splitmix64(splitmix64(splitmix64(seed) ^ tag_a) ^ tag_b)
    u = ((z >> 11) + 0.5) / 2.0**53
    return (-math.log1p(-u)) ** (1 / m) / math.gamma(1 + 1 / m)


# 1. single bonds in tension
for seed in (1, 7, 12345):
    w = strength_factor(seed, 1, 2, M)
    rupture = w * SIGMA_T / KN
    steps = int(1.3 * rupture / (RATE * DT)) + 10
    script = lr.preamble((-2, 3, -2, 2, -2, 2)) + f"""
create_atoms 1 single 0 0 0 units box
create_atoms 1 single {D} 0 0 units box
set group all diameter {D} density 900
group second id 2
timestep {DT}
fix bonds all bond/parallel youngs_modulus {E} stiffness_ratio 2.5 tensile_strength {SIGMA_T} shear_strength {SIGMA_T} weibull_modulus {M:g} seed {seed}
fix drive second move linear {RATE} 0 0
variable broken equal f_bonds[2]
fix log all print 1 "$(step) ${{broken}}" file breaks.txt screen no
run {steps}
"""
    wd, _ = lr.run(binary, script)
    breaks = lr.read_table(os.path.join(wd, "breaks.txt"))
    broke = breaks[breaks[:, 1] > 0]
    if len(broke) == 0:
        testing.fail(f"seed {seed}: the bond (factor {w:.4f}) never broke within {steps} steps")
    testing.check_close(f"seed {seed}: rupture displacement with strength factor {w:.4f}", broke[0, 0] * RATE * DT, rupture, 0.01)

# 2. statistics of the factors on a lattice, 1 and 2 ranks; atoms one by one so that
# their tags do not depend on the ranks (as with read_data)
ATOMS = "\n".join(f"create_atoms 1 single {i * D} {j * D} {k * D} units box"
                   for i in range(20) for j in range(20) for k in range(5))
LATTICE = lr.preamble((-1, 15, -1, 15, -1, 4)) + ATOMS + f"""
set group all diameter {D} density 900
timestep {DT}
fix bonds all bond/parallel youngs_modulus {E} stiffness_ratio 2.5 tensile_strength {SIGMA_T} shear_strength {SIGMA_T} weibull_modulus {M:g} seed 3 gap 0.0075
run 0
"""
pattern = re.compile(r"created (\d+) bonds.*\n.*strength factors \(Weibull modulus 5, seed 3\): mean ([0-9.]+), "
                     r"coefficient of variation ([0-9.]+), minimum ([0-9.]+)")
stats = {}
for nprocs in (1, 2):
    wd, _ = lr.run(binary, LATTICE, nprocs=nprocs)
    log = open(os.path.join(wd, "log.test")).read()
    found = pattern.search(log)
    if not found:
        testing.fail(f"np {nprocs}: no 'strength factors' line after the bonds formed in {wd}/log.test")
    stats[nprocs] = found.groups()
n, mean, cov, low = int(stats[1][0]), float(stats[1][1]), float(stats[1][2]), float(stats[1][3])
cov_weibull = math.sqrt(math.gamma(1 + 2 / M) / math.gamma(1 + 1 / M) ** 2 - 1)
if n != 5400:
    testing.fail(f"{n} bonds formed on the 20 x 20 x 5 lattice, expected 5 400 (nearest neighbours)")
testing.check_close("mean strength factor", mean, 1.0, 5 * cov_weibull / math.sqrt(n))
# relative standard error of a sample standard deviation: sqrt((kurtosis - 1) / (4 n)),
# kurtosis 2.75 for m = 5
testing.check_close("coefficient of variation of the factors", cov, cov_weibull, 5 * math.sqrt(1.75 / (4 * n)))
if not 0.0 < low < 0.5:
    testing.fail(f"smallest of {n} factors is {low} (a Weibull m = 5 sample of this size reaches below 0.5)")
if stats[1] != stats[2]:
    testing.fail(f"1 and 2 ranks drew different factors: {stats[1]} vs {stats[2]}")
print(f"ok   np 1 and np 2 give the same factors: {n} bonds, mean {mean}, CoV {cov}, minimum {low}")

# 3. bad input
_, out = lr.run(binary, lr.preamble((-2, 3, -2, 2, -2, 2)) + f"""
create_atoms 1 single 0 0 0 units box
set group all diameter {D} density 900
fix bonds all bond/parallel youngs_modulus {E} stiffness_ratio 2.5 tensile_strength {SIGMA_T} shear_strength {SIGMA_T} weibull_modulus 0.5
run 0
""", expect_fail=True)
if "weibull_modulus must be 0 (uniform strengths) or >= 1" not in out:
    testing.fail("weibull_modulus 0.5 was not refused with the expected message")
print("ok   weibull_modulus 0.5 refused")

testing.finish()
