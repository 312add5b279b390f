#!/usr/bin/python3
"""Frozen and live flow give nearly the same particle forces (issue 14): the smoke case at the
frozen level (the steady double body, carried with the ship) and at the live level with the
default warm-up (the 10 s ramp and one ship length at speed, so that the flow around the bow
is steady), the same packing, both on h = 2 m meshes of the same cells below z = 0. Compared:
the fluid's horizontal force on every particle at the DEM's t = 0 (drag + non-hydrostatic
pressure, fix fluid/force's per-atom loads in DEM/post/initial.txt), before the ship touches
the ice, so that both runs see the same particles in the same places.
 - the total horizontal force on the sheet (along the track): live within TOTAL_TOL of frozen;
 - particle by particle: the rms of the difference below PARTICLE_TOL of the rms force.
The buoyancy is not compared: the live level has the bow's surface elevation, the frozen level
the calm surface, by design (docs/validation/fluid_levels.md, "Frozen against live").
Tolerances: the two flows agree near the surface to 0.05 V rms of disturbances of 0.17 V
(docs/validation/steady_vs_transient.md, h = 2 m), about 30 %; the horizontal force on the
sheet is mostly the pressure force (9 of 10 kN at the frozen level), linear in the dynamic
pressure V u', so TOTAL_TOL = 0.3; a particle's drag goes with the square of its velocity,
so PARTICLE_TOL = 0.6. Measured (2026-12-25): total 10.4 kN frozen, 11.6 kN live (+11 %),
particle rms difference 0.25 of the rms force (36 N). With cubes at the surface (mesh_hull
--surface-aspect 1, the forward current) the same test gives the numbers in
docs/validation/fluid_levels.md, "Frozen against live".
Usage: test_ship_frozen_vs_live.py REPO_ROOT WORK_DIR"""
import json
import os
import shutil
import subprocess
import sys

import numpy as np

from icefoam import liggghts, ship_run, testing

root, work = sys.argv[1], os.path.join(sys.argv[2], "frozen_vs_live")
RUNNER = ["/usr/bin/python3", os.path.join(root, "scripts", "run_ship_case.py")]
SHORT = ["--var", "run_time", "1"]     # the forces at t = 0 are all this test reads (the runner wants contact)
TOTAL_TOL = 0.3
PARTICLE_TOL = 0.6
HORIZONTAL = {"drag": ("f_water[2]", "f_water[3]"), "pressure": ("f_water[5]", "f_water[6]")}
shutil.rmtree(work, ignore_errors=True)


def run(level, np_):
    folder = os.path.join(work, level)
    ship_run.copy_case("ship_smoke", folder)
    p = subprocess.run(RUNNER + [folder, "--np", str(np_), "--no-setup", "--var", "fluid_level", level] + SHORT,
                       capture_output=True, text=True, errors="replace")
    print(p.stdout[-1500:], p.stderr[-1500:])
    if p.returncode != 0:
        testing.fail("%s did not run (exit %d)" % (level, p.returncode))
    (step, atoms), = liggghts.read_dump(os.path.join(folder, "DEM", "post", "initial.txt"))
    with open(os.path.join(folder, "DEM", "post", "run.json")) as f:
        info = json.load(f)
    force = np.stack([sum(atoms[c[k]] for c in HORIZONTAL.values()) for k in range(2)], axis=1)
    return atoms["id"], force, info


frozen_id, frozen, _ = run("frozen", 2)
live_id, live, live_info = run("live", 1)
testing.check(np.array_equal(frozen_id, live_id), "the same particles in both runs", "%d particles" % len(frozen_id))
total_f, total_l = frozen[:, 0].sum(), live[:, 0].sum()
testing.check(abs(total_l - total_f) < TOTAL_TOL * abs(total_f),
              "total horizontal fluid force along the track, live within %g of frozen" % TOTAL_TOL,
              "frozen %.0f N, live %.0f N (%+.0f %%)" % (total_f, total_l, 100 * (total_l / total_f - 1)))
rms = np.sqrt(np.mean(np.sum(frozen ** 2, axis=1)))
diff = np.sqrt(np.mean(np.sum((live - frozen) ** 2, axis=1)))
testing.check(diff < PARTICLE_TOL * rms, "particle by particle, rms of live - frozen below %g of the rms force" % PARTICLE_TOL,
              "%.1f N of %.1f N (%.2f); largest particle force frozen %.0f N, live %.0f N"
              % (diff, rms, diff / rms, np.abs(frozen).max(), np.abs(live).max()))
print("INFO live warm-up %.1f s of fluid time before the DEM's t = 0" % live_info["live_warmup_s"])
testing.finish()
