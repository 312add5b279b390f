#!/usr/bin/python3
"""The smoke case at the frozen-flow level (fluid_level frozen): the runner makes the
steady double body around the case's hull (h = 2 m mesh, 12 559 cells), samples it onto the
coupling grid and runs the DEM in that flow, carried with the ship. Checks:
 - the run completes and writes the same output files as the still-water level;
 - the grid covers the whole sheet at the start and the flow on its front and side faces is below
   0.05 V (a body of breadth B disturbs potential flow by ~(B / 2r)^2 at distance r: 0.04
   at the grid's far side, 2.5 B from the centre line);
 - halving the fluid step (fluid_every 10 -> 5, the flow grid of the first run reused by
   file): the first-contact peak, which the still-water ensemble reproduces to 0.006 %
   (tests/cases/reference/ship_smoke.json), moves by less than 0.1 % (the held sample is
   taken at most 1 mm from where the particle is; the flow changes over metres), and the
   mean by less than 3 sqrt(2) sigma of that ensemble (the mean is chaotic);
 - one fluid solution serves every sheet: a run with another ice thickness (2 layers) in
   the same folder reuses CFD/flow_grid.dat without solving again.
Usage: test_ship_frozen.py REPO_ROOT WORK_DIR"""
import json
import math
import os
import re
import shutil
import subprocess
import sys

from icefoam import case as case_module, ship_run, testing

root, work = sys.argv[1], os.path.join(sys.argv[2], "frozen")
RUNNER = ["/usr/bin/python3", os.path.join(root, "scripts", "run_ship_case.py")]
FROZEN = ["--var", "fluid_level", "frozen"]   # the double body on the default h = 2 m mesh (about 20 s)
shutil.rmtree(work, ignore_errors=True)


def run(name, extra, fresh=True):
    folder = os.path.join(work, name)
    if fresh:
        ship_run.copy_case("ship_smoke", folder)
    p = subprocess.run(RUNNER + [folder, "--np", "2", "--no-setup"] + extra, capture_output=True, text=True,
                       errors="replace")
    print(p.stdout[-2500:], p.stderr[-2000:])
    if p.returncode != 0:
        testing.fail("%s did not run (exit %d)" % (name, p.returncode))
    with open(os.path.join(folder, "DEM", "post", "summary.json")) as f:
        return folder, p.stdout, json.load(f)


a_dir, a_out, a = run("fluid_every_10", FROZEN)
cache = os.path.join(a_dir, "CFD", ship_run.FLOW_CACHE)
testing.check(os.path.isfile(cache) and "flow: steady double body" in a_out,
              "the runner solved the double body and sampled it (CFD/%s)" % ship_run.FLOW_CACHE)
outputs = sorted(n for n in os.listdir(os.path.join(a_dir, "DEM", "post")) if not n.endswith((".vtk", ".restart")))
expected = ["broken_bonds.txt", "final.txt", "ice_snapshots.png", "initial.txt", "resistance.png", "resistance.txt",
            "run.json", "summary.json"]
testing.check(outputs == expected, "the same output files as in still water", " ".join(outputs))

log = open(os.path.join(a_dir, "DEM", "log.liggghts"), errors="replace").read()
found = re.search(r"Fix fluid/force: frozen_flow grid .*; (\d+) of (\d+) particles over it; largest flow speed on its "
                  r"front and side faces (\S+) m/s", log)
V = case_module.KNOT * 5
if found:
    over, total, face = int(found.group(1)), int(found.group(2)), float(found.group(3))
    testing.check(over == total > 0, "every particle lies over the flow grid at the start", found.group(0))
    testing.check(face < 0.05 * V, "flow on the grid's front and side faces below 0.05 V", "%.3g m/s = %.3f V" % (face, face / V))
else:
    testing.check(False, "the DEM log reports the flow grid")

b_dir, b_out, b = run("fluid_every_5", FROZEN + ["--var", "fluid_every", "5", "--var", "flow_grid", cache])
testing.check("flow: steady double body" not in b_out, "a flow grid given by file is used, not solved again")
with open(os.path.join(root, "tests", "cases", "reference", "ship_smoke.json")) as f:
    sigma = json.load(f)["bands"]["mean_ice_resistance_N"] / 4.0
peak = abs(b["first_contact_peak_N"] - a["first_contact_peak_N"]) / a["first_contact_peak_N"]
testing.check(peak < 1e-3, "halving the fluid step moves the first-contact peak by < 0.1 %",
              "%.4f %% (%.1f -> %.1f kN)" % (100 * peak, a["first_contact_peak_N"] / 1e3,
                                            b["first_contact_peak_N"] / 1e3))
mean = abs(b["mean_ice_resistance_N"] - a["mean_ice_resistance_N"])
testing.check(mean < 3 * math.sqrt(2) * sigma, "halving the fluid step moves the mean by < 3 sqrt(2) sigma",
              "%.1f -> %.1f kN (sigma %.1f kN)" % (a["mean_ice_resistance_N"] / 1e3, b["mean_ice_resistance_N"] / 1e3,
                                                  sigma / 1e3))

made = os.path.getmtime(cache)
c_dir, c_out, c = run("fluid_every_10", FROZEN + ["--force", "--var", "layers", "2", "--var", "run_time", "1.5"],
                      fresh=False)
testing.check("flow: reusing" in c_out and os.path.getmtime(cache) == made and c["thickness_m"] > a["thickness_m"],
              "another ice thickness reuses the same flow field",
              "%.2f m then %.2f m ice" % (a["thickness_m"], c["thickness_m"]))
print("frozen flow, smoke case: mean %.1f kN, max %.1f kN, %d bonds broken (still-water ensemble: see "
      "tests/cases/reference/ship_smoke.json)" % (a["mean_ice_resistance_N"] / 1e3, a["max_ice_resistance_N"] / 1e3,
                                                  a["bonds_broken"]))
testing.finish()
