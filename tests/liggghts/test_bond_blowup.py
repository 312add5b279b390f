#!/usr/bin/python3
"""A blown-up run stops with a message naming the likely cause (issue 20, item 4).
A small bonded two-layer HCP sheet of 0.75 m spheres with the paper's contact model
(Hertz-Mindlin) and one loose sphere placed 60 % into a sheet sphere: the contact
throws them apart at hundreds of m/s. Without a guard LIGGGHTS ends such runs with
"Too many neighbor bins", lost atoms or a non-finite load far from the cause; fix
bond/parallel stops at the step a sphere passes max_speed (default 0.1 sqrt(E/rho),
105 m/s for ice) with an error that names the speed, the atom, where it is and the
likely causes, on 1 and 2 ranks alike.
Usage: test_bond_blowup.py LIGGGHTS_ICE_BINARY"""
import re
import sys

from icefoam import liggghts as lr
from icefoam import testing

binary = sys.argv[1]
SCRIPT = lr.preamble((-1, 7, -1, 6, -3, 3), procs="{procs}") + """
lattice hcp 0.75 origin 0 0 0
region sheet block 0 6 0 4 -0.1 0.6 units lattice
create_atoms 1 region sheet
create_atoms 1 single 2.25 1.3 0.25 units box
set group all diameter 0.75 density 900
variable last equal atoms
group loose id ${{last}}
group ice subtract all loose
fix bonds ice bond/parallel youngs_modulus 1e9 stiffness_ratio 2.5 tensile_strength 3e6 shear_strength 3e6 gap 0.0075
fix integ all nve/sphere
timestep 2e-5
thermo 100
run 3000
"""
messages = {}
for procs, nprocs in (("* * *", 1), ("2 1 1", 2)):
    try:
        _, out = lr.run(binary, SCRIPT.format(procs=procs), nprocs=nprocs, expect_fail=True, timeout=300)
    except lr.RunError as e:
        out = str(e)
    found = re.search(r"ERROR: (Fix bond/parallel: the run has blown up at step (\d+): atom (\d+) at .* moves at "
                      r"([0-9.eE+-]+) m/s, above max_speed ([0-9.eE+-]+) m/s.*Likely causes: .*)\(", out)
    testing.check(found is not None, "%d rank(s): stops with the blow-up message naming the speed and the causes" % nprocs,
                  "" if found else out[-2000:])
    testing.check("neighbor bins" not in out and "Lost atoms" not in out,
                  "%d rank(s): not the neighbour-bin or lost-atom error" % nprocs)
    if found:
        messages[nprocs] = found.group(2, 4)  # atom tags depend on the ranks (create_atoms)
        print("     step %s, atom %s at %s m/s (bound %s m/s)" % found.group(2, 3, 4, 5))
        for cause in ("time step too large for the bonds", "contacts", "damping", "overlapped strongly"):
            testing.check(cause in found.group(1), "%d rank(s): names '%s'" % (nprocs, cause))
if len(messages) == 2:
    testing.check(messages[1] == messages[2], "1 and 2 ranks stop at the same step at the same speed",
                  "%s against %s" % (messages[1], messages[2]))
testing.finish()
