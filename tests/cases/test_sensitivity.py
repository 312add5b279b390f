#!/usr/bin/python3
"""The accuracy study's machinery (scripts/run_sensitivity.py) on the smoke case: the base row
and the rolling-friction row, one member each, side by side, then the same command again.
Checks: both rows run and the table (accuracy.json) holds each member's mean and maximum as
its own summary.json has them; the row's setting reached its run (ice_rolling_friction 0.1 in
run.json, and a resistance history that differs from the base's); the bending benchmark broke
the base bonds on the smoke case's ice and on the full case's, the latter with a flexural
strength of 0.15-0.80 of the bond strength (the range of docs/validation/flexural_strength.md
for 3 m random strips of two layers); the page's section and figure are written; the same
command again runs nothing and writes the same numbers; an unknown row is refused.
Usage: test_sensitivity.py REPO_ROOT WORK_DIR"""
import json
import os
import shutil
import subprocess
import sys

import numpy as np

from icefoam import testing

root, out = sys.argv[1], os.path.join(sys.argv[2], "sensitivity")
shutil.rmtree(out, ignore_errors=True)
page = os.path.join(out, "page", "accuracy.md")
CMD = ["/usr/bin/python3", os.path.join(root, "scripts", "run_sensitivity.py"), "--base-case", "ship_smoke",
       "--rows", "base", "rolling_0.1", "--members", "1", "--np", "1", "--jobs", "2", "--out", out, "--page", page,
       "--full", os.path.join(out, "no_full_run")]
p = subprocess.run(CMD, capture_output=True, text=True, errors="replace")
print(p.stdout[-1500:], p.stderr[-1500:])
testing.check(p.returncode == 0, "the study runs", "exit %d" % p.returncode)
table = json.load(open(os.path.join(out, "page", "accuracy.json")))
rows = {r["row"]: r for r in table["rows"] if r.get("n")}
testing.check(sorted(rows) == ["base", "rolling_0.1"], "the two rows have results", str(sorted(rows)))
for name, r in rows.items():
    member = json.load(open(os.path.join(out, name, "m0", "DEM", "post", "summary.json")))
    testing.check(r["n"] == 1 and r["mean_ice_resistance_N"] == member["mean_ice_resistance_N"]
                  and r["max_ice_resistance_N"] == member["max_ice_resistance_N"] and r["cores"] == 1,
                  "%s: the table has the member's mean and maximum, on one core" % name)
record = json.load(open(os.path.join(out, "rolling_0.1", "m0", "DEM", "post", "run.json")))
testing.check(record["parameters"].get("ice_rolling_friction") == "0.1" and
              record["parameters"].get("packing_seed") == "1", "the row's setting and the seed reached its run")
histories = [np.loadtxt(os.path.join(out, name, "m0", "DEM", "post", "resistance.txt")) for name in sorted(rows)]
testing.check(histories[0].shape == histories[1].shape and not np.array_equal(histories[0], histories[1]),
              "rolling friction changes the resistance history")
bending = rows["base"]["bending"]
testing.check(sorted(bending) == ["ship_5kn_1.5m", "ship_smoke"] and all(b.get("flexural_strength_Pa", 0) > 0
                                                                           for b in bending.values()),
              "the base bonds broken in bending on both ices")
ratio = bending["ship_5kn_1.5m"]["flexural_strength_Pa"] / 3e6
testing.check(0.15 <= ratio <= 0.80, "full case's ice: sigma_f / sigma_bond in 0.15-0.80", "%.3f" % ratio)
text = open(page).read()
testing.check("<!-- sensitivity results: begin -->" in text and "| rolling_0.1 |" in text and
              os.path.getsize(os.path.join(out, "page", "figures", "accuracy_sensitivity.png")) > 1000,
              "the page's section and the figure are written")
again = subprocess.run(CMD, capture_output=True, text=True, errors="replace")
testing.check(again.returncode == 0 and again.stdout.count("complete") == 2, "the same command again runs nothing",
              again.stdout[-300:])
testing.check([r for r in json.load(open(os.path.join(out, "page", "accuracy.json")))["rows"]] == table["rows"],
              "... and writes the same numbers")
bad = subprocess.run(CMD[:4] + ["--rows", "no_such_row"], capture_output=True, text=True, errors="replace")
testing.check(bad.returncode == 2 and "no_such_row" in bad.stderr, "an unknown row is refused", bad.stderr[-200:])
testing.finish()
