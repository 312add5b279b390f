#!/usr/bin/python3
"""The smoke case at the live-CFD level (fluid_level live): the runner starts the transient
VOF around the case's hull (mesh_hull.py + run_hull.py --coupling-grid, one rank) beside the
DEM (one rank), which takes each snapshot of the fluid as its clock reaches it; on the coarse
h = 4 m mesh (flow_cell_size 4, 14 524 cells: 38 s a run against 90 s at the default h = 2 m,
whose flow cases.ship_smoke.frozen_vs_live checks). Checks:
 - the run completes, the fluid with it, and writes the same output files as the other levels;
 - every particle lies over the coupling grid at the start; the fix reports the snapshots used;
 - far from the hull (40-48 m ahead of the stem, where the double body's flow is below 1 % of
   V), free spheres in the recorded snapshots keep their hydrostatic draft below the local
   surface (from alpha; it sets down by a few cm there in the transient) within 2 % and drift
   less than 0.05 V x 3 s;
 - recorded playback (--var flow_snapshots, the first run's folder, no fluid run) gives the same
   ice result as the live transport, bit for bit (resistance history and broken bonds);
 - the fluid and the DEM on 2 ranks each give the same first-contact peak within 0.1 %;
 - a fluid run killed mid-way stops the DEM with the fluid's message (couplingGrid/failed);
 - a live run stopped before its fluid finished resumes: the fluid restarts from its last
   fields before the DEM's restart, and the result is that of another member of the ensemble
   (the fluid's restart is not exact);
 - the runner refuses playback of a folder without a finished fluid run or of one made around
   another hull, and a warm-up inside the speed ramp.
Usage: test_ship_live.py REPO_ROOT WORK_DIR"""
import glob
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import time

import numpy as np

from icefoam import case, flow_grid, ice_sheet, liggghts, paths, ship_run, testing

root, work = sys.argv[1], os.path.join(sys.argv[2], "live")
RUNNER = ["/usr/bin/python3", os.path.join(root, "scripts", "run_ship_case.py")]
LIVE_WARMUP = 12.0    # s: the 10 s ramp and 2 s at speed (a CI-sized warm-up; the default is one ship length more)
LIVE = ["--var", "fluid_level", "live", "--var", "live_warmup", repr(LIVE_WARMUP), "--var", "run_time", "3",
        "--var", "flow_cell_size", "4"]
shutil.rmtree(work, ignore_errors=True)


def run(name, extra, expect_fail=False, np_=1):
    folder = os.path.join(work, name)
    ship_run.copy_case("ship_smoke", folder)
    p = subprocess.run(RUNNER + [folder, "--np", str(np_), "--no-setup"] + extra, capture_output=True, text=True,
                       errors="replace")
    print(p.stdout[-2500:], p.stderr[-2000:])
    if expect_fail:
        return folder, p
    if p.returncode != 0:
        testing.fail("%s did not run (exit %d)" % (name, p.returncode))
    with open(os.path.join(folder, "DEM", "post", "summary.json")) as f:
        return folder, p.stdout, json.load(f)


def kill_solver(cfd):
    """Kills the iceInterFoam running in the case cfd (only that one: other tests may run theirs)."""
    killed = 0
    for pid in filter(str.isdigit, os.listdir("/proc")):
        try:
            if open("/proc/%s/comm" % pid).read().strip() == "iceInterFoam" and \
                    os.path.realpath(os.readlink("/proc/%s/cwd" % pid)) == os.path.realpath(cfd):
                os.kill(int(pid), signal.SIGKILL)
                killed += 1
        except OSError:
            pass
    return killed


def history(folder):
    post = os.path.join(folder, "DEM", "post")
    return [open(os.path.join(post, n), "rb").read() for n in ("resistance.txt", "broken_bonds.txt")]


live_dir, live_out, live = run("live", LIVE)
with open(os.path.join(live_dir, "DEM", "post", "run.json")) as f:
    record = json.load(f)
testing.check(record.get("fluid_status") == 0, "the fluid run beside the DEM finished", "exit %s" % record.get("fluid_status"))
outputs = sorted(n for n in os.listdir(os.path.join(live_dir, "DEM", "post")) if not n.endswith((".vtk", ".restart")))
expected = ["broken_bonds.txt", "final.txt", "ice_snapshots.png", "initial.txt", "resistance.png", "resistance.txt",
            "run.json", "summary.json"]
testing.check(outputs == expected, "the same output files as at the other levels", " ".join(outputs))
log = open(os.path.join(live_dir, "DEM", "log.liggghts"), errors="replace").read()
grid_line = [l for l in log.splitlines() if l.startswith("Fix fluid/force: live_flow grid")]
used = [l for l in log.splitlines() if re.search(r"live_flow .*: snapshots \d+ to \d+ used", l)]
testing.check(grid_line and "particles over it" in grid_line[0], "the fix reports the grid over the sheet",
              grid_line[0] if grid_line else "no grid line in DEM/log.liggghts")
testing.check(bool(used), "the fix reports the snapshots used", used[-1] if used else "none")

# the live water far from the hull: free spheres (no contacts) 40-48 m ahead of the stem, where the
# double body's flow is below 1 % of V, floating in the recorded snapshots for 3 s
snapshots = ship_run.live_fluid.snapshot_dir(live_dir)
D, RHO_I, RHO_W, G = 1.5, 900.0, 1025.0, 9.81
z_eq = ice_sheet.hydrostatic_shift(np.zeros(1), D, RHO_I, RHO_W)
draft = D / 2 - z_eq
V = case.KNOT * 5
far = os.path.join(work, "far")
os.makedirs(far)
script = liggghts.PREAMBLE.format(box="30 70 -20 20 -6 4", procs="1 1 1") + liggghts.ice_contact() + """
lattice sc 1.6 origin 0 0 {oz}
region sheet block 42 50 -4 4 {z} {z2} units box
create_atoms 1 region sheet units box
set group all diameter {d} density {rho_i}
timestep 1e-3
fix water all fluid/force live_flow {snap} stem 0 velocity {v} density {rho_w} gravity {g} drag 0.5 update_every 10 hold field
fix integ all nve/sphere
fix grav all gravity {g} vector 0 0 -1
write_dump all custom start.txt id x y z
run 3000
write_dump all custom end.txt id x y z
""".format(oz=(z_eq / 1.6) % 1.0, z=z_eq - 0.01, z2=z_eq + 0.01, d=D, rho_i=RHO_I, snap=snapshots, v=V, rho_w=RHO_W, g=G)
liggghts.run(paths.LIGGGHTS_ICE, script, workdir=far)
start, end = (np.loadtxt(os.path.join(far, n), skiprows=9, ndmin=2) for n in ("start.txt", "end.txt"))
start, end = start[np.argsort(start[:, 0])], end[np.argsort(end[:, 0])]
# the surface the spheres float on at the end: the snapshot that holds at t = 3 s, bilinear per column
held = max((flow_grid.read_snapshot(p) for p in flow_grid.snapshot_paths(snapshots)),
           key=lambda g: g["time"] if g["time"] <= 3.0 else -1e9)
eta_columns = flow_grid.column_surface(held)
fx = (end[:, 1] - V * 3.0 - held["origin"][0]) / held["spacing"][0]
fy = (np.abs(end[:, 2]) - held["origin"][1]) / held["spacing"][1]
i, j = fx.astype(int), fy.astype(int)
tx, ty = fx - i, fy - j
eta = ((1 - tx) * (1 - ty) * eta_columns[j, i] + tx * (1 - ty) * eta_columns[j, i + 1]
       + (1 - tx) * ty * eta_columns[j + 1, i] + tx * ty * eta_columns[j + 1, i + 1])
dz = abs((end[:, 3] - eta).mean() - z_eq) / draft
drift = np.max(np.hypot(end[:, 1] - start[:, 1], end[:, 2] - start[:, 2]))
testing.check(len(end) == len(start) > 0 and dz < 0.02, "far from the hull the live water floats the ice at its "
              "hydrostatic draft below the local surface (2 %)",
              "%d spheres, height above the surface off by %.2f %% of the %.3f m draft after 3 s (the surface there "
              "lies at %.3f m: the transient's set-down)" % (len(end), 100 * dz, draft, eta.mean()))
testing.check(drift < 0.05 * V * 3.0, "and moves it less than 0.05 V in 3 s",
              "largest drift %.3f m (%.3f V x 3 s)" % (drift, drift / (V * 3.0)))

play_dir, play_out, play = run("playback", LIVE + ["--var", "flow_snapshots", ship_run.live_fluid.snapshot_dir(live_dir)])
testing.check("transient VOF" not in play_out and "playing back" in play_out,
              "playback reads the recorded snapshots and runs no fluid")
testing.check(history(play_dir) == history(live_dir),
              "recorded playback = live transport, bit for bit (resistance history, broken bonds)",
              "mean %.1f kN, max %.1f kN, %d bonds broken" % (live["mean_ice_resistance_N"] / 1e3,
                                                            live["max_ice_resistance_N"] / 1e3, live["bonds_broken"]))

# any rank counts on either side: the fluid on 2 ranks (its snapshots equal the serial ones to
# ~1e-4 of their scales, cfd.coupling_grid.live_snapshots), the DEM on 2; the first-contact peak,
# which the still-water ensemble reproduces to 0.006 % (tests/cases/reference/ship_smoke.json),
# within 0.1 % (the frozen level's bound for a changed fluid step)
np2_dir, _, np2 = run("np2", LIVE + ["--var", "fluid_ranks", "2"], np_=2)
peak = abs(np2["first_contact_peak_N"] - live["first_contact_peak_N"]) / live["first_contact_peak_N"]
testing.check(peak < 1e-3, "fluid and DEM on 2 ranks each: the first-contact peak within 0.1 % of 1 + 1 ranks",
              "%.4f %% (%.1f -> %.1f kN); mean %.1f -> %.1f kN" % (
                  100 * peak, live["first_contact_peak_N"] / 1e3, np2["first_contact_peak_N"] / 1e3,
                  live["mean_ice_resistance_N"] / 1e3, np2["mean_ice_resistance_N"] / 1e3))

# a fluid run that dies mid-way: iceInterFoam killed once it has written a few snapshots; the
# launcher writes couplingGrid/failed, the DEM stops with its text, the run is recorded as failed
dying = os.path.join(work, "dying")
ship_run.copy_case("ship_smoke", dying)
proc = subprocess.Popen(RUNNER + [dying, "--np", "1", "--no-setup"] + LIVE, stdout=subprocess.PIPE,
                        stderr=subprocess.PIPE, text=True, errors="replace")
third = flow_grid.snapshot_path(ship_run.live_fluid.snapshot_dir(dying), 3)
deadline = time.time() + 600
while not os.path.exists(third) and proc.poll() is None and time.time() < deadline:
    time.sleep(0.2)
killed = kill_solver(os.path.join(dying, ship_run.live_fluid.FOLDER))
out, err = proc.communicate(timeout=600)
with open(os.path.join(dying, "DEM", "post", "run.json")) as f:
    status = json.load(f)["status"]
dem_log = open(os.path.join(dying, "DEM", "log.liggghts"), errors="replace").read()
testing.check(killed == 1 and proc.returncode != 0 and status == "failed" and "the fluid run failed before snapshot" in dem_log
              and "transient VOF exited with status" in dem_log,
              "a fluid run killed mid-way stops the DEM with the fluid's message; the run is recorded as failed",
              "".join([l[:200] for l in dem_log.splitlines() if "fluid run failed" in l][:1]) or err[-400:])

# kill and resume: the runner stopped by SIGTERM once the DEM's restart at 1 s is whole (the
# fluid then at fluid time 13 s or later, its fields written at the first step past every 5 s);
# --resume restarts the fluid from its fields at 10 s (the last at or before the DEM's 1 s +
# 12 s warm-up, less one fluid step) and the DEM from 1 s. The history is identical up to the
# restart. The fluid's restart is not exact (MULES's correction flux of the step before is not
# kept across it, alphaApplyPrevCorr): its snapshots differ from the uninterrupted run's by up to
# 2.5 % of their scale (2026-12-18), a perturbation of the size of a changed fluid step, which
# moved this 3 s run's mean by up to 28 % pair by pair (docs/validation/fluid_levels.md); so the
# bands are those of another member of the same ensemble, not of round-off: mean and broken
# bonds within 30 % (measured 2026-12-18: mean +9.8 %, bonds 114 against 113). Not the maximum:
# this case's first-contact peak, just after the restart, came out 570, 820 and 836 kN with three
# step sequences of the fluid (2026-12-18), so it is no measure of a restart. On the default
# h = 2 m mesh: on h = 4 m the fluid finishes before the DEM's 1 s restart, and nothing is left to
# restart; the uninterrupted run to compare with on that mesh too
LIVE_H2 = LIVE[:-3] + ["--var", "flow_cell_size", "2"]
whole_dir, _, whole = run("whole_h2", LIVE_H2)
stopped = os.path.join(work, "stopped")
ship_run.copy_case("ship_smoke", stopped)
stopped_dem = os.path.join(stopped, "DEM")
proc = subprocess.Popen(RUNNER + [stopped, "--np", "1", "--no-setup"] + LIVE_H2, stdout=subprocess.PIPE,
                        stderr=subprocess.STDOUT, text=True, errors="replace")
deadline = time.time() + 600
while proc.poll() is None and time.time() < deadline and not any(s * 1e-4 >= 1.0 - 1e-9 for s in
                                                                  ship_run.whole_restarts(stopped_dem)):
    time.sleep(0.2)
proc.send_signal(signal.SIGTERM)
out = proc.communicate(timeout=120)[0]
with open(os.path.join(stopped_dem, "post", "run.json")) as f:
    record = json.load(f)
testing.check(proc.returncode == 128 + signal.SIGTERM and record["status"] == "stopped"
              and not kill_solver(os.path.join(stopped, ship_run.live_fluid.FOLDER)),
              "SIGTERM stops the live run, the fluid with it", "exit %s, %s" % (proc.returncode, record["status"]))
p = subprocess.run(RUNNER + [stopped, "--resume", "--no-setup"], capture_output=True, text=True, errors="replace")
print(p.stdout[-2000:], p.stderr[-1500:])
with open(os.path.join(stopped_dem, "post", "run.json")) as f:
    record = json.load(f)
restarts = record.get("fluid_restarts", [])
testing.check(p.returncode == 0 and record["status"] == "complete" and len(restarts) == 1
              and 10.0 <= restarts[0] < 10.0 + 0.2 and record.get("fluid_status") == 0
              and glob.glob(os.path.join(stopped_dem, "log.fluid_run.from10*")),
              "--resume restarts the unfinished fluid from its fields written at 10 s and completes, the fluid with it",
              "exit %d, fluid restarts %s, fluid exit %s" % (p.returncode, record.get("fluid_restarts"),
                                                            record.get("fluid_status")))
resumed = json.load(open(os.path.join(stopped_dem, "post", "summary.json")))
whole_rows, resumed_rows = (np.loadtxt(os.path.join(d, "DEM", "post", "resistance.txt"), comments="#")
                            for d in (whole_dir, stopped))
before = whole_rows[:, 0] <= 1.0
testing.check(np.array_equal(resumed_rows[:len(whole_rows[before])], whole_rows[before]),
              "the resistance history up to the restart is the uninterrupted run's")
for key in ("mean_ice_resistance_N", "bonds_broken"):
    testing.check_close("after the restart, %s within another member's band" % key, resumed[key], whole[key], 0.3)

unfinished = os.path.join(work, "unfinished")
os.makedirs(unfinished)
_, p = run("bad_playback", LIVE + ["--var", "flow_snapshots", unfinished], expect_fail=True)
testing.check(p.returncode == 2 and "holds no finished fluid run" in p.stderr, "playback of an unfinished run refused",
              p.stderr.strip()[-300:])
_, p = run("other_hull", LIVE + ["--var", "flow_snapshots", snapshots, "--var", "hull_length", "110"], expect_fail=True)
testing.check(p.returncode == 2 and "was made around another hull" in p.stderr,
              "playback of snapshots made around another hull refused", p.stderr.strip()[-300:])
_, p = run("bad_warmup", ["--var", "fluid_level", "live", "--var", "live_warmup", "5"], expect_fail=True)
testing.check(p.returncode == 2 and "inside the hull's 10 s speed ramp" in p.stderr, "a warm-up inside the ramp refused",
              p.stderr.strip()[-300:])
print("live flow, smoke case (run_time 3 s): mean %.1f kN, max %.1f kN, %d bonds broken" % (
    live["mean_ice_resistance_N"] / 1e3, live["max_ice_resistance_N"] / 1e3, live["bonds_broken"]))
testing.finish()
