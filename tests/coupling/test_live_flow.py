#!/usr/bin/python3
"""`fix fluid/force live_flow` in LIGGGHTS: the fluid's snapshots (format version 2,
docs/reference/flow_grid.md) brought in as the DEM's clock reaches them. Synthetic
snapshots, so every expected value is known: a ship-frame grid (stem at -5 m at t = 0,
2 m/s, mirrored in y = 0) whose snapshot k has a flat free surface eta_k = 0.3 sin(1.7 k)
(alpha smeared over one cell), a current u_k = 0.4 cos(0.9 k) along +x and, for the
surface's slope... none (grad p_rgh = 0); the snapshot times have irregular steps that the
DEM step (2 ms) does not divide, starting 4 ms before the DEM.

  time rule  a sphere held at z = 0 (no integrator) feels the buoyancy rho_w g V(0 - eta_k)
             of snapshot k = max{k : t_k <= t} at every step t (rel tol 1e-6: eta from the
             float32 alpha): the substeps per fluid step are what the two time steps give,
             the remainder carried.
  transport  a free sphere drifting in the changing current: the same trajectory, bit for
             bit, when the snapshots are all there before the DEM starts (recorded playback)
             and when a writer puts them into place one by one while the DEM runs and waits
             (the live transport, here files renamed into place as the fluid's master does),
             and on 2 ranks as on 1 (1e-9 m; a sphere on each rank).
  errors     a DEM step longer than the fluid's, a fluid run that failed mid-way (the DEM stops
             with the marker's text and its last restart file reads back), a fluid run that
             ended before the DEM, a first snapshot after the DEM's start, a snapshot at another
             speed, a fluid that stops writing (keyword wait).

Usage: test_live_flow.py BINARY WORKDIR"""
import math
import os
import random
import re
import shutil
import sys
import threading
import time

import numpy as np

from icefoam import flow_grid, liggghts, testing

R, RHO_I, RHO_W, G, CD, DT = 0.375, 900.0, 1025.0, 9.81, 0.5, 2e-3
STEM0, V = -5.0, 2.0
ORIGIN, SPACING, COUNTS = (-20.0, 0.0, -4.0), (1.0, 1.0, 0.5), (31, 11, 13)   # layers -4 ... 2 m
FLUID_STEPS = [0.0137, 0.021, 0.0093, 0.0302, 0.0171, 0.0248, 0.0119, 0.0226]
T0 = -0.004                     # the first snapshot's time: before the DEM's t = 0
N_SNAPSHOTS = 36                # up to t = 0.66 s
RUN_STEPS = 300                 # 0.6 s


def snapshot_times():
    return T0 + np.concatenate([[0.0], np.cumsum([FLUID_STEPS[k % len(FLUID_STEPS)] for k in range(N_SNAPSHOTS - 1)])])


def eta(k):
    return 0.3 * math.sin(1.7 * k)


def current(k):
    return 0.4 * math.cos(0.9 * k)


def snapshot_bytes(k, t, speed=V):
    x, y, z = (ORIGIN[a] + SPACING[a] * np.arange(COUNTS[a]) for a in range(3))
    Z, Y, X = np.meshgrid(z, y, x, indexing="ij")
    values = np.zeros(X.shape + (7,), dtype=np.float32)
    values[..., 0] = current(k)
    values[..., 6] = np.clip(0.5 + (eta(k) - Z) / SPACING[2], 0.0, 1.0)
    header = ("# icefoam flow grid 2\n# test_live_flow.py\nspeed %r\nhull_sha256 %s\ntime %r\nmirror_y 1\n"
              "origin %r %r %r\nspacing %r %r %r\ncounts %d %d %d\ncolumns ux uy uz gx gy gz alpha\ndata float32\n"
              % ((speed, "0" * 64, float(t)) + ORIGIN + SPACING + COUNTS))
    return header.encode() + values.astype("<f4").tobytes()


def write_snapshot(directory, k, t, speed=V):
    """As the fluid's master does: to a .tmp name, then renamed into place."""
    path = flow_grid.snapshot_path(directory, k)
    with open(path + ".tmp", "wb") as f:
        f.write(snapshot_bytes(k, t, speed))
    os.rename(path + ".tmp", path)


def write_all(directory, count=N_SNAPSHOTS, done=True, delay=None):
    os.makedirs(directory, exist_ok=True)
    times = snapshot_times()
    rng = random.Random(5)
    for k in range(count):
        if delay:
            time.sleep(rng.uniform(0.0, delay))
        write_snapshot(directory, k, times[k])
    if done:
        with open(os.path.join(directory, flow_grid.DONE), "w") as f:
            f.write("snapshots %d last_time %r\n" % (count, times[count - 1]))


def cap_volume(h):
    s = min(max(R - h, 0.0), 2.0 * R)
    return math.pi * s * s * (3.0 * R - s) / 3.0


SCRIPT = liggghts.PREAMBLE.format(box="-30 30 -10 10 -3 3", procs="{procs}") + liggghts.ice_contact() + """
create_atoms 1 single -8 -3 0 units box
create_atoms 1 single 3 2 -0.05 units box
set group all diameter {d} density {rho_i}
group probe id 1
group free id 2
timestep {dt}
fix water probe fluid/force live_flow {dir} stem {stem0} velocity {v} density {rho_w} gravity {g} drag {cd} &
    update_every 1000 hold field {extra}
fix water_free free fluid/force live_flow {dir} stem {stem0} velocity {v} density {rho_w} gravity {g} drag {cd} &
    update_every 1000 hold field {extra}
fix integ free nve/sphere
fix grav all gravity {g} vector 0 0 -1
variable t equal step*dt
fix out all print 1 "${{t}} $(f_water[1]) $(x[2]) $(y[2]) $(z[2]) $(vx[2])" file track.txt screen no
restart 50 restart.*.bin
run {steps}
"""


def script(directory, procs="1 1 1", dt=DT, steps=RUN_STEPS, extra=""):
    return SCRIPT.format(procs=procs, d=2 * R, rho_i=RHO_I, dt=dt, dir=directory, stem0=STEM0, v=V, rho_w=RHO_W,
                         g=G, cd=CD, steps=steps, extra=extra)


def run(workdir, nprocs=1, writer=None, **kw):
    """The DEM on the snapshots in workdir/snap; writer (a function) fills them meanwhile."""
    os.makedirs(workdir, exist_ok=True)
    thread = threading.Thread(target=writer) if writer else None
    if thread:
        thread.start()
    try:
        liggghts.run(BINARY, script("snap", procs="2 1 1" if nprocs == 2 else "1 1 1", **kw), nprocs=nprocs,
                     workdir=workdir)
    finally:
        if thread:
            thread.join()
    return np.loadtxt(os.path.join(workdir, "track.txt"))


BINARY, WORK = sys.argv[1], sys.argv[2]
shutil.rmtree(WORK, ignore_errors=True)

# time rule: the buoyancy of the held sphere tells which snapshot holds at each step
play = os.path.join(WORK, "playback")
write_all(os.path.join(play, "snap"))
track = run(play)
t, fb = track[:, 0], track[:, 1]
times = snapshot_times()
k_expected = np.searchsorted(times, t + 1e-6 * DT, side="right") - 1
fb_expected = np.array([RHO_W * G * cap_volume(-eta(k)) for k in k_expected])
err = np.max(np.abs(fb - fb_expected) / fb_expected)
per_step = np.diff(np.searchsorted(t, times[1:] - 1e-6 * DT))
testing.check(err < 1e-6 and len(t) == RUN_STEPS,
              "snapshot k holds from the first DEM step with t >= t_k (irregular fluid steps, not multiples of dt)",
              "%d steps, snapshots 0-%d used, %s DEM steps per fluid step; buoyancy within %.1e of rho_w g V(-eta_k)"
              % (len(t), k_expected[-1], "/".join(str(n) for n in per_step[:8]), err))

# transport: live (written while the DEM runs) = playback, bit for bit; 2 ranks = 1 rank
live = os.path.join(WORK, "live")
os.makedirs(os.path.join(live, "snap"))
track_live = run(live, writer=lambda: write_all(os.path.join(live, "snap"), delay=0.2))
waited = [float(m) for m in re.findall(r"([0-9.]+) s waiting for the fluid", open(os.path.join(live, "log.test")).read())]
testing.check(np.array_equal(track_live, track) and waited and max(waited) > 0.5,
              "live transport (snapshots renamed into place while the DEM waits) = recorded playback, bit for bit",
              "%d steps; the free sphere moved %.2e m along x and heaved %.3f m; the DEM waited %s s for the "
              "writer" % (len(t), track[-1, 2] - track[0, 2], np.ptp(track[:, 4]), waited))
ranks = os.path.join(WORK, "np2")
write_all(os.path.join(ranks, "snap"))
track2 = run(ranks, nprocs=2)
diff = np.max(np.abs(track2[:, 1:] - track[:, 1:]))
testing.check(track2.shape == track.shape and diff < 1e-9, "2 ranks give the same loads and trajectory",
              "largest difference %.1e" % diff)

# errors
err_dir = os.path.join(WORK, "errors")


def refused(what, message, prepare, **kw):
    shutil.rmtree(err_dir, ignore_errors=True)
    os.makedirs(os.path.join(err_dir, "snap"))
    prepare(os.path.join(err_dir, "snap"))
    try:
        out = liggghts.run(BINARY, script("snap", **kw), nprocs=1, workdir=err_dir, expect_fail=True)[1]
    except liggghts.RunError as e:
        out = str(e)
    testing.check(message in out, "refused with a clear message: " + what, message if message in out else out[-800:])
    return out


refused("a DEM step longer than the fluid's", "one DEM step (dt = 0.05 s) passes", write_all, dt=0.05, steps=10)


def failed_midway(d):
    write_all(d, count=12, done=False)
    with open(os.path.join(d, flow_grid.FAILED), "w") as f:
        f.write("iceInterFoam exited with status 1 (log.fluid: FOAM FATAL ERROR)\n")


refused("a fluid run that failed mid-way", "the fluid run failed before snapshot 12 (the DEM stops here; its "
        "restart files are intact): iceInterFoam exited with status 1", failed_midway)
restarts = [f for f in os.listdir(err_dir) if f.startswith("restart.")]
last = max(restarts, key=lambda f: int(f.split(".")[1])) if restarts else None
out = liggghts.run(BINARY, 'read_restart %s\nprint "restored $(atoms) atoms at step $(step)"\n' % last,
                   workdir=err_dir)[1] if last else ""
testing.check(last is not None and "restored 2 atoms at step %s" % last.split(".")[1] in out,
              "after the failure the DEM's last restart file reads back", "%s of %s" % (last, sorted(restarts)))
def failed_at_once(d):
    with open(os.path.join(d, flow_grid.FAILED), "w") as f:
        f.write("the fluid's mesh exited with status 2\n")


refused("a fluid run that failed before its first snapshot", "ended without writing snapshot_000000.bin "
        "(system/couplingGrid's writeFrom): the fluid's mesh exited with status 2", failed_at_once)
refused("a fluid run that ended before the DEM", "the fluid run ended at t = ",
        lambda d: write_all(d, count=12))
refused("a first snapshot after the DEM's start", "its first snapshot is at t = 0.05 s",
        lambda d: write_snapshot(d, 0, 0.05))
refused("a snapshot at another speed", "the flow was computed at a ship speed of 1.5 m/s",
        lambda d: write_snapshot(d, 0, 0.0, speed=1.5))
refused("a fluid that stops writing", "no snapshot 12 and no done or failed marker after 1 s (keyword wait)",
        lambda d: write_all(d, count=12, done=False), extra="wait 1")
testing.finish()
