#!/usr/bin/python3
"""The model presets (icefoam.case.PRESETS, run_ship_case.py --preset NAME): every preset's
variables are case variables with valid values and say what they are; a --var of the same
name wins over the preset, the others keep the preset's values; an unknown preset stops the
runner with exit status 2 and names the presets, before anything is written.
Usage: test_presets.py REPO_ROOT"""
import os
import subprocess
import sys
import tempfile

from icefoam import case, ship_run, testing

root = sys.argv[1]
for name, (what, pairs) in sorted(case.PRESETS.items()):
    try:
        case.check_names(pairs, "preset")
        case.check_values(dict(pairs), {})
        ok = True
    except case.CaseError as e:
        ok, what = False, str(e)
    testing.check(ok and len(what) > 40, "preset %s: known variables, valid values, described" % name, what[:80])
preset = case.PRESETS["paper_literal"][1]
merged = dict(case.with_preset("paper_literal", [("bond_damping", "0.1")]))
testing.check(merged["bond_damping"] == "0.1" and all(merged[n] == v for n, v in preset if n != "bond_damping")
              and len(merged) == len(preset), "a --var wins over the preset; the rest keep the preset's values")
testing.check(case.with_preset(None, [("drag", "1")]) == [("drag", "1")], "no preset: the overrides alone")
work = tempfile.mkdtemp(prefix="preset_")
ship_run.copy_case("ship_smoke", work)
before = sorted(os.listdir(os.path.join(work, "DEM")))
p = subprocess.run(["/usr/bin/python3", os.path.join(root, "scripts", "run_ship_case.py"), work, "--no-setup",
                    "--preset", "no_such_preset"], capture_output=True, text=True)
testing.check(p.returncode == 2 and "no_such_preset" in p.stderr and "paper_literal" in p.stderr and
              sorted(os.listdir(os.path.join(work, "DEM"))) == before,
              "an unknown preset is refused with the presets named, nothing written", p.stderr.strip()[-160:])
testing.finish()
