#!/usr/bin/python3
"""Kill and resume: the smoke case run for 2 s on 2 ranks without a stop, and again with
SIGTERM sent to the runner (as Allrun's process) after its restart file at 1 s is whole,
then --resume. Checks:
 - the signal ends the runner (exit 128 + 15) and every rank; run.json says stopped and
   names the restart it can resume from;
 - the resumed run continues from that restart with the right simulated time and stem
   position, and its results are the uninterrupted run's: resistance.txt identical up to
   the restart, after it equal to round-off growth (LIGGGHTS's restart re-sorts the atoms
   and rebuilds the neighbour lists, so sums run in another order): mean and maximum ice
   resistance within 1 %, broken bonds within 2 (of about 20); the record of broken bonds
   the same up to the restart.
Usage: test_ship_resume.py REPO_ROOT WORK_DIR"""
import json
import os
import shutil
import signal
import subprocess
import sys
import time

import numpy as np

from icefoam import ship_run, testing

root, work = sys.argv[1], sys.argv[2]
RUNNER = ["/usr/bin/python3", os.path.join(root, "scripts", "run_ship_case.py")]
VARS = ["--no-setup", "--np", "2", "--var", "run_time", "2", "--var", "output_every", "0.5"]


def fresh(name):
    case = os.path.join(work, name)
    shutil.rmtree(case, ignore_errors=True)
    ship_run.copy_case("ship_smoke", case)
    return case


whole = fresh("uninterrupted")
p = subprocess.run(RUNNER + [whole] + VARS, capture_output=True, text=True, errors="replace")
if p.returncode != 0:
    testing.fail("the uninterrupted run failed (exit %d): %s" % (p.returncode, p.stderr[-2000:]))

case = fresh("killed")
log = os.path.join(case, "DEM", "log.liggghts")
runner = subprocess.Popen(RUNNER + [case] + VARS, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, errors="replace")
deadline = time.time() + 300
while time.time() < deadline and runner.poll() is None:
    if os.path.isfile(log) and any(ship_run.thermo_step(l) == 10000 for l in open(log)):
        break
    time.sleep(0.2)
runner.send_signal(signal.SIGTERM)
out = runner.communicate(timeout=120)[0]
print(out[-1500:])
testing.check(runner.returncode == 128 + signal.SIGTERM, "SIGTERM ends the runner with exit 143",
              "exit %s" % runner.returncode)
time.sleep(1)
dem = os.path.join(case, "DEM")
ranks = [pid for pid in subprocess.run(["pgrep", "-f", "liggghts-ice"], capture_output=True, text=True, errors="replace").stdout.split()
         if os.path.exists("/proc/%s/cwd" % pid) and os.path.realpath("/proc/%s/cwd" % pid) == os.path.realpath(dem)]
testing.check(not ranks, "no rank of the stopped run is left running", " ".join(ranks))
record = json.load(open(os.path.join(case, "DEM", "post", "run.json")))
start = record.get("resumable_from_step")
testing.check(record["status"] == "stopped" and start and start >= 10000,
              "run.json: stopped, resumable from a whole restart", "from step %s" % start)
if not start:
    testing.finish()

p = subprocess.run(RUNNER + [case, "--resume", "--no-setup"], capture_output=True, text=True, errors="replace")
print(p.stdout[-1500:], p.stderr[-1500:])
testing.check(p.returncode == 0 and json.load(open(os.path.join(case, "DEM", "post", "run.json")))["status"]
              == "complete", "--resume completes the run", "exit %d" % p.returncode)

def tethered(log_path):
    return [l for l in open(log_path, errors="replace") if l.startswith("tethered atoms:")]
# the restart keeps the tethered group and the springs' anchors; made again from the
# region, it would take in atoms that drifted into it since, tied to the origin
resumed_log = os.path.join(case, "DEM", "log.liggghts.from%d" % start)
start_log = os.path.join(whole, "DEM", "log.liggghts")
testing.check(tethered(resumed_log) == tethered(start_log) != [], "the resumed run tethers the same atoms",
              "%s resumed, %s at the start" % (tethered(resumed_log), tethered(start_log)))
a = np.loadtxt(os.path.join(whole, "DEM", "post", "resistance.txt"))
b = np.loadtxt(os.path.join(case, "DEM", "post", "resistance.txt"))
t_restart = start * 1e-4
before = a[:, 0] <= t_restart + 1e-9
testing.check(a.shape == b.shape and np.array_equal(a[before], b[before[:len(b)]]),
              "resistance.txt identical up to the restart at %.2f s (%d rows)" % (t_restart, before.sum()))
testing.check(a.shape == b.shape and np.allclose(a[:, :2], b[:, :2], rtol=0, atol=1e-12),
              "time and stem position continue as in the uninterrupted run")
sa = json.load(open(os.path.join(whole, "DEM", "post", "summary.json")))
sb = json.load(open(os.path.join(case, "DEM", "post", "summary.json")))
for key in ("mean_ice_resistance_N", "max_ice_resistance_N"):
    testing.check_close("resumed %s against the uninterrupted run's" % key, sb[key], sa[key], 0.01)
testing.check(abs(sb["bonds_broken"] - sa["bonds_broken"]) <= 2, "broken bonds: %d resumed, %d uninterrupted"
              % (sb["bonds_broken"], sa["bonds_broken"]))
ra = [l for l in open(os.path.join(whole, "DEM", "post", "broken_bonds.txt")) if not l.startswith("#")]
rb = [l for l in open(os.path.join(case, "DEM", "post", "broken_bonds.txt")) if not l.startswith("#")]
head = [l for l in ra if int(l.split()[0]) <= start]
testing.check(rb[:len(head)] == head and len(rb) == sb["bonds_broken"],
              "the record of broken bonds: the same %d rows up to the restart, one row per broken bond" % len(head))
testing.finish()
