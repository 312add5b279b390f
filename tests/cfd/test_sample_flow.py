#!/usr/bin/python3
"""The frozen-flow coupling grid from a steady double body: scripts/sample_flow.py
(icefoam.hull_cfd.sample) on the make_hull hull, mesh_hull --double-body at h = 4 m,
run_hull --speed-kn 5 serially, sampled at a coarse spacing of 2 m over the default box.

  0. sample_flow refuses a missing case, a case without a time > 0 (meshed, not run), a
     missing hull STL and a hull other than the one the case was meshed around (exit 2, one line);
  a. the file reads back (icefoam.flow_grid.read) with the default box's counts, origin and
     spacing (worked out here from make_hull's hull.json), speed 5 kn, the hull's sha256;
  b. at rest far away: the earth-frame |u| on the front face (0.5 L ahead of the stem) and on
     the far side face (B/2 + 2 B out) is below FAR_TOL V (not so on the other two: the aft face,
     0.25 L behind the stern, is in the viscous wake, 40 % of V; the bottom face, 2 m below the
     keel, in the hull's boundary layer);
  c. (1) the grid holds what OpenFOAM's own probes (cellPoint) give at the same points, to
     PROBE_TOL: the node indices are mapped back right; (2) Bernoulli along the stagnation
     streamline (y = 0 at the surface) ahead of the stem, from the sampled grad p alone:
     -int grad p dx = rho (|U|^2/2 at the front face - |U|^2/2) within BERNOULLI_TOL of rho V^2/2;
  d. no water inside the hull: the NaN nodes' volume is the half hull's volume as the node
     layers sample it (its horizontal section at each layer x the layer's thickness) within
     NAN_VOLUME_TOL, and every NaN node lies within one mesh cell of the
     hull's wetted bounding box;
  e. stagnation ahead of the stem: the earth-frame ux at the first node ahead of the stem at the
     waterline is between STAG_RANGE V, and ux falls monotonically from there to the front face.

Usage: test_sample_flow.py <ICEFOAM_SOURCE_DIR> <CMAKE_BINARY_DIR> [--keep]
About 10 s on one core (the sampling itself about 1 s).
"""
import json
import math
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time

import numpy as np

from icefoam import flow_grid, hull, materials, openfoam, stl, testing
from icefoam.case import KNOT
from icefoam.hull_cfd import sample
from icefoam.openfoam import foam_header, write_times

H = 4.0                  # mesh basic size [m]
SPACING = 2.0            # grid node spacing [m]
SPEED_KN = 5.0
V = SPEED_KN * KNOT
RHO = materials.DEFAULT["rho_water"]

# Tolerances (measured values on this case in docs/reference/flow_grid.md, "Making a grid"):
# b. The double body's far field as a Rankine point source of strength Q = V A at the bow
#    (A: the double body's largest cross-section, 2 x 172 m^2; stagnation distance
#    r_s = sqrt(A / 4 pi) = 5.2 m): |u| = V (r_s / r)^2, 0.6 % of V on the front face 67 m from
#    the source and 0.9 % on the side face 56 m out, plus the blockage of the domain
#    (A/4 of its 192 m x 128 m half cross-section, U = -V held on its sides: 0.3 %);
#    2 % is 1.7 times the larger estimate (side, 1.2 %); measured 0.3 % and 1.0 %.
FAR_TOL = 0.02
# c1. The same interpolation (cellPoint) of the same fields at the same points: the printed
#     8 digits (writePrecision) are all that differ.
PROBE_TOL = 1e-6         # m/s and m/s^2 (kinematic grad p)
# c2. The CFD satisfies Bernoulli in the outer flow to 0.25 % of V^2/2 (test_hullCalmWater); on
#     top of that the Gauss-linear gradient on 4-32 m cells and the trapezoidal sum on 2 m nodes
#     (measured 0.3 %); from 3 h ahead of the stem on (closer, the no-slip wall value that
#     cellPoint spreads over the first cells is not inviscid outer flow).
BERNOULLI_TOL = 0.01     # of rho V^2 / 2
BERNOULLI_FROM = 3 * H   # m ahead of the stem
# d. Nodes as samples of the hull's indicator: about S / s^2 = 430 nodes within half a spacing of
#    the wetted half hull, each in or out at random: sigma about 6 nodes, 0.7 % of the 6576 m^3
#    (820 node volumes); on top, a mean offset of the snapped mesh surface of 0.1 m would be 2.6 %.
#    Measured 0.05 %.
NAN_VOLUME_TOL = 0.05
# e. Pushed forward (u = V at the stagnation point on the stem), by less than V. At the node 2 m
#    ahead, top layer: 0.12 V on h = 2 and 1.41 m with mesh_hull's flat surface cells (converged),
#    0.19 V on this h = 4 m mesh; 0.54 and 0.39 V on h = 4 and 2 m cubes, the no-slip stem spread
#    over a first cell 4 or 2 m deep (2026-12-25). A lower bound of a third of the converged value.
STAG_RANGE = (0.04, 1.0)


def run(cmd, env, **kw):
    return subprocess.run(cmd, capture_output=True, text=True, env=env, **kw)


def sh(cmd, cwd, log):
    try:
        openfoam.run_logged(cmd, cwd, log)
    except openfoam.CommandError as e:
        testing.fail(str(e))


def read_probes(path, n):
    """The values (n, 3) of a vector field in a probes output file (one time)."""
    rows = [l for l in open(path) if l.strip() and not l.startswith("#")]
    vals = np.array(re.sub(r"[()]", " ", rows[-1]).split()[1:], float)
    return vals.reshape(n, 3)


def main():
    root = os.path.abspath(sys.argv[1])
    keep = "--keep" in sys.argv
    env = dict(os.environ, ICEFOAM_ROOT=root)
    scripts = os.path.join(root, "scripts")
    work = tempfile.mkdtemp(prefix="sample_flow_")
    try:
        stl_path, json_path = os.path.join(work, "hull.stl"), os.path.join(work, "hull.json")
        subprocess.run([os.path.join(scripts, "make_hull.py"), "--out", stl_path, "--json", json_path],
                       check=True, env=env, stdout=subprocess.DEVNULL)
        case = os.path.join(work, "db")
        subprocess.run([os.path.join(scripts, "mesh_hull.py"), "--stl", stl_path, "--cell-size", str(H),
                        "--case", case, "--double-body"], check=True, env=env, stdout=subprocess.DEVNULL)
        out = os.path.join(work, "flow_grid.dat")
        cli = [os.path.join(scripts, "sample_flow.py"), "--out", out, "--spacing", str(SPACING)]

        # 0. errors
        missing = os.path.join(work, "nothing")
        for what, args, expect in (("a missing case", ["--case", missing, "--hull", stl_path], missing),
                                   ("a case not run (no time > 0)", ["--case", case, "--hull", stl_path],
                                    "no time folder > 0")):
            r = run(cli + args, env)
            testing.check(r.returncode == 2 and expect in r.stderr and len(r.stderr.strip().splitlines()) == 1,
                          f"sample_flow refuses {what}: rc {r.returncode}, '{r.stderr.strip()[:150]}'")

        subprocess.run([os.path.join(scripts, "run_hull.py"), "--case", case, "--speed-kn", str(SPEED_KN)],
                       check=True, env=env, stdout=subprocess.DEVNULL)
        r = run(cli + ["--case", case, "--hull", missing + ".stl"], env)
        testing.check(r.returncode == 2 and missing + ".stl" in r.stderr and len(r.stderr.strip().splitlines()) == 1,
                      f"sample_flow refuses a missing hull STL: rc {r.returncode}, '{r.stderr.strip()[:150]}'")

        other = os.path.join(work, "other.stl")
        stl.write_stl(other, stl.read_stl(stl_path) * [1.0, 1.0, 1.01])
        r = run(cli + ["--case", case, "--hull", other], env)
        testing.check(r.returncode == 2 and "meshed around another hull" in r.stderr and not os.path.exists(out),
                      f"sample_flow refuses a hull other than the case's: rc {r.returncode}, '{r.stderr.strip()[:150]}'")

        t0 = time.time()
        r = run(cli + ["--case", case, "--hull", stl_path], env)
        wall = time.time() - t0
        print(r.stdout.strip())
        print(r.stderr.strip())
        if r.returncode != 0 or not os.path.exists(out):
            testing.fail(f"sample_flow failed (rc {r.returncode})")
        print(f"INFO sampling wall time {wall:.2f} s (the CLI, OpenFOAM steps included)")

        # a. the file and its layout
        g = flow_grid.read(out)
        m = json.load(open(json_path))["measured"]
        L, B, x_aft = m["L"], m["B"], m["x_min"]       # make_hull: the stem on the waterline at x = 0
        s = SPACING
        x0, x1 = math.floor((x_aft - 0.25 * L) / s) * s, math.ceil(0.5 * L / s) * s
        y1 = math.ceil(2.5 * B / s) * s
        nz = int(math.ceil((-0.01 + m["T"] + 2.0) / s - 1e-9)) + 1     # to 2 m below the keel
        counts = (int(round((x1 - x0) / s)) + 1, int(round(y1 / s)) + 1, nz)
        origin = [x0, 0.0, -0.01 - (nz - 1) * s]
        testing.check(g["counts"] == counts and g["values"].shape == (nz, counts[1], counts[0], 6),
                      f"counts {g['counts']} = {counts} (x {x0:g}..{x1:g}, y 0..{y1:g}, z {origin[2]:g}..-0.01 m)")
        testing.check(np.allclose(g["origin"], origin, rtol=0, atol=1e-12) and g["spacing"] == [s] * 3,
                      f"origin {g['origin']}, spacing {g['spacing']} as asked")
        testing.check(abs(g["speed"] / V - 1) < 1e-6 and g["mirror_y"] and g["surface"] == 0.0
                      and g["hull_sha256"] == flow_grid.file_sha256(stl_path),
                      f"speed {g['speed']:.8g} m/s = 5 kn, mirror_y 1, surface 0, hull_sha256 of {stl_path}")

        x, y, z = flow_grid.node_coordinates(g)
        val = g["values"]
        u = val[..., :3]
        speed = np.linalg.norm(u, axis=-1)
        water = np.isfinite(val).all(axis=-1)
        testing.check((water == np.isfinite(val).any(axis=-1)).all(), "a node has all six numbers or none")

        # b. far field
        front, side = float(np.nanmax(speed[:, :, -1])), float(np.nanmax(speed[:, -1, :]))
        testing.check(front < FAR_TOL * V, f"front face x = {x[-1]:g} m: max |u| {100 * front / V:.2f} % of V "
                      f"< {100 * FAR_TOL:g} %")
        testing.check(side < FAR_TOL * V, f"side face y = {y[-1]:g} m: max |u| {100 * side / V:.2f} % of V "
                      f"< {100 * FAR_TOL:g} %")

        # c1. OpenFOAM probes at a few nodes (beside the hull, ahead, below, behind, on y = 0)
        nan = ~water
        near = water & (np.roll(nan, 1, 2) | np.roll(nan, -1, 2) | np.roll(nan, 1, 1) | np.roll(nan, 1, 0))
        rng = np.random.default_rng(1)
        picks = [tuple(p) for p in rng.permutation(np.argwhere(near))[:8]]
        picks += [tuple(p) for p in rng.permutation(np.argwhere(water & ~near))[:8]]
        picks.append((nz - 1, 0, int(np.argmin(np.abs(x - s)))))     # just ahead of the stem
        pts = [(x[i], y[j] + sample.Y_NUDGE, z[k]) for k, j, i in picks]
        latest = write_times(case)[-1]
        with open(os.path.join(case, "system", "probesCheck"), "w") as f:
            f.write(foam_header("dictionary", "probesCheck") + "functions\n{\n    probesCheck\n    {\n"
                    "        type probes;\n        libs (sampling);\n        interpolationScheme cellPoint;\n"
                    "        fields (U grad(p));\n        probeLocations\n        (\n"
                    + "".join("            (%.12g %.12g %.12g)\n" % p for p in pts) + "        );\n    }\n}\n")
        sh(f"postProcess -dict system/probesCheck -time {latest} -fields '(U grad(p))'", case, "log.probesCheck")
        pdir = os.path.join(case, "postProcessing", "probesCheck", latest)
        Up, gp = read_probes(os.path.join(pdir, "U"), len(pts)), read_probes(os.path.join(pdir, "grad(p)"), len(pts))
        Ug = np.array([u[p] for p in picks]) - [V, 0, 0]
        gg = np.array([val[p][3:] for p in picks]) / RHO
        on_plane = np.array([p[1] == 0 for p in picks])
        Up[on_plane, 1] = gp[on_plane, 1] = 0.0          # the sampler sets uy = gy = 0 on y = 0 (symmetry)
        dU, dg = float(np.abs(Ug - Up).max()), float(np.abs(gg - gp).max())
        testing.check(dU < PROBE_TOL and dg < PROBE_TOL, f"grid = OpenFOAM probes (cellPoint) at {len(pts)} nodes: "
                      f"max |dU| {dU:.1e} m/s, max |d grad p| {dg:.1e} m/s^2 < {PROBE_TOL:g} "
                      f"(|U| up to {np.abs(Up).max():.2f} m/s)")

        # c2. Bernoulli along the stagnation streamline, from grad p
        ahead = x >= 0
        xs, line = x[ahead], val[-1, 0][ahead]
        q = 0.5 * np.sum((line[:, :3] - [V, 0, 0]) ** 2, axis=1)
        gx = line[:, 3]                        # Pa/m
        dp_int = -np.concatenate([np.cumsum((0.5 * (gx[1:] + gx[:-1]) * np.diff(xs))[::-1])[::-1], [0.0]])
        dp_bern = RHO * (q[-1] - q)            # p(x) - p(x1) by Bernoulli
        sel = xs >= BERNOULLI_FROM
        err = float(np.abs(dp_int - dp_bern)[sel].max() / (0.5 * RHO * V ** 2))
        k = int(np.argmax(sel))
        testing.check(err < BERNOULLI_TOL, f"Bernoulli ahead of the stem (x {xs[sel][0]:g}..{xs[-1]:g} m, y = 0, "
                      f"z = {z[-1]:g}): -int gx dx = rho d(|U|^2/2) within {100 * err:.2f} % of rho V^2/2 < "
                      f"{100 * BERNOULLI_TOL:g} % (at x = {xs[k]:g}: {dp_int[k]:.1f} vs {dp_bern[k]:.1f} Pa)")

        # d. no water inside the hull
        w = np.ones(nan.shape)
        w[-1] *= (0.01 + s / 2) / s      # the top layer holds the water from z = -0.01 - s/2 up to 0
        w[:, 0] *= 0.5                   # the y = 0 layer holds y >= 0 only
        v_nan = float((w * nan).sum() * s ** 3)
        # the nodes sample the hull layer by layer: each layer k stands for its horizontal section
        # A(z_k) over its thickness (a midpoint rule in z, which a flat keel between two layers
        # makes differ from the hull's volume by A_keel times the offset)
        tris = stl.read_stl(stl_path)
        layer_w = w[:, 1, 1] / w[0, 1, 1]
        v_hull = sum(0.5 * hull.section_area(hull.slice_plane(tris, 2, zk), 2) * s * wk
                     for zk, wk in zip(z, layer_w))
        testing.check_close(f"NaN nodes ({int(nan.sum())}) x their volume = the half hull's horizontal sections at "
                            f"the {len(z)} node layers x their thickness", v_nan, v_hull, NAN_VOLUME_TOL)
        kk, jj, ii = np.nonzero(nan)
        inside = ((x[ii] > x_aft - H) & (x[ii] < H) & (y[jj] < B / 2 + H)).all() if len(ii) else True
        testing.check(inside, f"every NaN node within h = {H:g} m of the hull's wetted box (x {x_aft:.1f}..0, "
                      f"y 0..{B / 2:g}): NaN at x {x[ii].min():g}..{x[ii].max():g}, y up to {y[jj].max():g} m")

        # e. stagnation ahead of the stem
        ux = line[:, 0]
        i1 = int(np.argmax(xs > 0))
        testing.check(STAG_RANGE[0] * V < ux[i1] <= STAG_RANGE[1] * V,
                      f"stagnation: earth-frame ux at x = {xs[i1]:g} m, y = 0, z = {z[-1]:g} m is {ux[i1]:.3f} m/s "
                      f"= {ux[i1] / V:.2f} V, in {STAG_RANGE} V (pushed forward)")
        mono = bool((np.diff(ux[i1:]) < 0).all() and (ux[i1:] > 0).all())
        testing.check(mono, f"ux falls monotonically ahead, {ux[i1]:.3f} -> {ux[-1]:.4f} m/s at x = {xs[-1]:g} m, "
                      "and stays > 0")
    finally:
        if keep:
            print("kept", work)
        else:
            shutil.rmtree(work, ignore_errors=True)
    testing.finish()


if __name__ == "__main__":
    main()
