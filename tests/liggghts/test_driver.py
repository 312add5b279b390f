#!/usr/bin/python3
"""liggghts-ice behaves like the stock liggghts front end, with our styles added:
-help lists them, input comes from -in or stdin, -var sets variables, -log and
-screen redirect output, unknown styles give LIGGGHTS's usual error.
Usage: test_driver.py LIGGGHTS_ICE_BINARY"""
import os
import subprocess
import sys
import tempfile

from icefoam import liggghts as lr
from icefoam import testing

binary = sys.argv[1]
env = dict(os.environ, **lr.MPI_ENV)


def run(args, stdin=None, cwd=None):
    p = subprocess.run([binary] + args, input=(stdin or "").encode(), capture_output=True, env=env, cwd=cwd,
                       timeout=120)
    return p.returncode, (p.stdout + p.stderr).decode(errors="replace")


def expect(condition, name, output=""):
    """A check that shows the run's output when it fails."""
    if not testing.check(condition, name):
        print(output[-1500:])


rc, out = run(["-help"])
expect("bond/parallel" in out and "nve/sphere" in out, "-help lists fix bond/parallel and the stock styles", out)

two_spheres = lr.preamble((-2, 3, -2, 2, -2, 2)) + """
create_atoms 1 single 0 0 0 units box
create_atoms 1 single 0.75 0 0 units box
set group all diameter 0.75 density 900
timestep 1e-5
fix bonds all bond/parallel youngs_modulus ${E} stiffness_ratio 2.5 tensile_strength 3e6 shear_strength 3e6
fix integ all nve/sphere
run 10
print "BONDS $(f_bonds[1]) E ${E}"
"""
wd = tempfile.mkdtemp(prefix="ice_driver_")
rc, out = run(["-var", "E", "2e9", "-log", "mylog.txt"], stdin=two_spheres, cwd=wd)
expect(rc == 0 and "BONDS 1 E 2e9" in out
       and os.path.exists(os.path.join(wd, "mylog.txt")), "input on stdin, -var, -log", out)

with open(os.path.join(wd, "in.two"), "w") as f:
    f.write(two_spheres)
rc, out = run(["-in", "in.two", "-var", "E", "1e9", "-screen", "screen.txt", "-echo", "screen"], cwd=wd)
screen = open(os.path.join(wd, "screen.txt")).read() if os.path.exists(os.path.join(wd, "screen.txt")) else ""
expect(rc == 0 and "BONDS 1 E 1e9" in screen and "fix bonds all" in screen, "-in, -screen, -echo", out + screen)

for nprocs in (1, 2):
    _, out = lr.run(binary, two_spheres.replace("${E}", "1e9"), nprocs=nprocs)
    expect("BONDS 1 E" in out, "our fix runs under mpirun -np %d" % nprocs, out)

rc, out = run([], stdin=two_spheres.replace("bond/parallel", "bond/paralel").replace("${E}", "1e9"))
expect(rc != 0 and 'Invalid fix style: "bond/paralel"' in out,
       "an unknown fix style gives LIGGGHTS's 'Invalid fix style' error", out)

rc, out = run([], stdin=two_spheres.replace("youngs_modulus ${E}", "youngs_modulus 1e9 tensile 3"))
expect(rc != 0 and "unknown keyword 'tensile'" in out and "tensile_strength" in out,
       "a bad keyword names itself and lists the valid ones", out)
testing.finish()
