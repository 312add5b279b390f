"""Keep the calm waterline z = 0 a plane of cell faces after snappyHexMesh.

    scripts/pin_waterline.py --case DIR --stl constant/triSurface/hull.stl [--patch hull]

Why: snapping moves the hull's points along the surface normal; on a flared or raked
hull that lifts or lowers the points that were on z = 0, so cells next to the hull
straddle the waterline. Their cut-cell volume fractions (0 < alpha < 1) and inclined
faces break interFoam's discrete hydrostatic balance (the face buoyancy flux
-ghf snGrad(rho) |Sf| is no longer a discrete gradient that p_rgh can absorb) and drive
spurious currents of ~1 m/s at rest. If no cell straddles z = 0, alpha starts exactly
0 or 1, every water/air face lies in z = 0 (ghf = 0 there, hRef = 0) and U = 0, p_rgh = 0
is an exact discrete equilibrium.

How: the points that snapping did not move (all but the hull patch points, with
nSolveIter 0) still sit on the background's z levels. A cell's side (water or air) is
the sign of the mean z of those points (of all its points if it has none off z = 0).
A hull point used by a water cell must have z <= 0, by an air cell z >= 0; a point that
violates this (or is used by both) is put on the hull's waterline contour C(0): z = 0
and the nearest point of C(0) (points on the symmetry plane keep y = 0 and go to the
C(0) end on y = 0). The mesh is rewritten in place (points only; topology unchanged);
prints how many points were moved and how far, and the remaining straddling cells (0).
"""
import argparse
import json
import os

import numpy as np

from .. import materials, stl
from ..openfoam import read_boundary, read_faces, read_labels, read_points


def waterline_segments(tris):
    """Segments of the section of the surface by z = 0, shape (m, 2, 2) (x, y)."""
    segs = []
    for t in tris:
        z = t[:, 2]
        s = np.sign(z)
        if s.max() <= 0 or s.min() >= 0:
            if not (s.max() == 0 or s.min() == 0):
                continue
        pts = []
        for i in range(3):
            p, q = t[i], t[(i + 1) % 3]
            if p[2] == 0:
                pts.append(p[:2])
            if (p[2] < 0 < q[2]) or (q[2] < 0 < p[2]):
                w = p[2] / (p[2] - q[2])
                pts.append((p + w * (q - p))[:2])
        if len(pts) >= 2:
            segs.append((pts[0], pts[1]))
    return np.array(segs)


def nearest_on_segments(P, segs):
    """Nearest points (x, y) on the union of segments for each row of P (n, 2)."""
    a, b = segs[:, 0], segs[:, 1]
    ab = b - a
    L2 = np.maximum((ab ** 2).sum(1), 1e-300)
    out = np.empty_like(P)
    for i, p in enumerate(P):
        t = np.clip(((p - a) * ab).sum(1) / L2, 0, 1)
        q = a + t[:, None] * ab
        d = ((q - p) ** 2).sum(1)
        out[i] = q[np.argmin(d)]
    return out


def pin(case, stl_path, patch="hull", sym="midPlane", write=True, level_within=0.0):
    """Pins the case's mesh (module doc). A point within level_within [m] of z = 0 only drops
    onto z = 0, keeping its x and y: it is on the waterline to that tolerance, and a sideways
    move onto C(0) there (a snapping error of the point, not of its height) can turn a thin
    cell inside out (0.15 m at the transom inverted two faces of 0.5 m cells)."""
    pm = os.path.join(case, "constant", "polyMesh")
    head, X = read_points(os.path.join(pm, "points"))
    faces = read_faces(os.path.join(pm, "faces"))
    owner = read_labels(os.path.join(pm, "owner"))
    neigh = read_labels(os.path.join(pm, "neighbour"))
    bnd = read_boundary(os.path.join(pm, "boundary"))
    ncell = int(max(owner.max(), neigh.max() if len(neigh) else -1)) + 1   # the last cell may own no face
    s0, n0 = bnd[patch]
    hullpts = np.zeros(len(X), bool)
    for f in faces[s0:s0 + n0]:
        hullpts[f] = True
    sympts = np.zeros(len(X), bool)
    if sym in bnd:
        s1, n1 = bnd[sym]
        for f in faces[s1:s1 + n1]:
            sympts[f] = True
    cellpts = [set() for _ in range(ncell)]
    for i, f in enumerate(faces):
        cellpts[owner[i]].update(f)
        if i < len(neigh):
            cellpts[neigh[i]].update(f)
    tol = 1e-9 * (np.abs(X).max() + 1)
    side = np.zeros(ncell)
    for c, ps in enumerate(cellpts):
        ps = np.fromiter(ps, int)
        fixed = ps[~hullpts[ps]]
        zf = X[fixed, 2]
        zf = zf[np.abs(zf) > tol]
        side[c] = np.sign(zf.mean()) if len(zf) else np.sign(X[ps, 2].mean())
    need_le = np.zeros(len(X), bool)   # used by a water cell
    need_ge = np.zeros(len(X), bool)   # used by an air cell
    for c, ps in enumerate(cellpts):
        ps = np.fromiter(ps, int)
        if side[c] < 0:
            need_le[ps] = True
        elif side[c] > 0:
            need_ge[ps] = True
    z = X[:, 2]
    bad = hullpts & ((need_le & (z > tol)) | (need_ge & (z < -tol)) | (need_le & need_ge & (np.abs(z) > tol)))
    idx = np.nonzero(bad)[0]
    segs = waterline_segments(stl.read_stl(stl_path))
    Xn = X.copy()
    if len(idx):
        q = nearest_on_segments(X[idx, :2], segs)
        if sympts[idx].any():
            ends = np.concatenate([segs[:, 0], segs[:, 1]])
            ends = ends[np.abs(ends[:, 1]) < 1e-6 * (np.abs(ends).max() + 1)]
            for k in np.nonzero(sympts[idx])[0]:
                j = np.argmin(np.abs(ends[:, 0] - X[idx[k], 0]))
                q[k] = (ends[j, 0], 0.0)
        sideways = np.abs(X[idx, 2]) > level_within
        Xn[idx[sideways], :2] = q[sideways]
        Xn[idx, 2] = 0.0
    # hull points within round-off of z = 0 exactly onto it (their cut-cell fractions would be
    # 1e-7 off 0 or 1: a cell of 0.99999991 at the transom drove currents of 1e-4 m/s at rest)
    Xn[hullpts & (np.abs(Xn[:, 2]) <= tol), 2] = 0.0
    # check: cells straddling z = 0 afterwards
    strad = 0
    for ps in cellpts:
        zz = Xn[list(ps), 2]
        if zz.min() < -tol and zz.max() > tol:
            strad += 1
    disp = np.linalg.norm(Xn[idx] - X[idx], axis=1) if len(idx) else np.zeros(1)
    res = dict(points_moved=int(len(idx)), max_move=float(disp.max()), mean_move=float(disp.mean()),
               straddling_cells=strad, waterline_segments=int(len(segs)))
    if write:
        with open(os.path.join(pm, "points"), "w") as f:
            f.write(head)
            f.write(f"{len(Xn)}\n(\n")
            f.write("\n".join("(%.12g %.12g %.12g)" % tuple(p) for p in Xn))
            f.write("\n)\n\n// ************************************************************************* //\n")
    return res


def face_centres_areas(X, faces):
    """OpenFOAM's (v1912 primitiveMesh) face centres and area vectors: fan of triangles
    about the point average, centre = area-weighted triangle centroids."""
    C = np.empty((len(faces), 3))
    S = np.empty((len(faces), 3))
    for i, f in enumerate(faces):
        P = X[f]
        if len(f) == 3:
            C[i] = P.mean(0)
            S[i] = 0.5 * np.cross(P[1] - P[0], P[2] - P[0])
            continue
        fc = P.mean(0)
        Q = np.roll(P, -1, axis=0)
        n = np.cross(Q - P, fc - P)
        a = np.linalg.norm(n, axis=1)
        C[i] = (a[:, None] * (P + Q + fc)).sum(0) / (3 * a.sum())
        S[i] = 0.5 * n.sum(0)
    return C, S


def hydrostatic_force(case, patch="hull", rho_w=materials.DEFAULT["rho_water"], rho_a=1.225, g=materials.DEFAULT["gravity"]):
    """Pressure force (x, y, z) of calm-water hydrostatics p = -rho g z on the patch of the
    discrete mesh, evaluated as the forces function object does (face-centre p times Sf,
    rho of the owner cell: water if the cell lies below z = 0). Zero in x for the exact
    closed hull; on the snapped mesh it is a discretisation offset of the x-force that does
    not change under the rigid surge motion, so plot_resistance subtracts it."""
    pm = os.path.join(case, "constant", "polyMesh")
    _, X = read_points(os.path.join(pm, "points"))
    faces = read_faces(os.path.join(pm, "faces"))
    owner = read_labels(os.path.join(pm, "owner"))
    bnd = read_boundary(os.path.join(pm, "boundary"))
    s0, n0 = bnd[patch]
    cz = {}
    for i, f in enumerate(faces):
        c = owner[i]
        cz.setdefault(c, set()).update(f)
    hf = faces[s0:s0 + n0]
    C, S = face_centres_areas(X, hf)
    F = np.zeros(3)
    for k in range(n0):
        pts = np.fromiter(cz[owner[s0 + k]], int)
        rho = rho_w if X[pts, 2].mean() < 0 else rho_a
        F += -rho * g * C[k, 2] * S[k]
    return F


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--case", required=True)
    ap.add_argument("--stl", default=None, help="hull STL (default CASE/constant/triSurface/hull.stl)")
    ap.add_argument("--patch", default="hull")
    ap.add_argument("--dry-run", action="store_true")
    a = ap.parse_args(argv)
    stl_path = a.stl or os.path.join(a.case, "constant", "triSurface", "hull.stl")
    r = pin(os.path.abspath(a.case), stl_path, a.patch, write=not a.dry_run)
    print(json.dumps(r))
    return 0 if r["straddling_cells"] == 0 else 1
