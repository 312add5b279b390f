"""Mesh a half domain (y >= 0) around a hull STL for the hullCalmWater (or hullDoubleBody) case.

    scripts/mesh_hull.py --stl hull.stl --cell-size 4 --case run/h4
    scripts/mesh_hull.py --stl hull.stl --cell-size 4 --case run/h4db --double-body

Writes a complete OpenFOAM case: the template cases/common/CFD/hullCalmWater
(0.orig, constant, system), the hull in constant/triSurface/hull.stl, and the
mesh (blockMesh + surfaceFeatureExtract + snappyHexMesh) in constant/polyMesh.
--double-body: the same mesh's water cells only (topoSet + subsetMesh), the calm
waterline z = 0 a symmetryPlane (patch waterplane), template hullDoubleBody: the
steady ship-frame case of scripts/run_hull.py.

Coordinates: x forward, y to port, z up, z = 0 the calm waterline; the STL may be
a full hull (it is cut at the symmetry plane y = 0) or a half hull with y >= 0.

Cell sizes (h = --cell-size, the "basic size"):
  background 8h (blockMesh, z = 0 on a cell face), level 1 (4h) in a free-surface
  band over the whole domain, level 2 (2h) in a Kelvin-wake box and around the hull,
  level 3 (h) on the hull surface and in a free-surface box around the hull. Near z = 0
  every cell is --surface-aspect (default 4) times flatter than wide: before snappyHexMesh,
  refineMesh halves the background cells within 8h of z = 0 in z, then those within 4h
  (aspect 4), and so on; snappy's refinement keeps the aspect.
Domain (L = hull length from the STL): --upstream L ahead of the bow, --downstream
2L behind the stern, --side 1.5L, --depth 1L below z = 0, top = deck + 0.1L;
see docs/reference/hull_cfd.md for the physics behind these defaults.

Errors (exit 2): STL missing/unreadable, STL not closed (open or non-manifold
edges, also from surfaceCheck), hull that does not cross the waterline or the
symmetry plane, a hull that does not fit in the requested domain, or --double-body with
--no-pin.
"""
import argparse
import json
import math
import os
import re
import shutil
import sys
import time

from .. import openfoam, paths, stl
from ..openfoam import foam_header
from ..stl import MeshError
from . import waterline

NLEV = 3            # refinement levels between background (2^NLEV h) and h
SURFACE_ASPECT = 4  # free-surface cells h x h x h/4: with cubes the transient grows a current ahead of the bow
                    # (docs/validation/steady_vs_transient.md, "One factor at a time")
MAX_BOUNDARY_SKEWNESS = 20   # snappyHexMesh's maxBoundarySkewness (caseDicts/meshQualityDict)
LEVEL_WITHIN = 0.01  # pin_waterline drops points this close to z = 0 [free-surface cell heights] straight down


def wetted_area(tris, full):
    """Area of the STL below z = 0 (triangles clipped at z = 0), of the half y >= 0."""
    def area(p):
        ax, ay, az = (p[1][i] - p[0][i] for i in range(3))
        bx, by, bz = (p[2][i] - p[0][i] for i in range(3))
        return 0.5 * math.sqrt((ay * bz - az * by) ** 2 + (az * bx - ax * bz) ** 2 + (ax * by - ay * bx) ** 2)

    def clip(poly, k, sign):   # keep sign*coord_k <= 0
        out = []
        for i in range(len(poly)):
            p, q = poly[i], poly[(i + 1) % len(poly)]
            dp, dq = sign * p[k], sign * q[k]
            if dp <= 0:
                out.append(p)
            if (dp < 0 < dq) or (dq < 0 < dp):
                s = dp / (dp - dq)
                out.append(tuple(p[j] + s * (q[j] - p[j]) for j in range(3)))
        return out

    s = 0.0
    for t in tris:
        poly = clip(list(t), 2, 1.0)            # z <= 0
        if full:
            poly = clip(poly, 1, -1.0)          # y >= 0
        for i in range(1, len(poly) - 1):
            s += area((poly[0], poly[i], poly[i + 1]))
    return s


def fmt(v):
    return "(%s)" % " ".join("%.6g" % c for c in v)


def block_mesh_dict(dom, H0, nz_bottom, nz_top):
    x0, x1, y1, z0, z1 = dom["xmin"], dom["xmax"], dom["ymax"], dom["zmin"], dom["zmax"]
    nx = int(round((x1 - x0) / H0))
    ny = int(round(y1 / H0))
    v = []
    for z in (z0, 0.0, z1):
        v += [(x0, 0, z), (x1, 0, z), (x1, y1, z), (x0, y1, z)]
    return foam_header("dictionary", "blockMeshDict") + f"""scale 1;
vertices
(
{chr(10).join('    ' + fmt(p) for p in v)}
);
// two blocks in z so that z = 0 (calm waterline) is a cell face: a flat free
// surface then starts sharp (alpha exactly 0 or 1 in every cell)
blocks
(
    hex (0 1 2 3 4 5 6 7) ({nx} {ny} {nz_bottom}) simpleGrading (1 1 1)
    hex (4 5 6 7 8 9 10 11) ({nx} {ny} {nz_top}) simpleGrading (1 1 1)
);
boundary
(
    front  {{ type patch; faces ((1 2 6 5)); }}     // water part (z < 0)
    frontAir {{ type patch; faces ((5 6 10 9)); }}  // air part (z > 0)
    rear   {{ type patch; faces ((0 4 7 3) (4 8 11 7)); }}
    side   {{ type patch; faces ((3 7 6 2) (7 11 10 6)); }}
    midPlane {{ type symmetry; faces ((0 1 5 4) (4 5 9 8)); }}
    bottom {{ type patch; faces ((0 3 2 1)); }}
    top    {{ type patch; faces ((8 9 10 11)); }}
);
"""


def surface_band_dict(dom, band):
    """topoSet: the cellSet surfaceBand of the cells whose centres lie within band of z = 0."""
    lo = (dom["xmin"] - 1, -1, -band)
    hi = (dom["xmax"] + 1, dom["ymax"] + 1, band)
    return foam_header("dictionary", "topoSetDict") + f"""actions
(
    {{ name surfaceBand; type cellSet; action new; source boxToCell; sourceInfo {{ box {fmt(lo)} {fmt(hi)}; }} }}
);
"""


# refineMesh: split the cells of surfaceBand in z only (hexes of the background: no hanging nodes)
REFINE_Z = foam_header("dictionary", "refineMeshDict") + """set             surfaceBand;
coordinateSystem global;
globalCoeffs
{
    tan1 (1 0 0);
    tan2 (0 1 0);
}
directions      (normal);
useHexTopology  yes;
geometricCut    no;
writeMesh       no;
"""


def snappy_dict(boxes, loc, h):
    geo = "\n".join(
        f"    {name}\n    {{\n        type searchableBox;\n        min {fmt(b[0])};\n        max {fmt(b[1])};\n    }}"
        for name, (b, lev) in boxes.items())
    regions = "\n".join(
        f"        {name} {{ mode inside; levels ((1e15 {lev})); }}" for name, (b, lev) in boxes.items())
    return foam_header("dictionary", "snappyHexMeshDict") + f"""castellatedMesh true;
snap            true;
addLayers       false;   // wall functions: first cell centre at y+ >> 30 on these meshes

geometry
{{
    hull.stl
    {{
        type triSurfaceMesh;
        name hull;
    }}
{geo}
}}

castellatedMeshControls
{{
    maxLocalCells   2000000;
    maxGlobalCells  4000000;
    minRefinementCells 0;
    maxLoadUnbalance 0.10;
    nCellsBetweenLevels 2;
    features
    (
        {{ file "hull.eMesh"; level {NLEV}; }}   // stem, stern, deck edges
    );
    refinementSurfaces
    {{
        hull
        {{
            level ({NLEV} {NLEV});
            patchInfo {{ type wall; }}
        }}
    }}
    resolveFeatureAngle 30;
    refinementRegions
    {{
{regions}
    }}
    locationInMesh {fmt(loc)};
    allowFreeStandingZoneFaces true;
}}

snapControls
{{
    nSmoothPatch    3;
    tolerance       2.0;
    nSolveIter      0;      // no smoothing of the displacement into the volume: keeps z = 0 flat away from the hull
    nRelaxIter      5;
    nFeatureSnapIter 10;
    implicitFeatureSnap false;
    explicitFeatureSnap true;
    multiRegionFeatureSnap false;
}}

addLayersControls
{{
    relativeSizes true;
    layers {{ }}
    expansionRatio 1.2;
    finalLayerThickness 0.5;
    minThickness 0.1;
    nGrow 0;
    featureAngle 60;
    nRelaxIter 3;
    nSmoothSurfaceNormals 1;
    nSmoothNormals 3;
    nSmoothThickness 10;
    maxFaceThicknessRatio 0.5;
    maxThicknessToMedialRatio 0.3;
    minMedialAxisAngle 90;
    nBufferCellsNoExtrude 0;
    nLayerIter 50;
}}

meshQualityControls
{{
    #includeEtc "caseDicts/meshQualityDict"
    nSmoothScale 4;
    errorReduction 0.75;
}}

mergeTolerance 1e-6;
"""


def feature_dict():
    return foam_header("dictionary", "surfaceFeatureExtractDict") + """hull.stl
{
    extractionMethod extractFromSurface;
    includedAngle   150;    // edges sharper than 30 deg: stem, stern/transom, deck edge
    subsetFeatures { nonManifoldEdges no; openEdges yes; }
    writeObj        no;
}
"""


def run(cmd, case, log):
    try:
        return openfoam.run_logged(cmd, case, "log." + log)
    except openfoam.CommandError as e:
        raise MeshError(str(e))


def check_mesh_ok(case, log):
    """checkMesh's verdict, with snappyHexMesh's own bound for boundary faces: a mesh whose only
    failed check is skewness on boundary faces (the hull's snapped faces) up to
    MAX_BOUNDARY_SKEWNESS passes (checkMesh applies its internal bound 4 to them too)."""
    if "Mesh OK." in log:
        return True
    failed = re.findall(r"^\s*\*\*\*(.*)$", log, re.M)
    m = re.match(r"Max skewness = ([0-9.eE+-]+)", failed[0].strip()) if len(failed) == 1 else None
    if not m or float(m.group(1)) > MAX_BOUNDARY_SKEWNESS:
        return False
    pm = os.path.join(case, "constant", "polyMesh")
    n_internal = int(re.search(r"nInternalFaces:\s*(\d+)", open(os.path.join(pm, "owner")).read()).group(1))
    skew = open(os.path.join(pm, "sets", "skewFaces")).read()
    faces = re.search(r"^\d+\s*\(([\d\s]*)\)", skew[skew.index("* //"):].split("\n", 1)[1].strip(), re.M)
    return bool(faces) and all(int(f) >= n_internal for f in faces.group(1).split())


def make_waterplane_symmetry(boundary_file):
    """subsetMesh puts the exposed z = 0 faces into an empty-type patch 'waterplane' and
    keeps the air patches with no faces: make waterplane a symmetryPlane and drop the
    patches without faces. Returns the number of waterplane faces."""
    head, _count, body = re.match(r"(.*?\n)(\d+)\s*\n\((.*)", open(boundary_file).read(), re.S).groups()
    patches = re.findall(r"(\w+)\s*\{([^}]*)\}", body)
    kept = []
    for name, entries in patches:
        n = int(re.search(r"nFaces\s+(\d+);", entries).group(1))
        if name == "waterplane":
            entries = re.sub(r"type\s+\w+;", "type            symmetryPlane;", entries)
            entries = re.sub(r"inGroups\s+[^;]*;", "inGroups        1(symmetryPlane);", entries)
            n_water = n
        if n > 0:
            kept.append(f"    {name}\n    {{{entries}}}\n")
    if not any(name == "waterplane" for name, _ in patches) or n_water == 0:
        raise MeshError(f"{boundary_file}: subsetMesh made no waterplane faces (is z = 0 inside the domain?)")
    with open(boundary_file, "w") as f:
        f.write(f"{head}{len(kept)}\n(\n" + "".join(kept) + ")\n")
    return n_water


def main(argv=None):
    """The command line of scripts/mesh_hull.py; exit status 2 with a message for bad input."""
    try:
        return _mesh(argv)
    except MeshError as e:
        print(f"mesh_hull: error: {e}", file=sys.stderr)
        return 2


def _mesh(argv):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--stl", required=True, help="closed hull STL (ASCII or binary)")
    ap.add_argument("--case", required=True, help="case directory to write (created; must not exist unless --force)")
    ap.add_argument("--cell-size", type=float, required=True,
                    help="basic size h [m]: cells on the hull and at the free surface near it (background 8h)")
    ap.add_argument("--upstream", type=float, default=1.0, help="domain ahead of the bow [L] (default 1)")
    ap.add_argument("--downstream", type=float, default=2.0, help="domain behind the stern [L] (default 2)")
    ap.add_argument("--side", type=float, default=1.5, help="domain width from y = 0 [L] (default 1.5)")
    ap.add_argument("--depth", type=float, default=1.0, help="water depth below z = 0 [L] (default 1)")
    ap.add_argument("--top", type=float, default=None, help="domain top z [m] (default deck + 0.1 L)")
    ap.add_argument("--double-body", action="store_true",
                    help="water part only, z = 0 a symmetryPlane: the steady ship-frame case (template hullDoubleBody)")
    ap.add_argument("--template", default=None,
                    help="case template (default cases/common/CFD/hullCalmWater, or hullDoubleBody with --double-body)")
    ap.add_argument("--surface-aspect", type=int, default=SURFACE_ASPECT, metavar="A",
                    help=f"cells near z = 0 A times flatter than wide (a power of 2; default {SURFACE_ASPECT}; 1 = "
                         "cubes): refineMesh halves the background in z near z = 0 log2(A) times before "
                         "snappyHexMesh, as OpenFOAM's DTCHull tutorial does (see above)")
    ap.add_argument("--force", action="store_true", help="overwrite an existing case directory")
    ap.add_argument("--no-pin", action="store_true",
                    help="keep snappyHexMesh's snapped points (cells may straddle z = 0: spurious currents)")
    ap.add_argument("--check-only", action="store_true", help="check the STL and the domain, write nothing")
    a = ap.parse_args(argv)

    if not (a.cell_size > 0):
        raise MeshError("--cell-size must be > 0")
    passes = int(round(math.log2(a.surface_aspect))) if a.surface_aspect >= 1 else -1
    if passes < 0 or 2 ** passes != a.surface_aspect:
        raise MeshError(f"--surface-aspect {a.surface_aspect}: must be a power of 2 (1, 2, 4, 8, ...)")
    if a.double_body and a.no_pin:
        raise MeshError("--double-body needs the pinned waterline (no cell may straddle z = 0, where the mesh "
                        "is cut): leave out --no-pin")
    triangles = stl.read_stl(a.stl)
    tris = triangles.tolist()
    lo = [min(p[i] for t in tris for p in t) for i in range(3)]
    hi = [max(p[i] for t in tris for p in t) for i in range(3)]
    diag = math.dist(lo, hi)
    try:
        stl.check_closed(triangles, f"hull STL {a.stl}", tol=1e-6 * diag)
        vol = stl.check_outward(triangles, f"hull STL {a.stl}")
    except MeshError as e:
        raise MeshError(f"{e} (a hull must be closed: every edge shared by exactly two triangles, "
                        "normals outward)")
    L = hi[0] - lo[0]
    if lo[2] >= 0 or hi[2] <= 0:
        raise MeshError(f"hull z range [{lo[2]:g}, {hi[2]:g}] does not cross the waterline z = 0")
    full = lo[1] < -1e-6 * diag
    if lo[1] > 1e-6 * diag or hi[1] <= 0:
        raise MeshError(f"hull y range [{lo[1]:g}, {hi[1]:g}] does not reach the symmetry plane y = 0")
    h = a.cell_size
    H0 = h * 2 ** NLEV

    def down(v):
        return math.floor(v / H0 - 1e-9) * H0

    def up(v):
        return math.ceil(v / H0 + 1e-9) * H0

    zt = a.top if a.top is not None else max(hi[2], 0.0) + 0.1 * L
    dom = dict(xmin=down(lo[0] - a.downstream * L), xmax=up(hi[0] + a.upstream * L),
               ymax=up(a.side * L), zmin=down(-a.depth * L), zmax=(up(zt) if a.top is None else zt))
    # the hull must lie inside the domain, with at least one background cell around it
    # (the y = 0 cut is the symmetry plane; the deck may not be cut by the top)
    gaps = dict(front=dom["xmax"] - hi[0], rear=lo[0] - dom["xmin"], side=dom["ymax"] - hi[1],
                bottom=lo[2] - dom["zmin"], top=dom["zmax"] - hi[2])
    need = dict(front=H0, rear=H0, side=H0, bottom=H0, top=(2 * h if a.top is None else -1e30))
    bad = {k: v for k, v in gaps.items() if v < need[k]}
    if bad:
        raise MeshError("hull does not fit in the domain (clearance < one background cell "
                        f"{H0:g} m, 2h = {2 * h:g} m above the deck): " + ", ".join(f"{k} {v:g} m" for k, v in bad.items())
                        + f"; hull bbox {lo} .. {hi}, domain {dom}")
    if H0 > 0.5 * L or h > 0.5 * (hi[1] if not full else 0.5 * (hi[1] - lo[1])):
        raise MeshError(f"--cell-size {h:g} m is too coarse for a hull of length {L:g} m "
                        "(need h <= half the half-breadth)")

    # refinement boxes (name: ((min, max), level))
    xs, xb, yb = lo[0], hi[0], hi[1]
    boxes = {
        # free-surface band over the whole domain: 4h cells, +-4h
        "fsFar": (((dom["xmin"] - 1, -1, -4 * h), (dom["xmax"] + 1, dom["ymax"] + 1, 4 * h)), 1),
        # Kelvin wake (half-angle 19.5 deg from the bow; box to 1 L behind the stern) and
        # the displacement flow around the hull: 2h cells
        "wake": (((xs - 1.0 * L, -1, -4 * h), (xb + 0.25 * L, yb + math.tan(math.radians(19.47)) * 2.0 * L, 4 * h)), 2),
        "nearHull": (((xs - 0.1 * L, -1, lo[2] - max(4 * h, 0.5 * yb)),
                      (xb + 0.1 * L, yb + max(4 * h, 0.5 * yb), hi[2] + 2 * h)), 2),
        # free surface close to the hull: h cells, +-2h
        "fsNear": (((xs - 0.25 * L, -1, -2 * h), (xb + 0.1 * L, yb + 0.15 * L, 2 * h)), 3),
    }
    # a point in the fluid, off cell faces: ahead of the bow, below the surface
    loc = (xb + 0.5 * a.upstream * L + 0.37 * H0, 0.5 * dom["ymax"] + 0.31 * H0, 0.5 * dom["zmin"] + 0.29 * H0)

    info = dict(stl=os.path.abspath(a.stl), cell_size=h, background=H0, levels=NLEV, surface_aspect=a.surface_aspect,
                hull_length=L, hull_bbox=[lo, hi], hull_volume_stl=vol, full_hull=full,
                wetted_area_half=wetted_area(tris, full), domain=dom)
    info["wetted_area_full"] = 2 * info["wetted_area_half"]
    # waterline length: x extent of the hull's section by z = 0 (the ITTC-57 length)
    xw = []
    for t in tris:
        for i in range(3):
            p, q = t[i], t[(i + 1) % 3]
            if (p[2] <= 0 <= q[2] or q[2] <= 0 <= p[2]) and p[2] != q[2]:
                xw.append(p[0] + (q[0] - p[0]) * (0 - p[2]) / (q[2] - p[2]))
    info["waterline_length"] = max(xw) - min(xw)
    if a.check_only:
        print(json.dumps(info, indent=1))
        return 0

    case = os.path.abspath(a.case)
    if os.path.exists(case):
        if not a.force:
            raise MeshError(f"{case} exists (use --force)")
        shutil.rmtree(case)
    shutil.copytree(a.template or os.path.join(paths.COMMON_CFD, "hullDoubleBody" if a.double_body else "hullCalmWater"), case)
    os.makedirs(os.path.join(case, "constant", "triSurface"), exist_ok=True)
    shutil.copy(a.stl, os.path.join(case, "constant", "triSurface", "hull.stl"))
    sysd = os.path.join(case, "system")
    nzb = int(round(-dom["zmin"] / H0))
    nzt = max(1, int(round(dom["zmax"] / H0)))
    with open(os.path.join(sysd, "blockMeshDict"), "w") as f:
        f.write(block_mesh_dict(dom, H0, nzb, nzt))
    with open(os.path.join(sysd, "snappyHexMeshDict"), "w") as f:
        f.write(snappy_dict(boxes, loc, h))
    with open(os.path.join(sysd, "surfaceFeatureExtractDict"), "w") as f:
        f.write(feature_dict())

    # surfaceCheck as a second opinion on closedness
    run("surfaceCheck constant/triSurface/hull.stl", case, "surfaceCheck")
    with open(os.path.join(case, "log.surfaceCheck")) as f:
        sc = f.read()
    if "Surface is closed" not in sc:
        raise MeshError(f"surfaceCheck says {a.stl} is not closed (see {case}/log.surfaceCheck)")
    t = {}
    t["surfaceFeatureExtract"] = run("surfaceFeatureExtract", case, "surfaceFeatureExtract")
    t["blockMesh"] = run("blockMesh", case, "blockMesh")
    for k in range(passes):
        # halve the cells within H0 / 2^k of z = 0 in z (pass k = 0, 1, ...): a graded band whose
        # cells next to z = 0 are H0 x H0 x H0 / A; z = 0 stays a cell face
        with open(os.path.join(sysd, "topoSetDict.surface"), "w") as f:
            f.write(surface_band_dict(dom, H0 / 2 ** k))
        with open(os.path.join(sysd, "refineMeshDict"), "w") as f:
            f.write(REFINE_Z)
        t[f"refineMesh{k}"] = (run("topoSet -dict system/topoSetDict.surface", case, f"topoSet.surface{k}")
                               + run("refineMesh -dict system/refineMeshDict -overwrite", case, f"refineMesh{k}"))
    t["snappyHexMesh"] = run("snappyHexMesh -overwrite", case, "snappyHexMesh")
    # snapping lifts/lowers hull points that were on z = 0 (flare, raked stem): put them back
    # on the waterline contour so that no cell straddles z = 0 (see scripts/pin_waterline.py)
    if not a.no_pin:
        t0 = time.time()
        pin = waterline.pin(case, os.path.join(case, "constant", "triSurface", "hull.stl"),
                            level_within=LEVEL_WITHIN * h / a.surface_aspect)
        t["pin_waterline"] = time.time() - t0
        info["pin_waterline"] = pin
        if pin["straddling_cells"]:
            raise MeshError(f"pin_waterline left {pin['straddling_cells']} cells straddling z = 0 in {case}")
    if a.double_body:
        # pinning left no cell straddling z = 0, so the cut is exactly the z = 0 faces
        t["subsetMesh"] = run("topoSet", case, "topoSet") + run("subsetMesh water -patch waterplane -overwrite",
                                                                case, "subsetMesh")
        info["waterplane_faces"] = make_waterplane_symmetry(os.path.join(case, "constant", "polyMesh", "boundary"))
        info["model"] = "doubleBody"
        info["hydrostatic_force_half"] = [0.0, 0.0, 0.0]    # the kinematic p has no hydrostatic part
    else:
        # x-force of calm-water hydrostatics on the discrete hull (one-point face quadrature on
        # warped faces; exactly 0 for the closed hull): plot_resistance subtracts it
        F = waterline.hydrostatic_force(case)
        info["hydrostatic_force_half"] = [float(v) for v in F]
    t["checkMesh"] = run("checkMesh -constant", case, "checkMesh")
    with open(os.path.join(case, "log.checkMesh")) as f:
        cm = f.read()
    m = re.search(r"cells:\s+(\d+)", cm)
    info["cells"] = int(m.group(1)) if m else None
    info["checkMesh_ok"] = check_mesh_ok(case, cm)
    m = re.search(r"hull\s+(\d+)\s+(\d+)\s+ok", cm)
    info["hull_faces"] = int(m.group(1)) if m else None
    info["mesh_wall_s"] = t
    with open(os.path.join(case, "meshInfo.json"), "w") as f:
        json.dump(info, f, indent=1)
    print(f"mesh_hull: {case}: {info['cells']} cells{' (double body)' if a.double_body else ''}, h = {h:g} m, background {H0:g} m, "
          f"checkMesh {'OK' if info['checkMesh_ok'] else 'FAILED (see log.checkMesh)'}, "
          f"{sum(t.values()):.0f} s")
    return 0
