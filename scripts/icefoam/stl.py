"""Triangle surfaces: STL input and output, and the checks that a surface is closed,
consistently oriented and outward. Triangles are numpy arrays of shape (n, 3, 3):
triangle, corner, xyz; corners counter-clockwise seen from outside (outward normal
by the right-hand rule)."""
import struct

import numpy as np


class MeshError(ValueError):
    """A triangle mesh that cannot be read or is not a closed, consistently oriented surface."""


# ---------------------------------------------------------------------------
# STL input / output
# ---------------------------------------------------------------------------

def write_stl(path, tris, name="hull"):
    """Writes an ASCII STL (coordinates with 10 significant digits)."""
    tris = np.asarray(tris, float)
    nrm = np.cross(tris[:, 1] - tris[:, 0], tris[:, 2] - tris[:, 0])
    nrm /= np.linalg.norm(nrm, axis=1)[:, None]
    fmt = ("  facet normal %.7e %.7e %.7e\n    outer loop\n      vertex %.10g %.10g %.10g\n"
           "      vertex %.10g %.10g %.10g\n      vertex %.10g %.10g %.10g\n    endloop\n  endfacet\n")
    data = np.concatenate([nrm, tris.reshape(-1, 9)], axis=1) + 0.0
    with open(path, "w") as f:
        f.write("solid %s\n" % name)
        f.write("".join(fmt % tuple(r) for r in data))
        f.write("endsolid %s\n" % name)


def read_stl(path):
    """Reads an ASCII or binary STL; returns triangles (n, 3, 3) in the file's corner order."""
    try:
        with open(path, "rb") as f:
            raw = f.read()
    except OSError as e:
        raise MeshError("cannot read STL %s: %s" % (path, e))
    is_ascii = raw[:5].lower() == b"solid" and b"facet" in raw[:1000]
    if len(raw) >= 84 and not is_ascii:
        n = struct.unpack("<I", raw[80:84])[0]
        if len(raw) >= 84 + 50 * n:
            rec = np.frombuffer(raw[84:84 + 50 * n], dtype=np.dtype([("n", "<f4", 3), ("v", "<f4", (3, 3)),
                                                                     ("a", "<u2")]))
            return rec["v"].astype(float)
    vals = []
    for line in raw.decode("ascii", errors="replace").splitlines():
        w = line.split()
        if w and w[0] == "vertex":
            vals.append((float(w[1]), float(w[2]), float(w[3])))
    if len(vals) % 3:
        raise MeshError("%s: %d vertex lines is not a multiple of 3" % (path, len(vals)))
    if not vals:
        raise MeshError("%s: no triangles found" % path)
    return np.array(vals, float).reshape(-1, 3, 3)


# ---------------------------------------------------------------------------
# Checks
# ---------------------------------------------------------------------------

def _weld(tris, tol=0.0):
    v = np.asarray(tris, float).reshape(-1, 3) + 0.0
    key = np.round(v / tol) if tol > 0 else v
    _, inv = np.unique(key, axis=0, return_inverse=True)
    return inv.reshape(-1, 3), int(inv.max()) + 1


def check_closed(tris, name="mesh", tol=0.0):
    """Checks that every edge is shared by exactly two triangles that traverse it in opposite
    directions (a closed, consistently oriented 2-manifold) and that no triangle is degenerate.
    Vertices are identified by exact coordinates (or within tol if tol > 0).
    Raises MeshError naming `name` and the counts; returns a dict of counts otherwise."""
    tris = np.asarray(tris, float)
    F, nv = _weld(tris, tol)
    collapsed = int(np.sum((F[:, 0] == F[:, 1]) | (F[:, 1] == F[:, 2]) | (F[:, 2] == F[:, 0])))
    e0 = np.concatenate([F[:, 0], F[:, 1], F[:, 2]])
    e1 = np.concatenate([F[:, 1], F[:, 2], F[:, 0]])
    lo, hi = np.minimum(e0, e1), np.maximum(e0, e1)
    key = lo.astype(np.int64) * nv + hi
    sign = np.where(e0 < e1, 1, -1)
    uk, inv, cnt = np.unique(key, return_inverse=True, return_counts=True)
    ssum = np.bincount(inv, weights=sign, minlength=len(uk))
    n_open = int(np.sum(cnt == 1))
    n_nonmanifold = int(np.sum(cnt > 2))
    n_misoriented = int(np.sum((cnt == 2) & (ssum != 0)))
    area2 = np.linalg.norm(np.cross(tris[:, 1] - tris[:, 0], tris[:, 2] - tris[:, 0]), axis=1)
    scale = np.max(np.ptp(tris.reshape(-1, 3), axis=0))
    n_zero = int(np.sum(area2 <= 1e-12 * scale ** 2))
    problems = []
    if n_open:
        problems.append("%d open edges (used by one triangle)" % n_open)
    if n_nonmanifold:
        problems.append("%d non-manifold edges (used by more than two triangles)" % n_nonmanifold)
    if n_misoriented:
        problems.append("%d edges whose two triangles are inconsistently oriented" % n_misoriented)
    if collapsed or n_zero:
        problems.append("%d degenerate triangles" % max(collapsed, n_zero))
    if problems:
        raise MeshError("%s: not a closed, consistently oriented surface: %s" % (name, "; ".join(problems)))
    ne = len(uk)
    return dict(triangles=len(F), vertices=nv, edges=ne, euler_characteristic=nv - ne + len(F))


def signed_volume(tris):
    """Enclosed volume by the divergence theorem; > 0 when the normals point outward."""
    t = np.asarray(tris, float)
    return float(np.einsum("ij,ij->", t[:, 0], np.cross(t[:, 1], t[:, 2])) / 6.0)


def check_outward(tris, name="mesh"):
    """Raises MeshError unless the signed volume is positive (outward normals); returns the volume."""
    vol = signed_volume(tris)
    if not vol > 0:
        raise MeshError("%s: signed volume %.6g m^3 <= 0: triangles are oriented inward" % (name, vol))
    return vol
