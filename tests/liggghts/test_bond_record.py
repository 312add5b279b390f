#!/usr/bin/python3
"""The broken_bonds file of fix bond/parallel (one line per broken bond: step tag_lo
tag_hi x y z mode):
 - two bonded spheres pulled apart, and sheared, past the strength: one line, the
   right bond, the step at which the bond count drops, the midpoint of the two centres
   at that step and the mode;
 - a plate broken by moving one end sideways, across the boundary of two subdomains, in
   two runs: every broken bond once, sorted, and the files of 1 and 2 ranks identical.
Usage: test_bond_record.py LIGGGHTS_ICE_BINARY"""
import os
import sys

from icefoam import liggghts as lr
from icefoam import testing

binary = sys.argv[1]
HEADER = "# step tag_lo tag_hi x y z mode"
BOND = "fix bonds all bond/parallel youngs_modulus 1e9 stiffness_ratio 2.5 tensile_strength 3e6 shear_strength 3e6"
DT, RATE, D = 1e-5, 0.5, 0.75


def read_record(path):
    with open(path) as f:
        lines = f.read().splitlines()
    if not lines or lines[0] != HEADER:
        testing.fail("%s: first line %r, expected %r" % (path, lines[0] if lines else None, HEADER))
    rows = [l.split() for l in lines[1:]]
    return lines, [(int(r[0]), int(r[1]), int(r[2]), float(r[3]), float(r[4]), float(r[5]), r[6]) for r in rows]


# atom 2 moves at RATE along x (tension) or y (shear) from (D, 0, 0); atom 1 stays at 0
for mode, velocity in (("tension", (RATE, 0)), ("shear", (0, RATE))):
    script = lr.preamble((-2, 3, -2, 2, -2, 2)) + """
create_atoms 1 single 0 0 0 units box
create_atoms 1 single {d} 0 0 units box
set group all diameter {d} density 900
group second id 2
timestep {dt}
{bond} broken_bonds broken.txt
fix drive second move linear {vx} {vy} 0
variable broken equal f_bonds[2]
fix log all print 1 "$(step) ${{broken}}" file breaks.txt screen no
run 1500
""".format(d=D, dt=DT, bond=BOND, vx=velocity[0], vy=velocity[1])
    wd, _ = lr.run(binary, script)
    breaks = lr.read_table(os.path.join(wd, "breaks.txt"))
    broke = breaks[breaks[:, 1] > 0]
    if len(broke) == 0:
        testing.fail("%s: the bond never broke" % mode)
    step = int(broke[0, 0])
    lines, rows = read_record(os.path.join(wd, "broken.txt"))
    if len(rows) != 1:
        testing.fail("%s: expected one broken bond in the record, got %d" % (mode, len(rows)))
    s, lo, hi, x, y, z, m = rows[0]
    disp = RATE * DT * s
    expected = (0.5 * (D + disp * (mode == "tension")), 0.5 * disp * (mode == "shear"), 0.0)
    ok = (s, lo, hi, m) == (step, 1, 2, mode) and max(abs(p - q) for p, q in zip((x, y, z), expected)) < 2e-6
    testing.check(ok, "%s: record '%s' (expected step %d, bond 1 2, midpoint %.6f %.6f %.6f, %s)"
                  % (mode, lines[1], step, expected[0], expected[1], expected[2], mode))

# 13 x 4 spheres, numbered the same on any number of ranks (one create_atoms per atom):
# one end held, the other moved sideways in the plane, in two runs. The boundary of
# 'processors 2 1 1' (x = 8.625 m) cuts the bonds next to the moved end, which break.
atoms = "".join("create_atoms 1 single %g %g 0 units box\n" % (0.75 * i, 0.75 * j) for i in range(13) for j in range(4))
PLATE = atoms + """set group all diameter 0.75 density 900
timestep 1e-4
{bond} broken_bonds broken.txt
region held block INF 0.1 INF INF INF INF units box
region end block 8.9 INF INF INF INF INF units box
group held region held
group end region end
group free subtract all held end
fix integ free nve/sphere
fix drive end move linear 0 2 0
variable broken equal f_bonds[2]
run 600
run 900
print "BROKEN ${{broken}}"
""".format(bond=BOND)
records = {}
for nprocs in (1, 2):
    wd, out = lr.run(binary, lr.preamble((-2, 19.25, -2, 6, -3, 3), "%d 1 1" % nprocs) + PLATE, nprocs=nprocs)
    broken = int(float(out.split("BROKEN")[-1].split()[0]))
    lines, rows = read_record(os.path.join(wd, "broken.txt"))
    records[nprocs] = lines
    bonds = [(lo, hi) for _, lo, hi, _, _, _, _ in rows]
    keys = [(s, lo, hi) for s, lo, hi, _, _, _, _ in rows]
    ok = (len(rows) == broken and len(set(bonds)) == len(bonds) and keys == sorted(keys)
          and all(lo < hi for lo, hi in bonds) and all(m in ("tension", "shear") for *_, m in rows))
    testing.check(ok and broken >= 5, "plate on %d rank(s): %d bonds broken (f_bonds[2] %d), each once, sorted by "
                  "step and tags, steps %d to %d" % (nprocs, len(rows), broken, keys[0][0] if keys else -1,
                                                     keys[-1][0] if keys else -1))
    testing.check(any(abs(x - 8.625) < 0.1 for _, _, _, x, _, _, _ in rows),
                  "plate on %d rank(s): a bond across the subdomain boundary broke" % nprocs)
    testing.check(any(s > 600 for s, *_ in rows) and any(s <= 600 for s, *_ in rows),
                  "plate on %d rank(s): breaks in both runs" % nprocs)
if not testing.check(records[1] == records[2], "the records of 1 and 2 ranks are identical (%d lines)" % len(records[1])):
    print("%s\n---\n%s" % ("\n".join(records[1]), "\n".join(records[2])))
testing.finish()
