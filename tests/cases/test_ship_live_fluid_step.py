#!/usr/bin/python3
"""The live level's coupling interval (issue 14): halving the fluid step (flow_max_dt, the
interval at which the DEM takes a new snapshot) changes the smoke case's mean ice resistance
by less than 2 %. The case runs 3 s of DEM beside the transient (live_warmup 12 s) with
unbreakable bonds (bond_strength 1e10 Pa): with breaking bonds a 3 s run's mean is decided by
the chaos of a few breaking events (four packings, scripts/bench_live_fluid_step.py: the same
packing at the two steps differs by -20 to +25 kN of 90 kN, and so would any other small
change), while the intact sheet's response to the water is deterministic.
The tolerance: the DEM holds each snapshot for one fluid step, a forcing error of first order
in the step, so the default step's own error is about twice the change measured here; 2 %
keeps it under 4 %, below the paper case's batch-means error of its mean (6-17 %: 0.07-0.19
of 1.1 MN). The check can fail: the same case in still water (no flow, a flat surface) must
differ from the live one by more than the tolerance.
Usage: test_ship_live_fluid_step.py REPO_ROOT WORK_DIR"""
import json
import os
import shutil
import subprocess
import sys

from icefoam import ship_run, testing
from icefoam.hull_cfd import run as hull_run

root, work = sys.argv[1], os.path.join(sys.argv[2], "live_fluid_step")
RUNNER = ["/usr/bin/python3", os.path.join(root, "scripts", "run_ship_case.py")]
INTACT = ["--var", "bond_strength", "1e10", "--var", "run_time", "3"]
LIVE = ["--var", "fluid_level", "live", "--var", "live_warmup", "12"]
TOLERANCE = 0.02
shutil.rmtree(work, ignore_errors=True)


def run(name, extra):
    folder = os.path.join(work, name)
    ship_run.copy_case("ship_smoke", folder)
    p = subprocess.run(RUNNER + [folder, "--np", "1", "--no-setup"] + INTACT + extra, capture_output=True, text=True,
                       errors="replace")
    print(p.stdout[-1500:], p.stderr[-1500:])
    if p.returncode != 0:
        testing.fail("%s did not run (exit %d)" % (name, p.returncode))
    with open(os.path.join(folder, "DEM", "post", "summary.json")) as f:
        return json.load(f)


step = hull_run.auto_max_dt(float(ship_run.MODEL_DEFAULTS["flow_cell_size"][0]))   # the default fluid step
full = run("step_auto", LIVE)
half = run("step_half", LIVE + ["--var", "flow_max_dt", repr(0.5 * step)])
still = run("still", [])
testing.check(full["bonds_broken"] == 0 and half["bonds_broken"] == 0, "the bonds hold (an intact sheet)",
              "%d and %d broken" % (full["bonds_broken"], half["bonds_broken"]))
for key, what in (("mean_ice_resistance_N", "mean"), ("max_ice_resistance_N", "maximum")):
    testing.check_within("fluid step %.4g s halved: relative change of the %s ice resistance (%.1f against %.1f kN)"
                         % (step, what, half[key] / 1e3, full[key] / 1e3), half[key] / full[key] - 1.0, 0.0, TOLERANCE)
change = abs(still["mean_ice_resistance_N"] / full["mean_ice_resistance_N"] - 1.0)
testing.check(change > TOLERANCE, "the tolerance tells flows apart: still water against live differs by more",
              "%.1f %% (still %.1f kN)" % (100 * change, still["mean_ice_resistance_N"] / 1e3))
testing.finish()
