#!/usr/bin/python3
"""How much of a ship case's sheet does nothing: the ice's speed by region in every VTK
dump of a completed run (DEM/post/ice_*.vtk), the premise of an active zone (issue 16:
ice far from the hull and at rest would cost nothing). Regions: near the track
(|y| < B/2 + 2 l_c), the far sides (|y| > B/2 + 2 l_c), and ahead of the stem by more
than 2 l_c; per region the rms vertical and horizontal speed and the fraction of
particles slower than 1 mm/s and than 1 % of the ship speed.
Prints a markdown table; with --out PAGE it replaces the script's section there.
Usage: bench_ice_motion.py CASE_DIR [--out docs/validation/ice_motion.md]"""
import argparse
import json
import os

import numpy as np

from icefoam import liggghts, report


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("case")
    parser.add_argument("--out")
    a = parser.parse_args()
    post = os.path.join(a.case, "DEM", "post")
    with open(os.path.join(post, "summary.json")) as f:
        summary = json.load(f)
    with open(os.path.join(post, "run.json")) as f:
        record = json.load(f)
    with open(os.path.join(a.case, "DEM", "hull.json")) as f:
        breadth = json.load(f)["parameters"]["breadth"]
    params, V = record["parameters"], record["ship_speed_m_s"]
    dt, gap, lc = float(params["dt"]), float(params["start_gap"]), summary["characteristic_length_m"]
    side = 0.5 * breadth + 2 * lc
    rows = ["| t (s) | stem x (m) | region | particles | rms v_z (m/s) | rms v_xy (m/s) | < 1 mm/s | < 0.01 V |",
            "|---|---|---|---|---|---|---|---|"]
    for step, path in liggghts.vtk_series(post, "ice_")[1:]:
        t = step * dt
        stem = -gap + V * t
        d = liggghts.read_vtk(path)
        x, v = np.asarray(d["x"]), np.asarray(d["v"])
        speed = np.linalg.norm(v, axis=1)
        regions = (("near the track", np.abs(x[:, 1]) < side), ("far sides", np.abs(x[:, 1]) >= side),
                   ("ahead > 2 l_c", x[:, 0] > stem + 2 * lc))
        for name, m in regions:
            if not m.any():
                continue
            rows.append("| %.0f | %.1f | %s | %d | %.3f | %.3f | %.3f | %.3f |" % (
                t, stem, name, m.sum(), np.sqrt(np.mean(v[m, 2] ** 2)), np.sqrt(np.mean(np.sum(v[m, :2] ** 2, 1))),
                np.mean(speed[m] < 1e-3), np.mean(speed[m] < 0.01 * V)))
    text = ("Case `%s`: ship speed %.3g m/s, breadth %g m, l_c %.1f m, so 'near the track' is |y| < %.1f m.\n\n"
            % (os.path.relpath(os.path.abspath(a.case), report.paths.ROOT), V, breadth, lc, side) + "\n".join(rows))
    print(text)
    if a.out:
        report.write_section(a.out, "bench_ice_motion.py", text)


if __name__ == "__main__":
    main()
