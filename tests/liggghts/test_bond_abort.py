#!/usr/bin/python3
"""Aborts of fix bond/parallel reach the log file and stderr (issue 20, item 4).
LIGGGHTS's error->one printed only to the failing rank's (buffered) stdout and killed
the job with MPI_Abort: with `mpirun ... -log log.x > out 2> err` the log ended early
and nothing but MPI's banner survived. On 2 ranks, stdout and stderr redirected to
files and -log set, each abort must leave its message in the log file and in stderr:
 - a time step past the bond stability limit,
 - a bond partner missing (the atom deleted, found by the other rank),
 - a non-finite bond load (an atom given an infinite velocity),
 - a blown-up run (an atom far faster than max_speed).
Usage: test_bond_abort.py LIGGGHTS_ICE_BINARY"""
import os
import subprocess
import sys
import tempfile

from icefoam import liggghts as lr
from icefoam import testing

import bonded_pair

binary = sys.argv[1]
PAIR = bonded_pair.pair(procs="2 1 1", x1=-0.3).replace("{", "{{").replace("}", "}}") + """
timestep {dt}
fix bonds all bond/parallel youngs_modulus 1e9 stiffness_ratio 2.5 tensile_strength 1e12 shear_strength 1e12 gap 0.0075
fix integ all nve/sphere
thermo 1
run 1
"""
CASES = {
    "time step past the limit": (PAIR.format(dt=1.0), "exceeds the bond stability limit"),
    "missing partner": (PAIR.format(dt=1e-5) + "delete_atoms group first compress no\nrun 1\n", "bond partner 1 of atom 2"),
    "non-finite load": (PAIR.format(dt=1e-5) + "variable big equal 1e308*10\nvelocity second set v_big 0 0\nrun 2\n",
                        "non-finite load"),
    "blown-up run": (PAIR.format(dt=1e-5) + "velocity second set 0 500 0\nrun 2\n", "the run has blown up"),
}
for what, (script, message) in CASES.items():
    wd = tempfile.mkdtemp(prefix="ice_abort_")
    with open(os.path.join(wd, "in.test"), "w") as f:
        f.write(script)
    with open(os.path.join(wd, "out"), "w") as out, open(os.path.join(wd, "err"), "w") as err:
        p = subprocess.run(["mpirun", "-np", "2", os.path.abspath(binary), "-in", "in.test", "-log", "log.x"], cwd=wd,
                           env=dict(os.environ, **lr.MPI_ENV), stdout=out, stderr=err, timeout=120)
    texts = {name: open(os.path.join(wd, name), errors="replace").read() if os.path.exists(os.path.join(wd, name)) else ""
             for name in ("log.x", "err", "out")}
    testing.check(p.returncode != 0, "%s: the run fails (rc %d)" % (what, p.returncode))
    for name, label in (("log.x", "the log file"), ("err", "stderr")):
        testing.check(message in texts[name], "%s: '%s' in %s" % (what, message, label),
                      "" if message in texts[name] else "%s holds:\n%s" % (label, texts[name][-1500:]))
testing.finish()
