#!/usr/bin/python3
"""fix active/zone (issue 16): sleeping ice wakes without a jump in force or energy.
A square-packed plate of 40 x 6 bonded 0.75 m spheres 5 mm apart, at rest (no gravity, no
water, unbreakable undamped bonds, elastic Hertz contacts that the wave never closes) is struck at one end (its first column given 0.5 m/s
along the plate); the compression wave runs half the plate in 240 steps. In the reference
run every atom is integrated; in the others all atoms but the struck column (the zone)
fall asleep before the strike and must wake as the wave loads them (wake_force 1 kN;
checks every step). Checks:
 - the plate really slept and woke: most atoms asleep before the strike, the wave's atoms
   woken by load, the far end still asleep at the end;
 - no jump in energy: the total energy (kinetic, rotational, bond strain) keeps its value
   at the strike within 1e-3 at every logged step (a sleeper that a loaded neighbour pushes
   is a fixed wall, which does no work; one that wakes starts from rest, unloaded by the
   other sleepers);
 - the same motion: displacements within 5 % of the reference's largest (a loaded sleeper
   moves one step late: the strike's first neighbour is held for a step, 2 % measured) and
   the wave's front (5 % of the largest displacement) within one lattice spacing (below the
   wake force the dispersive precursor ahead of the front does not wake the sleepers);
 - 1 and 2 ranks (split along the plate, so the wave crosses the ranks' boundary) agree to
   1e-9 of the largest displacement, and a run stopped by a restart file and resumed agrees
   with the uninterrupted one to the same tolerance;
 - rest_for (a harmonic oscillator beside a sphere at rest, 1 and 2 ranks): an atom falls
   asleep only after it has been at rest at every check for rest_for steps, at the rebuild
   after that (so a resting sphere sleeps at step rest_for + 2, counted across a restart
   file the same), and a sphere carried by a wave does not fall asleep at its turning
   points, where it is momentarily slower than rest_speed: with rest_for longer than that
   window it keeps its harmonic motion, with rest_for 1 it is caught at a turning point;
 - a missing group, a zone variable that is not atom-style and a missing keyword stop the
   run with a message that names them.
Usage: test_active_zone.py LIGGGHTS_ICE_BINARY"""
import os
import re
import sys

import numpy as np

from icefoam import liggghts as lr
from icefoam import testing

binary = sys.argv[1]
D, NX, NY, DT, STEPS, CHECK = 0.75, 40, 6, 5e-5, 240, 1

A = D + 0.005  # lattice spacing: bonded (gap below 0.0075 m), never in contact (the wave's strain is 4e-4)
PLATE = lr.PREAMBLE.format(box="-1 %g -1 %g -1 1" % (NX * A + 1, NY * A), procs="{procs}") + \
    lr.ice_contact(restitution=1.0) + """
lattice sc {a}
region plate block 0 {lx} 0 {ly} -0.1 0.1 units box
create_atoms 1 region plate units box
set group all diameter {d} density 900
atom_modify sort 0 0
timestep {dt}
""".format(a=A, d=D, lx=(NX - 0.5) * A, ly=(NY - 0.5) * A, dt=DT)

BONDS = """
fix bonds all bond/parallel youngs_modulus 1e9 stiffness_ratio 2.5 tensile_strength 1e12 shear_strength 1e12 \
gap 0.0075 sleeping asleep
fix integrate awake nve/sphere
"""
ZONE = """
variable zone atom "x < 0.5*{a}"
fix zone all active/zone awake asleep zone v_zone rest_speed 1e-3 rest_for 1 check_every {check} sleep_every 2 wake_force 1e3
""".format(a=A, check=CHECK)
LOG = """
compute kinetic all ke
compute spin all erotate/sphere
variable energy equal c_kinetic+c_spin+f_bonds[5]
variable asleep equal {asleep}
thermo_style custom step v_energy v_asleep
thermo_modify norm no
fix log all print 10 "$(step) ${{energy}} ${{asleep}}" file energy.txt screen no
"""
STRIKE = """
group striker region striker_region
velocity striker set 0.5 0 0
"""


def dump(name):
    """The line that writes the positions to name, to full precision."""
    return 'write_dump all custom %s id x y z modify sort id format "%%d %%.16g %%.16g %%.16g"\n' % name


def positions(path):
    """{id: position} of a one-frame text dump."""
    atoms = lr.read_dump(path)[0][1]
    return dict(zip(atoms["id"].astype(int), np.column_stack([atoms["x"], atoms["y"], atoms["z"]])))


def plate_run(procs, zone, split=None):
    """(initial positions, final positions, energy table, log text) of the plate struck at step
    4 (after a check has put the rest to sleep); split: stop at that step with a restart file
    and resume in a second input."""
    head = PLATE.format(procs=procs) + """
region striker_region block INF {x} INF INF INF INF units box
group awake union all
group asleep subtract all all
""".format(x=0.5 * A) + BONDS + (ZONE if zone else "") + LOG.format(asleep="f_zone[1]" if zone else "0") + """
""" + dump("initial.txt") + """
run 4
print "asleep before the strike: ${asleep}"
""" + STRIKE
    if split is None:
        wd, out = lr.run(binary, head + "run %d\n" % STEPS + dump("final.txt"),
                         nprocs=int(procs.split()[0]))
    else:
        wd, _ = lr.run(binary, head + "run %d\nwrite_restart half.restart\n" % split, nprocs=int(procs.split()[0]))
        resumed = lr.PREAMBLE.split("region box")[0].format(procs=procs) + """
read_restart half.restart
neighbor 0.1 bin
neigh_modify delay 0
hard_particles yes
""" + lr.ice_contact(restitution=1.0) + "timestep %g\n" % DT + BONDS + (ZONE if zone else "") + \
            LOG.format(asleep="f_zone[1]" if zone else "0").replace("file energy.txt", "append energy.txt") + \
            "run %d\n" % (STEPS - split) + dump("final.txt")
        wd, out = lr.run(binary, resumed, nprocs=int(procs.split()[0]), workdir=wd)
    # atoms in the order of their lattice sites (ranks number the atoms they create differently)
    start, end = positions(os.path.join(wd, "initial.txt")), positions(os.path.join(wd, "final.txt"))
    ids = sorted(start, key=lambda i: (round(start[i][0] / A), round(start[i][1] / A)))
    return (np.array([start[i] for i in ids]), np.array([end[i] for i in ids]),
            lr.read_table(os.path.join(wd, "energy.txt")), out)


def displacement(x0, x1):
    return np.linalg.norm(x1 - x0, axis=1)


x0, ref, e_ref, _ = plate_run("1 1 1", zone=False)
_, one, e_one, out_one = plate_run("1 1 1", zone=True)
_, two, e_two, _ = plate_run("2 1 1", zone=True)
_, resumed, _, _ = plate_run("1 1 1", zone=True, split=120)

u_ref, u_one = displacement(x0, ref), displacement(x0, one)
scale = u_ref.max()
asleep_before = float(re.search(r"^asleep before the strike: (\S+)", out_one, re.M).group(1))
asleep_end = e_one[-1, 2]
print(out_one[out_one.find("Fix active/zone:"):][:300])
testing.check(asleep_before >= 0.9 * (NX - 1) * NY, "the plate but the struck column fell asleep before the strike",
              "%d of %d asleep" % (asleep_before, NX * NY))
testing.check(0 < asleep_end < asleep_before, "the wave woke the atoms it reached; the far end still sleeps",
              "%d asleep at the end" % asleep_end)
for name, e in (("reference", e_ref), ("active zone", e_one), ("active zone, 2 ranks", e_two)):
    after = e[e[:, 0] >= 5, 1]
    testing.check_within("total energy, %s: largest change after the strike / its value" % name,
                         np.abs(after - after[0]).max() / after[0], 0.0, 1e-3)
testing.check_within("displacements against the reference, largest difference / largest displacement",
                     np.abs(u_one - u_ref).max() / scale, 0.0, 0.05)
front = lambda u, x: x[u > 0.05 * scale, 0].max()
testing.check_within("the wave front (farthest atom moved by 5 % of the largest displacement) against the "
                     "reference (m): within one lattice spacing", front(u_one, x0) - front(u_ref, x0), 0.0, 1.01 * A)
testing.check_within("2 ranks against 1, largest position difference / largest displacement",
                     np.abs(two - one).max() / scale, 0.0, 1e-9)
testing.check_within("resumed from a restart file at step 124 against uninterrupted, largest position "
                     "difference / largest displacement", np.abs(resumed - one).max() / scale, 0.0, 1e-9)

# rest_for: a sphere on a spring (period T, speed amplitude V0) beside one at rest; checks
# every step. The oscillator is slower than REST = 0.1 V0 for 2 asin(0.1) / (2 pi) = 3.2 % of a
# period, 32 steps, around each turning point.
T, V0, REST, STEPS_T = 0.1, 0.1, 0.01, 1000
MASS = 900 * np.pi / 6 * D ** 3
OSCILLATOR = lr.PREAMBLE.split("region box")[0] + """region box block -1 7 -1 1 -1 1 units box
create_box 1 box
""" + lr.ice_contact() + """
create_atoms 1 single 0 0 0 units box
create_atoms 1 single 5 0 0 units box
set group all diameter {d} density 900
group awake union all
group asleep subtract all all
group oscillator id 1
velocity oscillator set {v0} 0 0
timestep {dt}
"""
OSC_FIXES = """fix spring awake spring/self {k} xyz
fix integrate awake nve/sphere
variable zone atom 0
fix zone all active/zone awake asleep zone v_zone rest_speed {rest} rest_for {rest_for} check_every 1 sleep_every 1 &
    wake_force 1e4
variable n_asleep equal count(asleep)
variable osc_x equal x[1]
variable osc_v equal vx[1]
fix log all print 1 "$(step) ${{n_asleep}} ${{osc_x}} ${{osc_v}}" {mode} motion.txt screen no
"""


def oscillator_run(procs, rest_for, split=None):
    """Table (step, atoms asleep, x and vx of the oscillator) of three periods."""
    fixes = dict(k=MASS * (2 * np.pi / T) ** 2, rest=REST, rest_for=rest_for)
    head = OSCILLATOR.format(procs=procs, d=D, v0=V0, dt=T / STEPS_T)
    if split is None:
        wd, _ = lr.run(binary, head + OSC_FIXES.format(mode="file", **fixes) + "run %d\n" % (3 * STEPS_T),
                       nprocs=int(procs.split()[0]))
    else:
        wd, _ = lr.run(binary, head + OSC_FIXES.format(mode="file", **fixes) + "run %d\nwrite_restart half.restart\n"
                       % split, nprocs=int(procs.split()[0]))
        resumed = lr.PREAMBLE.split("region box")[0].format(procs=procs) + """read_restart half.restart
neighbor 0.1 bin
neigh_modify delay 0
hard_particles yes
""" + lr.ice_contact() + "timestep %g\n" % (T / STEPS_T) + OSC_FIXES.format(mode="append", **fixes) + \
            "run %d\n" % (3 * STEPS_T - split)
        wd, _ = lr.run(binary, resumed, nprocs=int(procs.split()[0]), workdir=wd)
    return lr.read_table(os.path.join(wd, "motion.txt"))


REST_FOR = STEPS_T // 10  # 100 steps, three times the oscillator's window at rest
for procs in ("1 1 1", "2 1 1"):
    m = oscillator_run(procs, REST_FOR)
    asleep_from = m[m[:, 1] >= 1, 0].min()
    testing.check_within("%s rank(s): the resting sphere falls asleep at step rest_for + 2" % procs[0],
                         asleep_from, REST_FOR + 2, 0)
    testing.check(m[:, 1].max() == 1, "%s rank(s): the oscillator never falls asleep at its turning points" % procs[0],
                  "%d asleep at most" % m[:, 1].max())
    t = m[:, 0] * T / STEPS_T
    exact = V0 * T / (2 * np.pi) * np.sin(2 * np.pi * t / T)
    testing.check_within("%s rank(s): the oscillator's motion against x = V0 T / 2 pi sin(2 pi t / T), largest "
                         "difference / amplitude" % procs[0], np.abs(m[:, 2] - exact).max() / (V0 * T / (2 * np.pi)),
                         0.0, 1e-3)
resumed = oscillator_run("1 1 1", REST_FOR, split=REST_FOR // 2)
testing.check_within("resumed from a restart file half-way through the resting sphere's rest_for: it falls asleep "
                     "at the same step", resumed[resumed[:, 1] >= 1, 0].min(), REST_FOR + 2, 0)
caught = oscillator_run("1 1 1", 1)
held = caught[caught[:, 1] >= 2]
testing.check(len(held) > 0 and abs(held[-1, 2]) > 0.99 * V0 * T / (2 * np.pi),
              "rest_for 1: the oscillator is caught asleep at a turning point, away from its place of rest",
              "x = %.3g m against an amplitude of %.3g m" % (held[-1, 2] if len(held) else np.nan, V0 * T / (2 * np.pi)))

# bad input names what is wrong and what would be valid
plate = PLATE.format(procs="1 1 1")
for what, lines, message in (
        ("a missing group", "group awake union all\n" + ZONE,
         "group 'asleep' does not exist"),
        ("a zone variable that is not atom-style", "group awake union all\ngroup asleep subtract all all\n"
         "variable zone equal 1\n" + ZONE.split("\n", 2)[2] + "run 1\n", "is not atom-style"),
        ("a missing keyword", "group awake union all\ngroup asleep subtract all all\n"
         "fix zone all active/zone awake asleep zone v_zone rest_speed 1e-3 rest_for 1 check_every 1 wake_force 1e3\n",
         "usage: fix ID group active/zone")):
    _, out = lr.run(binary, plate + lines, expect_fail=True)
    testing.check(message in out, "%s stops with a message naming it" % what, message)
testing.finish()
