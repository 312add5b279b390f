"""The frozen-flow coupling grid from a converged steady double body (OpenFOAM side).

    scripts/sample_flow.py --case CFD --hull hull.stl --out flow_grid.dat [--spacing 1] [--box x0 x1 y1 z0]

The case is one of `scripts/mesh_hull.py --double-body` + `scripts/run_hull.py` (simpleFoam in the
ship frame, kinematic p), serial or reconstructed. On its latest time this runs, with OpenFOAM's
own tools (serially),
  1. `postProcess -func 'grad(p)'` (the case's gradSchemes, Gauss linear), written to the time;
  2. a `sets` function object (libsampling, system/flowGridSample) with one `array` set over the
     grid's nodes, interpolationScheme cellPoint, setFormat raw, fields U and grad(p);
and maps the points OpenFOAM found back to node indices; a node it did not find (inside the
hull, outside the mesh) gets NaN in all six columns. Converted to the file's quantities
(docs/reference/flow_grid.md): u = U_ship frame + (V, 0, 0) with V the case's speed
(system/caseParameters `speed`; runInfo.json's unrounded value where the two agree),
grad p in Pa/m = rho_w grad(p_kinematic). Left in the case: <time>/grad(p),
system/flowGridSample, postProcessing/flowGridSample/<time>/, log.sampleFlow.*.

Grid: y >= 0 only (the CFD domain is the half y >= 0; `mirror_y 1`); every node is looked up
Y_NUDGE = 1e-6 m toward +y, so that round-off in the node positions cannot put the y = 0 layer
outside the mesh (its symmetry plane); that layer gets uy = gy = 0 (the symmetry). The top node layer is at
z = TOP_Z = -0.01 m, just below the rigid lid z = 0 (a boundary of the mesh), so that every top
node is inside the water mesh, whatever the spacing. Default box (`default_box`), from the
hull STL itself: x from x_aft - 0.25 L to x_stem + 0.5 L, y from 0 to B/2 + 2 B, z from 2 m below the keel up
to the top layer, rounded out to whole spacings (so x = 0, the stem, is a node); L is the
length overall, x_stem and x_aft the ends of the hull below z = 0, B the breadth there.
The hull STL must be the one the case was meshed around (mesh_hull's copy in
constant/triSurface/hull.stl, same sha256): its sha256 goes into the file.
"""
import json
import math
import os
import shutil
import sys
import time

import numpy as np

from .. import flow_grid, hull, materials, openfoam, report, stl
from ..openfoam import foam_header, read_case_parameters, write_times

RHO_WATER = materials.DEFAULT["rho_water"]
TOP_Z = -0.01            # m: the top node layer, just below the rigid lid z = 0 (see the module doc)
Y_NUDGE = 1e-6           # m: nodes are looked up this far toward +y (the y = 0 layer inside the mesh)
BOX_AFT, BOX_AHEAD, BOX_SIDE, BOX_BELOW_KEEL = 0.25, 0.5, 2.0, 2.0   # [L], [L], [B] beyond B/2, [m]
FACE_SPEED_WARN = 0.02   # [V]: warn when |u| on an outer face exceeds this
FUNC = "flowGridSample"  # the sets function object (system/FUNC, postProcessing/FUNC/<time>/)
SET = "grid"


class SampleError(Exception):
    """A case, hull or box the sampler cannot use."""


class OpenFOAMError(SampleError):
    """An OpenFOAM step that failed (its log named)."""


def _sh(cmd, case, log):
    try:
        openfoam.run_logged(cmd, case, log)
    except openfoam.CommandError as e:
        raise OpenFOAMError(str(e))


def hull_extent(hull_stl):
    """The hull's length overall L (x extent of the STL) and the extent of its part below z = 0:
    x_aft, x_stem, the half breadth B/2 and the draught T."""
    if not os.path.isfile(hull_stl):
        raise SampleError(f"hull STL {hull_stl} not found")
    try:
        tris = stl.read_stl(hull_stl)
    except stl.MeshError as e:
        raise SampleError(str(e))
    wet = hull._clip_below(tris, 0.0)
    if not len(wet):
        raise SampleError(f"hull STL {hull_stl} has nothing below the waterline z = 0")
    return dict(L=float(np.ptp(tris[:, :, 0])), x_aft=float(wet[:, :, 0].min()), x_stem=float(wet[:, :, 0].max()),
                half_breadth=float(np.abs(wet[:, :, 1]).max()), draught=float(-wet[:, :, 2].min()))


def default_box(hull_stl, spacing):
    """(x0, x1, y1, z0) of the default grid: x_aft - 0.25 L .. x_stem + 0.5 L, y 0 .. B/2 + 2 B,
    z from 2 m below the keel to the top layer, rounded out to whole spacings."""
    h = hull_extent(hull_stl)
    B = 2 * h["half_breadth"]
    return (math.floor((h["x_aft"] - BOX_AFT * h["L"]) / spacing) * spacing,
            math.ceil((h["x_stem"] + BOX_AHEAD * h["L"]) / spacing) * spacing,
            math.ceil((0.5 * B + BOX_SIDE * B) / spacing) * spacing, -(h["draught"] + BOX_BELOW_KEEL))


def grid_layout(box, spacing, top=TOP_Z):
    """origin, counts (nx, ny, nz) of the grid over box = (x0, x1, y1, z0): nodes from x0 on until
    x1 is covered, from y = 0 until y1 is covered, from the top layer down until z0 is covered."""
    x0, x1, y1, z0 = (float(v) for v in box)
    if not spacing > 0:
        raise SampleError(f"spacing {spacing:g} m: needs > 0")
    if not (x1 > x0 and y1 > 0 and z0 < top):
        raise SampleError(f"box x0 x1 y1 z0 = {x0:g} {x1:g} {y1:g} {z0:g}: needs x1 > x0, y1 > 0 and "
                          f"z0 < {top:g} m (the top layer)")
    n = [int(math.ceil(d / spacing - 1e-9)) + 1 for d in (x1 - x0, y1, top - z0)]
    return (x0, 0.0, top - (n[2] - 1) * spacing), tuple(n)


def check_case(case):
    """(the latest time (name), the ship speed V) of a converged steady double-body case;
    SampleError otherwise."""
    if not os.path.isdir(case):
        raise SampleError(f"case {case} not found")
    if not os.path.isdir(os.path.join(case, "constant", "polyMesh")):
        raise SampleError(f"case {case} has no mesh (constant/polyMesh): make it with scripts/mesh_hull.py "
                          "--double-body and run scripts/run_hull.py")
    info_path = os.path.join(case, "meshInfo.json")
    if os.path.exists(info_path) and json.load(open(info_path)).get("model") != "doubleBody":
        raise SampleError(f"case {case} is not a double body (meshInfo.json model "
                          f"'{json.load(open(info_path)).get('model')}'): the frozen flow is the steady ship-frame "
                          "case of scripts/mesh_hull.py --double-body")
    times = [t for t in write_times(case) if float(t) > 0]
    if not times:
        procs = [d for d in os.listdir(case) if d.startswith("processor")]
        hint = (" (its times are in the processor folders: reconstructPar -latestTime first)"
                if any(float(t) > 0 for d in procs for t in write_times(os.path.join(case, d))) else
                ": run scripts/run_hull.py --case %s --speed-kn V first" % case)
        raise SampleError(f"case {case} is not a converged double body: no time folder > 0{hint}")
    latest = times[-1]
    for f in ("U", "p"):
        if not os.path.isfile(os.path.join(case, latest, f)):
            raise SampleError(f"case {case}, time {latest}: no field {f} (not a simpleFoam double-body case)")
    run_path = os.path.join(case, "runInfo.json")
    if os.path.exists(run_path):
        run = json.load(open(run_path))
        if run.get("mode") != "steady":
            raise SampleError(f"case {case} is not a steady double body (runInfo.json mode '{run.get('mode')}')")
        if run.get("stopped_by") == "iterations":
            raise SampleError(f"case {case} is not converged (run_hull stopped at its iteration limit, "
                              f"{run.get('steps')} iterations): run it further with scripts/run_hull.py --iterations")
    try:
        speed = read_case_parameters(case)["speed"]
    except (OSError, KeyError):
        raise SampleError(f"case {case}: no 'speed' in system/caseParameters (written by scripts/run_hull.py)")
    if os.path.exists(run_path) and abs(run.get("speed", 0.0) - speed) <= 1e-6 * speed:
        speed = run["speed"]      # the same speed, unrounded (caseParameters holds 8 digits)
    return latest, speed


def sets_dict(origin, spacing, counts, interpolation="cellPoint"):
    """The sets function object: an `array` set whose points are the grid's nodes. arraySet puts
    point i at csys origin + i span/(n + 1), i = 1..n: its origin is one spacing before the
    grid's and its span (n + 1) spacings."""
    o = np.array(origin, float) - spacing + np.array([0.0, Y_NUDGE, 0.0])
    span = [spacing * (n + 1) for n in counts]
    v = lambda a: "(%s)" % " ".join("%.12g" % c for c in a)
    return foam_header("dictionary", FUNC) + f"""// written by icefoam.hull_cfd.sample (scripts/sample_flow.py): the coupling grid's nodes
functions
{{
    {FUNC}
    {{
        type                sets;
        libs                (sampling);
        interpolationScheme {interpolation};
        setFormat           raw;
        writeControl        onEnd;
        fields              (U grad(p));
        sets
        (
            {SET}
            {{
                type            array;
                axis            xyz;
                origin          {v(o)};
                e1              (1 0 0);
                e3              (0 0 1);
                pointsDensity   ({counts[0]} {counts[1]} {counts[2]});
                spanBox         {v(span)};
            }}
        );
    }}
}}
"""


def read_set(path, origin, spacing, counts):
    """Rows x y z Ux Uy Uz gx gy gz of the raw set file, as an array (nz, ny, nx, 6) with NaN
    where OpenFOAM gave no point."""
    nx, ny, nz = counts
    out = np.full((nz, ny, nx, 6), np.nan)
    if os.path.getsize(path) == 0:
        return out
    d = np.loadtxt(path, ndmin=2)
    if d.shape[1] != 9:
        raise SampleError(f"{path}: {d.shape[1]} columns, expected 9 (x y z U grad(p))")
    f = (d[:, :3] - np.array(origin) - np.array([0.0, Y_NUDGE, 0.0])) / spacing
    idx = np.rint(f).astype(int)
    if np.abs(f - idx).max() > 1e-2 or (idx < 0).any() or (idx >= np.array(counts)).any():
        raise SampleError(f"{path}: a point off the grid's nodes (offset {np.abs(f - idx).max():.2g} spacings)")
    flat = (idx[:, 2] * ny + idx[:, 1]) * nx + idx[:, 0]
    if len(np.unique(flat)) != len(flat):
        raise SampleError(f"{path}: a node sampled twice")
    out.reshape(-1, 6)[flat] = d[:, 3:]
    return out


def sample_double_body(case, out_path, hull_stl, box=None, spacing=1.0, interpolation="cellPoint", quiet=False):
    """Samples the converged double body in case onto the grid over box = (x0, x1, y1, z0)
    (default_box when None) with the given node spacing [m] and writes the coupling grid file
    out_path (icefoam.flow_grid). Returns a dict: time, speed, origin, spacing, counts, nodes,
    found, face speeds (per face and the largest), wall seconds of each step."""
    case = os.path.abspath(case)
    t_start = time.time()
    latest, V = check_case(case)
    if not os.path.isfile(hull_stl):
        raise SampleError(f"hull STL {hull_stl} not found")
    sha = flow_grid.file_sha256(hull_stl)
    meshed = os.path.join(case, "constant", "triSurface", "hull.stl")    # mesh_hull's copy of its --stl
    if os.path.isfile(meshed) and flow_grid.file_sha256(meshed) != sha:
        raise SampleError(f"case {case} was meshed around another hull: its constant/triSurface/hull.stl differs "
                          f"from {hull_stl} (sha256 {flow_grid.file_sha256(meshed)[:12]}... vs {sha[:12]}...)")
    if not spacing > 0:
        raise SampleError(f"spacing {spacing:g} m: needs > 0")
    if not os.path.isdir(os.path.dirname(os.path.abspath(out_path))):
        raise SampleError(f"cannot write {out_path}: folder {os.path.dirname(os.path.abspath(out_path))} not found")
    if box is None:
        box = default_box(hull_stl, spacing)
    origin, counts = grid_layout(box, spacing)
    wall = {}

    t0 = time.time()
    _sh(f"postProcess -func 'grad(p)' -time {latest}", case, "log.sampleFlow.grad")
    wall["grad"] = time.time() - t0
    if not os.path.isfile(os.path.join(case, latest, "grad(p)")):
        raise OpenFOAMError(f"postProcess -func 'grad(p)' wrote no {case}/{latest}/grad(p), see {case}/log.sampleFlow.grad")

    t0 = time.time()
    with open(os.path.join(case, "system", FUNC), "w") as f:
        f.write(sets_dict(origin, spacing, counts, interpolation))
    out_dir = os.path.join(case, "postProcessing", FUNC)
    shutil.rmtree(out_dir, ignore_errors=True)
    _sh(f"postProcess -dict system/{FUNC} -time {latest} -fields '(U grad(p))'", case, "log.sampleFlow.sets")
    wall["sets"] = time.time() - t0
    found = [os.path.join(out_dir, latest, n) for n in (os.listdir(os.path.join(out_dir, latest))
                                                         if os.path.isdir(os.path.join(out_dir, latest)) else [])]
    if len(found) != 1:
        raise OpenFOAMError(f"expected one set file in {out_dir}/{latest}, found {len(found)} (the mesh has no node "
                          f"of the grid?), see {case}/log.sampleFlow.sets")

    t0 = time.time()
    raw = read_set(found[0], origin, spacing, counts)
    values = np.empty_like(raw)
    values[..., :3] = raw[..., :3] + np.array([V, 0.0, 0.0])
    values[..., 3:] = RHO_WATER * raw[..., 3:]
    values[:, 0, :, 1] = np.where(np.isfinite(values[:, 0, :, 1]), 0.0, np.nan)   # symmetry plane: uy = gy = 0
    values[:, 0, :, 4] = np.where(np.isfinite(values[:, 0, :, 4]), 0.0, np.nan)
    nodes = int(np.prod(counts))
    n_found = int(np.isfinite(values[..., 0]).sum())
    run_path = os.path.join(case, "runInfo.json")
    run = json.load(open(run_path)) if os.path.exists(run_path) else {}
    comment = "\n".join([
        "made by icefoam.hull_cfd.sample (scripts/sample_flow.py) at commit %s" % report.commit(),
        "case %s, OpenFOAM time %s (simpleFoam iteration; %s)" % (
            case, latest, "stopped by " + run["stopped_by"] if "stopped_by" in run else "no runInfo.json"),
        "hull %s" % os.path.abspath(hull_stl),
        "OpenFOAM sets: array set, interpolationScheme %s, U and grad(p) (Gauss linear); u = U + (V, 0, 0), "
        "g = %g grad(p)" % (interpolation, RHO_WATER),
        "top layer z = %g m (below the rigid lid z = 0); %d of %d nodes in the water" % (TOP_Z, n_found, nodes)])
    flow_grid.write(out_path, origin, [spacing] * 3, values, V, sha, mirror_y=True,
                    surface=0.0, comment=comment)
    wall["write"] = time.time() - t0
    wall["total"] = time.time() - t_start

    grid = dict(values=values, mirror_y=True)
    faces = flow_grid.face_speeds(grid)
    largest = flow_grid.face_speed(grid)
    worst = max((k for k in faces if k in flow_grid.ENTRY_FACES), key=faces.get)
    info = dict(case=case, time=latest, speed=V, origin=list(origin), spacing=spacing, counts=list(counts),
                nodes=nodes, found=n_found, face_speed=largest, face_speeds=faces, wall_s=wall, out=out_path)
    if not quiet:
        print("sample_flow: %s: %d x %d x %d nodes (spacing %g m) from x = %g, y = 0, z = %g m, %d in the water; "
              "case %s, time %s, V = %.6g m/s; %.1f s (grad %.1f s, sets %.1f s)" % (
                  out_path, counts[0], counts[1], counts[2], spacing, origin[0], origin[2], n_found, case, latest,
                  V, wall["total"], wall["grad"], wall["sets"]))
        print("sample_flow: largest |u| on the outer faces %.4g m/s = %.2f %% of V (%s)" % (
            largest, 100 * largest / V, ", ".join("%s %.2f %%" % (k, 100 * v / V) for k, v in faces.items())))
    if largest > FACE_SPEED_WARN * V:
        print("sample_flow: warning: |u| = %.2f %% of V on the %s face of %s (> %g %%): the grid does not hold "
              "the whole disturbance; a larger --box keeps more of it" % (
                  100 * largest / V, worst, out_path, 100 * FACE_SPEED_WARN), file=sys.stderr)
    return info
