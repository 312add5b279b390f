#!/usr/bin/python3
"""Where a ship case's ice resistance comes from, from the run's own output (no new run):
the hull's per-triangle contact stresses (DEM/post/hull_*.vtk: normal_stress_average and
shear_stress_average, LIGGGHTS mesh/surface/stress) in every dump within the averaging
window, split by hull zone and into normal pressure and friction.

Resistance of a triangle (area A, outward normal n, stem ahead at +x): the ice pushes
with sigma_n along -n, so the normal part is sigma_n A n_x; friction acts along the
surface against the ice sliding aft, so its part is at most sigma_t A sqrt(1 - n_x^2)
(the stress file holds the shear magnitude only: the friction is taken along the surface's
steepest x direction, an upper bound). The sum of both is checked against the hull force
the run recorded at the same step (resistance.txt).

Zones (x from the stem, B the breadth, L_b the bow length, hull.json): flat bottom (n_z < -0.9,
|n_x| < 0.1; the stem's faces, 20 deg to the waterline plane, point down as well),
stem (x > -L_b / 3 and |y| < B / 4), bow shoulders (the rest of x > -L_b), parallel
body and stern (x <= -L_b). Also: the time and stem travel from first contact to the first
broken bond and to the first piece, beside the paper's Sec. 4.2, and Lindqvist's (1989)
crushing, bending and submersion parts.
Prints markdown; with --out PAGE it replaces the script's section there.
Usage: bench_resistance_zones.py CASE_DIR [--out docs/validation/ship_5kn_1.5m.md]"""
import argparse
import json
import os

import numpy as np

from icefoam import liggghts, lindqvist, report


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("case")
    parser.add_argument("--out")
    a = parser.parse_args()
    dem = os.path.join(a.case, "DEM")
    post = os.path.join(dem, "post")
    s = json.load(open(os.path.join(post, "summary.json")))
    record = json.load(open(os.path.join(post, "run.json")))
    hull = json.load(open(os.path.join(dem, "hull.json")))["parameters"]
    dt, gap, V = float(record["parameters"]["dt"]), float(record["parameters"]["start_gap"]), record["ship_speed_m_s"]
    hist = np.loadtxt(os.path.join(post, "resistance.txt"))
    B, Lb = hull["breadth"], hull["bow_length"]

    zones = ("stem", "bow shoulders", "parallel body and stern", "flat bottom")
    sums = {z: np.zeros(2) for z in zones}
    checks, used = [], 0
    for step, path in liggghts.vtk_series(post, "hull_"):
        t = step * dt
        if not (s["t_bow_in_s"] <= t <= s["t_far_edge_s"]):
            continue
        tris, f = liggghts.read_mesh_vtk(path)
        stem = -gap + V * t
        cross = np.cross(tris[:, 1] - tris[:, 0], tris[:, 2] - tris[:, 0])
        area = 0.5 * np.linalg.norm(cross, axis=1)
        nrm = cross / np.maximum(2 * area, 1e-30)[:, None]
        centre = tris.mean(axis=1)
        x = centre[:, 0] - stem
        normal = f["normal_stress_average"] * area * nrm[:, 0]
        friction = f["shear_stress_average"] * area * np.sqrt(np.clip(1 - nrm[:, 0] ** 2, 0, 1))
        bottom = (nrm[:, 2] < -0.9) & (np.abs(nrm[:, 0]) < 0.1)   # flat: the stem's own faces slope down too
        stem_zone = ~bottom & (x > -Lb / 3) & (np.abs(centre[:, 1]) < B / 4)
        bow = ~bottom & ~stem_zone & (x > -Lb)
        body = ~bottom & ~stem_zone & ~bow
        for z, m in zip(zones, (stem_zone, bow, body, bottom)):
            sums[z] += [normal[m].sum(), friction[m].sum()]
        row = np.argmin(np.abs(hist[:, 0] - t))
        checks.append((t, normal.sum() + friction.sum(), normal.sum(), -hist[row, 2]))
        used += 1
    total = sum(v.sum() for v in sums.values())
    rows = ["| zone | normal (MN) | friction, upper bound (MN) | share of the sum |", "|---|---|---|---|"]
    for z in zones:
        n_, f_ = sums[z] / used
        rows.append("| %s | %.3f | %.3f | %.0f %% |" % (z, n_ / 1e6, f_ / 1e6, 100 * (n_ + f_) / (total / used)))
    all_n = sum(v[0] for v in sums.values()) / used
    all_f = sum(v[1] for v in sums.values()) / used
    rows.append("| all | %.3f | %.3f | |" % (all_n / 1e6, all_f / 1e6))
    c = np.array(checks)
    check = ("Check against the recorded hull force at the same steps (%d dumps in the window, %.0f-%.0f s): "
             "mean R from the stresses %.3f MN (normal part alone %.3f MN) against %.3f MN recorded; "
             "the recorded mean over the whole window, all %d samples: %.3f MN."
             % (used, c[0, 0], c[-1, 0], c[:, 1].mean() / 1e6, c[:, 2].mean() / 1e6, c[:, 3].mean() / 1e6,
                len(hist), s["mean_ice_resistance_N"] / 1e6))
    cs = s["crack_sequence"]
    t0 = s["t_first_contact_s"]
    seq = ["| event | this run: t (s), stem travel since contact (m) | Ni et al. 2020, Sec. 4.2 |", "|---|---|---|",
           "| first contact | %.2f, 0 | - |" % t0,
           "| first broken bond | %.2f, %.1f | first crack and peak about 9 s |" % (
               cs["t_first_bond_broken_s"], V * (cs["t_first_bond_broken_s"] - t0)),
           "| first piece of >= %d particles (at a dump) | %.0f, %.1f | first circular crack about 14 s |" % (
               cs["piece_min_particles"], cs["t_first_piece_s"], V * (cs["t_first_piece_s"] - t0)),
           "| whole bow in the ice | %.2f, %.1f | about 18 s |" % (s["t_bow_in_s"], V * (s["t_bow_in_s"] - t0))]
    mat = record["materials"]       # as the post-processing computes it (its total is summary.json's)
    lq = lindqvist.resistance(hull["length"], B, hull["draught"], hull["stem_angle"], hull["waterline_angle"],
                              s["thickness_m"], V, youngs_modulus=mat["flexural_modulus"],
                              poisson=mat["flexural_poisson"], rho_ice=mat["rho_ice"], rho_water=mat["rho_water"],
                              friction=mat["ice_friction"], g=mat["gravity"])
    assert abs(lq["total"] - s["lindqvist_N"]) < 1e-6 * s["lindqvist_N"], "Lindqvist differs from summary.json's"
    lind = ["| Lindqvist (1989) part | MN |", "|---|---|"] + [
        "| %s | %.2f |" % (k, lq[k] / 1e6) for k in ("crushing", "bending", "submersion")] + [
        "| total at %.3g m/s (speed factors on crushing + bending and on submersion) | %.2f |" % (V, lq["total"] / 1e6)]
    text = ("Within the averaging window (%.1f-%.1f s), mean over the dumps:\n\n" % (s["t_bow_in_s"], s["t_far_edge_s"])
            + "\n".join(rows) + "\n\n" + check + "\n\n" + "\n".join(seq) + "\n\n" + "\n".join(lind))
    print(text)
    if a.out:
        report.write_section(a.out, "bench_resistance_zones.py", text)


if __name__ == "__main__":
    main()
