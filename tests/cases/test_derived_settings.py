#!/usr/bin/python3
"""Derived settings and a user's hull, through the runner on the smoke case (1 s, 2 ranks):
 - dt auto: the runner takes 0.8 of the smaller of fix bond/parallel's limit for this sheet
   and 0.2 Rayleigh times; the fix, in the DEM run itself, reports the chosen step as the
   same fraction of its limit (to the 3 digits dt is rounded to);
 - ice_thickness instead of layers: 1.5 m of 1.5 m spheres is one layer;
 - hull_stl: the parametric hull written by make_hull.py and given back as a user's STL is
   measured from its triangles to the dimensions make_hull.py reports (1e-6 m) and runs;
 - the same command again finds the complete run of the same inputs and does nothing
   (exit 0, results untouched); with another input it refuses (exit 2) without --force.
Usage: test_derived_settings.py REPO_ROOT WORK_DIR"""
import json
import os
import re
import shutil
import subprocess
import sys

from icefoam import ship_run, testing

root, work = sys.argv[1], os.path.join(sys.argv[2], "derived_settings")
shutil.rmtree(work, ignore_errors=True)
case = os.path.join(work, "case")
ship_run.copy_case("ship_smoke", case)
hull_stl, hull_json = os.path.join(work, "my_hull.stl"), os.path.join(work, "my_hull.json")
subprocess.run(["/usr/bin/python3", os.path.join(root, "scripts", "make_hull.py"), "--out", hull_stl, "--json",
                hull_json, "--resolution", "2"], check=True, capture_output=True)
COMMAND = ["/usr/bin/python3", os.path.join(root, "scripts", "run_ship_case.py"), case, "--no-setup", "--np", "2",
           "--var", "dt", "auto", "--var", "run_time", "1", "--var", "ice_thickness", "1.5", "--var", "hull_stl", hull_stl]
p = subprocess.run(COMMAND, capture_output=True, text=True, errors="replace")
print(p.stdout[-2500:], p.stderr[-1500:])
if p.returncode != 0:
    testing.fail("the run failed (exit %d)" % p.returncode)
dem = os.path.join(case, "DEM")
record = json.load(open(os.path.join(dem, "post", "run.json")))
m = re.search(r"time step \(dt auto\) ([0-9.eE+-]+) s: 0.8 of the smaller of the bond limit ([0-9.eE+-]+) s and "
              r"0.2 x the Rayleigh time ([0-9.eE+-]+) s", p.stdout)
testing.check(m is not None and float(record["parameters"]["dt"]) == float(m.group(1)),
              "dt auto is printed and recorded", m.group(0) if m else "")
if m:
    dt, bond, rayleigh = (float(v) for v in m.groups())
    testing.check_close("dt auto = 0.8 x min(bond limit, 0.2 Rayleigh time), 3 digits", dt,
                        0.8 * min(bond, 0.2 * rayleigh), 5e-3)
    fraction = re.search(r"time step [0-9.eE+-]+ s = ([0-9.]+) x the bond stability limit ([0-9.eE+-]+) s",
                         open(os.path.join(dem, "log.liggghts")).read())
    testing.check(fraction is not None and abs(float(fraction.group(2)) - bond) <= 1e-5 * bond,
                  "the DEM run's fix bond/parallel has the same limit as the runner's check",
                  fraction.group(0) if fraction else "no time-step line in log.liggghts")
testing.check(record["parameters"]["layers"] == "1", "ice_thickness 1.5 m of 1.5 m spheres: 1 layer")
made = json.load(open(hull_json))["measured"]
used = json.load(open(os.path.join(dem, "hull.json")))["parameters"]
testing.check(all(abs(used[k] - made[m]) < 1e-6 for k, m in (("length", "L"), ("breadth", "B"), ("draught", "T"),
                                                               ("bow_length", "bow_length"),
                                                               ("stem_angle", "stem_angle"))),
              "hull_stl measured from its triangles: L, B, T, bow length and stem angle as make_hull.py measured them",
              "L %.3f B %.3f T %.3f" % (used["length"], used["breadth"], used["draught"]))
testing.check(record["status"] == "complete" and os.path.isfile(os.path.join(dem, "post", "summary.json")),
              "the run completes with the user's hull")
before = open(os.path.join(dem, "post", "resistance.txt")).read()
again = subprocess.run(COMMAND, capture_output=True, text=True, errors="replace")
testing.check(again.returncode == 0 and "nothing to do" in again.stdout and
              open(os.path.join(dem, "post", "resistance.txt")).read() == before,
              "the same command again: nothing to do, results untouched", "exit %d" % again.returncode)
other = subprocess.run(COMMAND + ["--var", "speed_kn", "4"], capture_output=True, text=True, errors="replace")
testing.check(other.returncode == 2 and "--force replaces it" in other.stderr, "another input without --force: refused",
              other.stderr.strip()[-160:])
testing.finish()
