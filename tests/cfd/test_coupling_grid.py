#!/usr/bin/python3
"""The live coupling grid: iceInterFoam's snapshots (system/couplingGrid, run_hull --coupling-grid).

Coarse hull mesh (h = 4 m, as test_hullCalmWater.py), grid spacing 2 m; what is checked and why
the bounds (docs/reference/flow_grid.md, "Live snapshots"; measured values in
docs/reference/hull_cfd.md, "The live coupling grid"):
  (d) refusals: run_hull --coupling-grid on a double body and --coupling-spacing alone (exit 2);
      iceInterFoam with a bad system/couplingGrid (a missing key, counts not positive integers,
      a spacing <= 0, a hullSha256 that is not 64 hex digits) stops before its first step with a
      FOAM FATAL IO ERROR naming the dictionary and the key, and writes no snapshot;
  (a) hull at rest (static mesh): the surface per column from alpha (as the DEM takes it) is
      z = 0, |u| and grad(p_rgh) in the water vanish (the calm water is an exact discrete
      equilibrium, test_hullCalmWater); OpenFOAM's cellPoint alpha instead, for comparison (INFO);
  (b) 5 kn, ramp RAMP s, END s, serial: one snapshot per step from writeFrom on, times = fluid
      time - timeOffset, no .tmp left, `done`; the grid moves with the hull: the last snapshot
      equals OpenFOAM's own sampling (sets, cloud of the nodes moved by the mesh displacement) at
      the written end time to float32 round-off: cellPoint alpha U and alpha grad(p_rgh) over
      cellPoint alpha (the fields the writer interpolates, written by --coupling-write-fields and
      checked in the cells against alpha, U and postProcess's grad(p_rgh)), and the cells' alpha
      at the 8 points of each node's vertical segment, averaged here; what plain cellPoint U
      would give (INFO); the water far ahead of the bow nearly at rest;
  (c) the same run decomposed, mpirun -np 2: the same nodes found, the same snapshot times, the
      values within SERIAL_PARALLEL_* of the serial ones.

Usage: test_coupling_grid.py <ICEFOAM_SOURCE_DIR> <CMAKE_BINARY_DIR> [--keep]
"""
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile

import numpy as np

from icefoam import flow_grid, testing
from icefoam.case import KNOT
from icefoam.hull_cfd.run import surge
from icefoam.openfoam import CommandError, read_internal_field, read_points, run_logged

H = 4.0                          # m, mesh basic size (background 32 m)
SPACING = 2.0                    # m, grid spacing
REST_END, REST_T0 = 2.0, 1.0     # s, hull at rest: end time, timeOffset
SPEED_KN, RAMP, END, T0 = 5.0, 2.0, 4.0, 3.0   # moving run: the last snapshot is at fluid time END
V = SPEED_KN * KNOT
N_ALPHA = 8                      # points per node segment (couplingGridWriter.C nAlpha)
NUDGE = 1e-6                     # m, couplingGridWriter.C nudge
WATER_MIN = 1e-3                 # couplingGridWriter.C waterMin: below it plain cellPoint (the air)

# (a) At rest the surface lies on the z = 0 cell faces (pin_waterline) and alpha is exactly 0 or 1
# in every cell, so each node's segment mean is k/n exactly and the column integral is exact up to
# float32 rounding of alpha (2^-24 relative, times at most nz spacings): 1e-6 m. U and p_rgh are
# the exact equilibrium 0 to round-off (test_hullCalmWater measured 6e-14 m/s): the bounds,
# 1e-6 V and 1e-8 rho g, sit far above round-off and far below anything the ice could feel.
ETA_REST_TOL = 1e-6              # m
U_REST_MAX = 1e-6 * V            # m/s
G_REST_MAX = 1e-8 * 1025 * 9.81  # Pa/m
# (b) Snapshot = OpenFOAM's sampling at the moved nodes: float32 holds 2^-24 ~ 6e-8 of a value;
# the written fields (writePrecision 12), the 1e-12 positions and the weights found at t = 0 and
# used at t = END add < 1e-9 relative: |snap - sets| <= SETS_REL |v| + floor
SETS_REL = 2e-7
SETS_FLOOR = dict(U=1e-9, g=1e-6, alpha=1e-7)   # m/s, Pa/m, -
DISPLACEMENT_TOL = 1e-6          # m, snapshot header's d against the written mesh points
SURGE_TOL = 1e-3                 # m, against the analytic ramp (the motion table is a 0.02 s spline)
# Far ahead (the front face, 0.5 L ahead of the stem, in the water): the bow's source-like
# disturbance at 0.5 L is ~0.6 % of V (docs/reference/flow_grid.md, point-source estimate);
# the bound of the frozen grid's face speed
FRONT_MAX = 0.02 * V             # m/s
# (c) Serial and np 2 solve the same equations to the linear solvers' tolerances (system/fvSolution:
# p_rgh to 1e-8 with relTol 0 in the final corrector), so their fields differ by what the solvers
# leave, far below the physics: the bounds are 1e-4 of V for U, 1e-4 of the dynamic-pressure
# gradient scale 0.5 rho V^2 / h for grad(p_rgh), 1e-4 for alpha (measured: hull_cfd.md)
SERIAL_PARALLEL_TIME = 1e-6      # s
SERIAL_PARALLEL_U = 1e-4 * V     # m/s
SERIAL_PARALLEL_G = 1e-4 * 0.5 * 1025 * V ** 2 / H   # Pa/m (0.085)
SERIAL_PARALLEL_ALPHA = 1e-4


def sh(cmd, case, log):
    """An OpenFOAM command in case (icefoam.openfoam.run_logged); a failure ends the test."""
    try:
        run_logged(cmd, case, log)
    except CommandError as e:
        testing.fail(str(e))


def snapshots(case):
    d = os.path.join(case, "couplingGrid")
    names = sorted(os.listdir(d))
    snaps = [n for n in names if re.fullmatch(r"snapshot_\d{6}\.bin", n)]
    return d, names, snaps, [flow_grid.read_snapshot(os.path.join(d, n)) for n in snaps]


def comment_value(snap, key):
    """A number after `key` in the snapshot's comment lines (e.g. 'fluid time')."""
    for c in snap["comments"]:
        m = re.search(re.escape(key) + r" ([-0-9.eE+]+(?: [-0-9.eE+]+ [-0-9.eE+]+)?)", c)
        if m:
            return np.array(m.group(1).split(), float)
    raise KeyError(key)


def node_positions(snap, d):
    """Node positions (nz, ny, nx, 3) in the mesh: ship frame + d; the y = 0 layer NUDGE toward +y."""
    x, y, z = flow_grid.node_coordinates(snap)
    Z, Y, X = np.meshgrid(z, y, x, indexing="ij")
    P = np.stack([X, Y, Z], axis=-1) + np.asarray(d, float)
    P[:, 0, :, 1] += NUDGE
    return P


def sample(case, time, points, fields, scheme, name):
    """OpenFOAM's own sampling (a sets function object, cloud of points) at time: a dict field ->
    array (n, k) with NaN where OpenFOAM found no cell."""
    v = lambda p: "(%s)" % " ".join("%.15g" % c for c in p)
    func = "cg_" + name
    with open(os.path.join(case, "system", func), "w") as f:
        f.write("FoamFile { version 2.0; format ascii; class dictionary; object %s; }\n" % func)
        f.write("functions { %s { type sets; libs (sampling); interpolationScheme %s; setFormat raw; "
                "writeControl onEnd; fields (%s); sets ( pts { type cloud; axis xyz; points (\n" % (
                    func, scheme, " ".join(fields)))
        f.write("\n".join(v(p) for p in points))
        f.write("\n); } ); } }\n")
    sh(f"postProcess -dict system/{func} -time {time} -fields '({' '.join(fields)})'", case, "log." + func)
    out_dir = os.path.join(case, "postProcessing", func, time)
    found = {}
    for fn in sorted(os.listdir(out_dir)):
        data = np.loadtxt(os.path.join(out_dir, fn), ndmin=2)
        # the cloud set writes the points it found in the order given: match them in turn
        rows, i = np.empty(len(data), int), 0
        for r, p in enumerate(data[:, :3]):
            while i < len(points) and np.abs(points[i] - p).max() > 1e-6 * (1 + np.abs(p).max()):
                i += 1
            if i == len(points):
                testing.fail(f"{fn}: sampled point {p} is none of the points asked for, in order")
            rows[r], i = i, i + 1
        rest, names = fn[len("pts_"):-len(".xy")], []     # pts_<field>_<field>.xy, fields of one type
        while rest:
            fld = next((f for f in fields if rest == f or rest.startswith(f + "_")), None)
            if fld is None:
                testing.fail(f"{fn}: a field not asked for")
            names.append(fld)
            rest = rest[len(fld) + 1:]
        k = (data.shape[1] - 3) // len(names)
        for j, fld in enumerate(names):
            arr = np.full((len(points), k), np.nan)
            arr[rows] = data[:, 3 + j * k:3 + (j + 1) * k]
            found[fld] = arr
    return found


def run_hull(args, env, expect_rc=0):
    r = subprocess.run([os.path.join(ROOT, "scripts", "run_hull.py")] + args, capture_output=True, text=True, env=env)
    if expect_rc is not None and r.returncode != expect_rc:
        testing.fail(f"run_hull {' '.join(args)}: rc {r.returncode}\n{r.stdout[-2000:]}\n{r.stderr[-2000:]}")
    return r


def check_series(case, t0, write_from, label):
    """(b): one snapshot per step from writeFrom on, times, no .tmp, done. Returns the snapshots."""
    d, names, files, snaps = snapshots(case)
    log = open(os.path.join(case, "log.iceInterFoam")).read()
    steps = [float(t) for t in re.findall(r"^Time = (\S+)", log, re.M)]
    want = [t for t in steps if t >= write_from - 1e-9]
    testing.check(len(snaps) == len(want) and files == ["snapshot_%06d.bin" % i for i in range(len(want))],
                  f"{label}: {len(snaps)} snapshots numbered 0..{len(snaps) - 1}, one per step from writeFrom "
                  f"{write_from:g} s on ({len(want)} of the {len(steps)} steps)")
    tf = np.array([comment_value(s, "fluid time")[0] for s in snaps])
    times = np.array([s["time"] for s in snaps])
    n = min(len(tf), len(want))
    dev_log = np.abs(tf[:n] - np.array(want[:n])).max() if n else np.inf
    dev_t = np.abs(times - (tf - t0)).max() if len(tf) else np.inf
    testing.check(dev_log < 1e-7 and dev_t < 1e-12, f"{label}: snapshot time = fluid time - timeOffset (within "
                  f"{dev_t:.1e} s), fluid times those of the log's steps (within {dev_log:.1e} s, 8 digits)")
    tmp = [n for n in names if n.endswith(".tmp")]
    testing.check(not tmp, f"{label}: no .tmp left ({len(tmp)})")
    done = open(os.path.join(d, "done")).read() if os.path.exists(os.path.join(d, "done")) else ""
    m = re.fullmatch(r"snapshots (\d+) last_time (\S+)\n", done)
    testing.check(bool(m) and int(m.group(1)) == len(snaps) and len(snaps) and float(m.group(2)) == times[-1],
                  f"{label}: done says '{done.strip()}'")
    return snaps


def main():
    global ROOT
    ROOT = os.path.abspath(sys.argv[1])
    keep = "--keep" in sys.argv
    env = dict(os.environ, ICEFOAM_ROOT=ROOT, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    work = tempfile.mkdtemp(prefix="couplingGrid_")
    try:
        stl = os.path.join(work, "hull.stl")
        subprocess.run([os.path.join(ROOT, "scripts", "make_hull.py"), "--out", stl], check=True,
                       stdout=subprocess.DEVNULL)
        case = os.path.join(work, "h4")
        subprocess.run([os.path.join(ROOT, "scripts", "mesh_hull.py"), "--stl", stl, "--cell-size", str(H),
                        "--case", case], check=True, env=env, stdout=subprocess.DEVNULL)
        # the fields of the written times to 12 digits, so that OpenFOAM's sampling of them is
        # the solver's to round-off (the solution itself does not depend on it)
        cd = os.path.join(case, "system", "controlDict")
        text = open(cd).read()
        open(cd, "w").write(re.sub(r"writePrecision\s+[^;]+;", "writePrecision  12;", text))

        # (d) run_hull's refusals
        fake = os.path.join(work, "db")
        os.makedirs(os.path.join(fake, "constant", "polyMesh"))
        json.dump(dict(model="doubleBody"), open(os.path.join(fake, "meshInfo.json"), "w"))
        r = run_hull(["--case", fake, "--coupling-grid", "1"], env, None)
        testing.check(r.returncode == 2 and "--coupling-grid is for the transient" in r.stderr,
                      f"run_hull refuses --coupling-grid on a double body: rc {r.returncode}, '{r.stderr.strip()[:90]}'")
        r = run_hull(["--case", case, "--coupling-spacing", "1"], env, None)
        testing.check(r.returncode == 2 and "need --coupling-grid" in r.stderr,
                      f"run_hull refuses --coupling-spacing without --coupling-grid: rc {r.returncode}")

        # (a) hull at rest
        run_hull(["--case", case, "--speed-kn", "0", "--end", str(REST_END), "--coupling-grid", str(REST_T0),
                  "--coupling-spacing", str(SPACING)], env)
        info = json.load(open(os.path.join(case, "runInfo.json")))["coupling_grid"]
        rest = check_series(case, REST_T0, info["write_from"], "at rest")
        g = rest[-1]
        v = g["values"]
        water = v[..., 6] == 1.0
        eta = flow_grid.column_surface(g)
        n_col = int(np.isfinite(eta).sum())
        testing.check(n_col > 0.8 * g["counts"][0] * g["counts"][1] and np.nanmax(np.abs(eta)) < ETA_REST_TOL,
                      f"at rest: surface per column from alpha max |eta| = {np.nanmax(np.abs(eta)):.1e} m < "
                      f"{ETA_REST_TOL:g} ({n_col} columns)")
        umax = np.nanmax(np.linalg.norm(v[..., :3], axis=-1))
        gmax = np.nanmax(np.linalg.norm(v[..., 3:6], axis=-1)[water])
        testing.check(umax < U_REST_MAX, f"at rest: max |u| {umax:.1e} m/s < {U_REST_MAX:.1e}")
        testing.check(gmax < G_REST_MAX, f"at rest: max |grad p_rgh| in the water {gmax:.1e} Pa/m < {G_REST_MAX:.1e}")
        # for comparison, what OpenFOAM's cellPoint alpha at the nodes would give
        P = node_positions(g, [0.0, 0.0, 0.0])
        cp = sample(case, "%g" % REST_END, P.reshape(-1, 3), ["alpha.water"], "cellPoint", "restAlpha")
        a_cp = cp["alpha.water"][:, 0].reshape(v.shape[:3])
        eta_cp = flow_grid.column_surface(dict(g, values=np.concatenate([v[..., :6], a_cp[..., None]], axis=-1)))
        print(f"INFO at rest: with OpenFOAM's cellPoint alpha at the nodes instead, max |eta| = "
              f"{np.nanmax(np.abs(eta_cp)):.2f} m, mean {np.nanmean(eta_cp):+.3f} m (it spreads alpha over the "
              "cells above and below the surface)")

        # (d) iceInterFoam refuses a bad dictionary (the case of (a): fields in 0/, static mesh)
        good = open(os.path.join(case, "system", "couplingGrid")).read()
        for key, bad, expect in (
                ("writeFrom", re.sub(r"\nwriteFrom[^\n]*", "", good), "Entry 'writeFrom' not found in dictionary"),
                ("counts", re.sub(r"\ncounts\s+\([^)]*\)", "\ncounts (103 0 7)", good), "Entry 'counts'"),
                ("counts", re.sub(r"\ncounts\s+\([^)]*\)", "\ncounts (103 29 7.5)", good), "Entry 'counts'"),
                ("spacing", re.sub(r"\nspacing\s+\([^)]*\)", "\nspacing (2 0 2)", good), "Entry 'spacing'"),
                ("hullSha256", re.sub(r'\nhullSha256\s+"[^"]*"', '\nhullSha256 "abc123"', good), "Entry 'hullSha256'")):
            open(os.path.join(case, "system", "couplingGrid"), "w").write(bad)
            shutil.rmtree(os.path.join(case, "couplingGrid"), ignore_errors=True)
            try:
                run_logged("iceInterFoam", case, "log.badGrid")
                rc = 0
            except CommandError as e:
                rc = int(re.search(r"\(rc (-?\d+)\)", str(e)).group(1))
            out = open(os.path.join(case, "log.badGrid")).read()
            ok = (rc != 0 and "FOAM FATAL IO ERROR" in out and expect in out and "system/couplingGrid" in out
                  and "Time = " not in out and not os.path.exists(os.path.join(case, "couplingGrid", "snapshot_000000.bin")))
            msg = next((l for l in out.splitlines() if expect in l), "")
            testing.check(ok, f"iceInterFoam refuses a bad {key}: rc {rc}, '{msg.strip()[:110]}'")
        open(os.path.join(case, "system", "couplingGrid"), "w").write(good)

        # (b) moving, serial
        args = ["--case", case, "--speed-kn", str(SPEED_KN), "--ramp", str(RAMP), "--end", str(END), "--max-co",
                "0.5", "--coupling-grid", str(T0), "--coupling-spacing", str(SPACING)]
        run_hull(args + ["--np", "1", "--coupling-write-fields"], env)
        run = json.load(open(os.path.join(case, "runInfo.json")))
        info = run["coupling_grid"]
        serial = check_series(case, T0, info["write_from"], "5 kn serial")
        last = serial[-1]
        tname = "%g" % END
        p0 = read_points(os.path.join(case, "constant", "polyMesh", "points"))[1]
        pT = read_points(os.path.join(case, tname, "polyMesh", "points"))[1]
        d_mesh = (pT - p0).mean(axis=0)
        d_snap = comment_value(last, "mesh displacement")
        testing.check(np.abs(d_snap - d_mesh).max() < DISPLACEMENT_TOL and np.ptp(pT - p0, axis=0).max() < 1e-6
                      and abs(d_mesh[0] - surge(END, V, RAMP)) < SURGE_TOL,
                      f"5 kn: the grid moves with the mesh: d = ({d_snap[0]:.6f} {d_snap[1]:g} {d_snap[2]:g}) m at "
                      f"{END:g} s, written mesh {d_mesh[0]:.6f} m, ramp surge {surge(END, V, RAMP):.6f} m")
        v = last["values"]
        P = node_positions(last, d_mesh)
        # the fields the writer interpolates, as it wrote them (--coupling-write-fields), checked
        # against OpenFOAM's own: alpha U, grad(p_rgh) (postProcess), alpha grad(p_rgh) in the cells
        sh(f"postProcess -func 'grad(p_rgh)' -time {tname}", case, "log.gradPrgh")
        cell = lambda f: read_internal_field(os.path.join(case, tname, f))
        alpha_c, U_c, G_c = cell("alpha.water"), cell("U"), cell("grad(p_rgh)")
        for name, mine_c, ref_c in (("couplingGridAlphaU", cell("couplingGridAlphaU"), alpha_c[:, None] * U_c),
                                    ("couplingGridGradPrgh", cell("couplingGridGradPrgh"), G_c),
                                    ("couplingGridAlphaGradPrgh", cell("couplingGridAlphaGradPrgh"),
                                     alpha_c[:, None] * G_c)):
            dev = np.abs(mine_c - ref_c).max() / np.abs(ref_c).max()
            testing.check(dev < 1e-9, f"5 kn, {END:g} s: the writer's {name} in the cells = OpenFOAM's "
                          f"(written to 12 digits): {dev:.1e} of its largest value")
        fields = ["U", "alpha.water", "couplingGridGradPrgh", "couplingGridAlphaU", "couplingGridAlphaGradPrgh"]
        ref = sample(case, tname, P.reshape(-1, 3), fields, "cellPoint", "moving")
        a_cp = ref["alpha.water"][:, 0]
        with np.errstate(invalid="ignore", divide="ignore"):
            wet = (a_cp >= WATER_MIN)[:, None]
            ref_u = np.where(wet, ref["couplingGridAlphaU"] / a_cp[:, None], ref["U"])
            ref_g = np.where(wet, ref["couplingGridAlphaGradPrgh"] / a_cp[:, None], ref["couplingGridGradPrgh"])
        ylayer = np.zeros(v.shape[:3], bool)
        ylayer[:, 0, :] = True
        ylayer = ylayer.reshape(-1)
        mine = np.isfinite(v[..., 0]).reshape(-1)
        theirs = np.isfinite(ref["U"][:, 0])
        both = mine & theirs
        log = open(os.path.join(case, "log.iceInterFoam")).read()
        m = re.search(r"(\d+) nodes that a badly decomposed cell claims", log)
        claimed = int(m.group(1)) if m else 0
        m = re.search(r"(\d+) of them 1e-06 m off", log)
        nudged = int(m.group(1)) if m else 0
        testing.check((mine & ~theirs).sum() <= nudged and (theirs & ~mine).sum() <= claimed,
                      f"5 kn: nodes found: {mine.sum()} in the snapshot, {theirs.sum()} by OpenFOAM's sampling, "
                      f"{both.sum()} by both (only the writer's {nudged} nudged and {claimed} set-aside nodes differ)")
        for name, cols, b, floor in (("U", slice(0, 3), ref_u, SETS_FLOOR["U"]),
                                     ("grad(p_rgh)", slice(3, 6), ref_g, SETS_FLOOR["g"])):
            a = v.reshape(-1, 7)[both, cols]
            b = b[both].copy()
            b[ylayer[both], 1] = 0.0          # the symmetry plane's layer: y-components 0 (as version 1)
            err = np.abs(a - b) / (SETS_REL * np.abs(b) + floor)
            testing.check(err.max() <= 1.0, f"5 kn, {END:g} s: snapshot {name} = OpenFOAM's cellPoint sampling at the "
                          f"moved nodes, water-weighted: max |diff| {np.abs(a - b).max():.2e} (max |v| "
                          f"{np.abs(b).max():.3g}), {err.max():.2f} of the float32 bound")
        # what the weighting keeps out: the air's velocity in plain cellPoint U at the water's nodes
        seg_wet = (v.reshape(-1, 7)[:, 6] >= 0.5) & both
        air_in = np.linalg.norm(ref["U"][seg_wet] - ref_u[seg_wet], axis=1)
        print(f"INFO 5 kn, {END:g} s: plain cellPoint U at the {seg_wet.sum()} water nodes (alpha >= 0.5) differs from "
              f"the water-weighted by up to {air_in.max():.2f} m/s ({100 * air_in.max() / V:.0f} % of V; "
              f"{(air_in > 0.01 * V).sum()} nodes by more than 1 % of V)")
        # alpha: cell values at the 8 points of each node's segment in the layers z = -2 .. 2 m
        z = flow_grid.node_coordinates(last)[2]
        ks = [k for k in range(len(z)) if abs(z[k]) <= 2 * SPACING + 1e-9]
        offs = ((np.arange(N_ALPHA) + 0.5) / N_ALPHA - 0.5) * SPACING
        Q = P[ks][..., None, :] + np.stack([np.full(N_ALPHA, NUDGE), np.full(N_ALPHA, NUDGE), offs], axis=-1)
        cells = sample(case, tname, Q.reshape(-1, 3), ["alpha.water"], "cell", "alpha")["alpha.water"][:, 0]
        cells = cells.reshape(Q.shape[:-1])
        n_found = np.isfinite(cells).sum(axis=-1)
        # a point in no cell (the hull) counts as water below z = 0 and air above
        mean = np.where(np.isfinite(cells), cells, Q[..., 2] < 0).sum(axis=-1) / N_ALPHA
        a = v[ks][..., 6]
        ok = np.isfinite(a) & (n_found > 0)
        err = np.abs(a[ok] - mean[ok])
        testing.check(err.max() <= SETS_FLOOR["alpha"] + SETS_REL and (np.isfinite(a) & (n_found == 0)).sum() == 0,
                      f"5 kn: snapshot alpha = the mean of OpenFOAM's cell alpha over each node's vertical segment "
                      f"({ok.sum()} nodes in z = {z[ks[0]]:g} .. {z[ks[-1]]:g} m, {(n_found < N_ALPHA)[ok].sum()} of "
                      f"them with part of the segment in the hull): max |diff| {err.max():.1e}")
        eta = flow_grid.column_surface(last)
        print(f"INFO 5 kn, {END:g} s: surface per column {np.nanmin(eta):+.3f} .. {np.nanmax(eta):+.3f} m")
        front = v[:, :, -1]
        wet = front[..., 6] >= 0.999
        fmax = np.nanmax(np.linalg.norm(front[..., :3], axis=-1)[wet])
        testing.check(fmax < FRONT_MAX, f"5 kn, {END:g} s: water on the front face ({flow_grid.node_coordinates(last)[0][-1]:g} m,"
                      f" 0.5 L ahead of the stem) nearly at rest: max |u| {fmax:.2e} m/s = {100 * fmax / V:.2f} % of V "
                      f"< {100 * FRONT_MAX / V:g} %")
        print(f"INFO serial: writer {info.get('writer_ms_per_snapshot')} ms per snapshot, "
              f"{info.get('writer_percent_of_step')} % of the fluid's step ({info.get('fluid_ms_per_step')} ms), "
              f"{info['nodes']} nodes")

        # (c) np 2
        run_hull(args + ["--np", "2", "--no-reconstruct"], env)
        info2 = json.load(open(os.path.join(case, "runInfo.json")))["coupling_grid"]
        par = check_series(case, T0, info2["write_from"], "5 kn np 2")
        n = min(len(par), len(serial))
        testing.check(len(par) == len(serial), f"serial vs np 2: {len(serial)} and {len(par)} snapshots")
        dt = max(abs(a["time"] - b["time"]) for a, b in zip(serial[:n], par[:n]))
        same_nan = all((np.isnan(a["values"]) == np.isnan(b["values"])).all() for a, b in zip(serial[:n], par[:n]))
        testing.check(dt < SERIAL_PARALLEL_TIME and same_nan, f"serial vs np 2: times within {dt:.1e} s, the same nodes "
                      f"found ({int(np.isfinite(serial[-1]['values'][..., 0]).sum())})")
        du = max(np.nanmax(np.abs(a["values"][..., :3] - b["values"][..., :3])) for a, b in zip(serial[:n], par[:n]))
        dg = max(np.nanmax(np.abs(a["values"][..., 3:6] - b["values"][..., 3:6])) for a, b in zip(serial[:n], par[:n]))
        da = max(np.nanmax(np.abs(a["values"][..., 6] - b["values"][..., 6])) for a, b in zip(serial[:n], par[:n]))
        testing.check(du < SERIAL_PARALLEL_U and dg < SERIAL_PARALLEL_G and da < SERIAL_PARALLEL_ALPHA,
                      f"serial vs np 2, all {n} snapshots: max |du| {du:.1e} m/s (< {SERIAL_PARALLEL_U:.1e}), "
                      f"|dg| {dg:.1e} Pa/m (< {SERIAL_PARALLEL_G:.2g}), |dalpha| {da:.1e} (< {SERIAL_PARALLEL_ALPHA:g})")
        print(f"INFO np 2: writer {info2.get('writer_ms_per_snapshot')} ms per snapshot, "
              f"{info2.get('writer_percent_of_step')} % of the fluid's step ({info2.get('fluid_ms_per_step')} ms)")
    finally:
        if keep:
            print("kept", work)
        else:
            shutil.rmtree(work, ignore_errors=True)
    testing.finish()


ROOT = None

if __name__ == "__main__":
    main()
