#!/usr/bin/python3
"""End to end: the ship_smoke case (hull, ice sheet, bonded DEM in still water, moving
hull, post-processing) runs on 2 ranks in a copy of the case and breaks ice:
 - no ice force before the stem reaches the ice edge (t < start_gap / speed);
 - after first contact the hull meets a positive mean resistance, and bonds break;
 - no bond breaks before the stem touches the ice (the sheet is not pre-stressed, and its
   tethered edges hold it without straining it);
 - the ice pushes the hull aft and up on average (the bow rides onto the ice);
 - the record of broken bonds holds every broken bond;
 - regression: mean and maximum ice resistance, broken bonds and the final positions of a
   few particles within the bands of tests/cases/reference/ship_smoke.json (the spread of
   an ensemble of runs with the start moved by micrometres, scripts/bench_smoke_ensemble.py,
   which also rewrites the reference after a deliberate change of the physics);
 - the outputs a user looks for exist: resistance.txt with a header, the plot,
   summary.json with the crack sequence, the top views, VTK files of ice and hull,
   restart files.
Usage: test_ship_smoke.py REPO_ROOT WORK_DIR"""
import glob
import json
import os
import shutil
import subprocess
import sys

import numpy as np

from icefoam import ship_run, testing

root, work = sys.argv[1], sys.argv[2]
case = os.path.join(work, "ship_smoke")
shutil.rmtree(case, ignore_errors=True)
ship_run.copy_case("ship_smoke", case)
p = subprocess.run(["/usr/bin/python3", os.path.join(root, "scripts", "run_ship_case.py"), case, "--np", "2",
                    "--no-setup"], capture_output=True, text=True, errors="replace")
print(p.stdout[-3000:], p.stderr[-2000:])
if p.returncode != 0:
    testing.fail("the case did not run (exit %d)" % p.returncode)

post = os.path.join(case, "DEM", "post")
header = open(os.path.join(post, "resistance.txt")).readline().strip()
testing.check(header.startswith("# time stem_x Fx"), "resistance.txt has a header naming its columns", header)
data = np.loadtxt(os.path.join(post, "resistance.txt"), comments="#")
summary = json.load(open(os.path.join(post, "summary.json")))
t, fx, fz = data[:, 0], data[:, 2], data[:, 4]
before = t < 0.95 * summary["t_first_contact_s"]
testing.check(np.all(fx[before] == 0) and np.all(fz[before] == 0), "no ice force before the stem reaches the ice")
after = t > summary["t_first_contact_s"]
testing.check(-fx[after].mean() > 0, "mean ice resistance after contact is positive", "%.3g N" % -fx[after].mean())
testing.check(fz[after].mean() > 0, "the ice pushes the hull up on average (bow riding onto the ice)", "%.3g N" % fz[after].mean())
testing.check(summary["bonds_broken"] > 10, "bonds break", "%d" % summary["bonds_broken"])
last = summary["crack_sequence"]["dumps"][-1]
testing.check(last["bonds_broken_in_tension"] + last["bonds_broken_in_shear"] == summary["bonds_broken"],
              "the record of broken bonds (post/broken_bonds.txt) has every broken bond",
              "%d in tension + %d in shear" % (last["bonds_broken_in_tension"], last["bonds_broken_in_shear"]))
first_break = summary["crack_sequence"]["t_first_bond_broken_s"]
testing.check(first_break is not None
      and first_break >= summary["t_first_contact_s"], "no bond breaks before the stem touches the ice", "first at %s s, contact at %.2f s"
      % (first_break, summary["t_first_contact_s"]))
testing.check(len(glob.glob(os.path.join(post, "ice_*.vtk"))) > 1
      and len(glob.glob(os.path.join(post, "hull_*.vtk"))) > 1, "VTK files of ice and hull")
testing.check(len(glob.glob(os.path.join(post, "ship.*.restart"))) > 1, "restart files")
testing.check(os.path.getsize(os.path.join(post, "resistance.png")) > 10000, "resistance plot")
testing.check(os.path.getsize(os.path.join(post, "ice_snapshots.png")) > 10000, "top views of the ice")
reference = json.load(open(os.path.join(root, "tests", "cases", "reference", "ship_smoke.json")))
ref, bands = reference["reference"], reference["bands"]
for key in ("mean_ice_resistance_N", "max_ice_resistance_N", "bonds_broken"):
    testing.check(abs(summary[key] - ref[key]) <= bands[key], "regression: %s %.6g within %.4g of the reference %.6g"
                  % (key, summary[key], bands[key], ref[key]))
final = np.loadtxt(os.path.join(post, "final.txt"), skiprows=9, ndmin=2)
by_id = {str(int(r[0])): r[1:4] for r in final}
worst = max(float(np.abs(by_id[i] - np.array(x)).max()) for i, x in ref["positions_m"].items())
testing.check(worst <= bands["position_m"], "regression: final positions of particles %s within %.3g m of the "
              "reference (largest difference %.3g m)" % (", ".join(ref["positions_m"]), bands["position_m"], worst))
testing.finish()
