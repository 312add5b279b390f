"""Parametric icebreaker hull (Ni et al. 2020, Table 1) as a closed triangulated
surface (STL input/output and the closedness checks: icefoam.stl) and measurement of the
main dimensions and the three bow angles back from the triangles alone.

/usr/bin/python3 + numpy only.  Coordinates (metres): x forward (bow at the
largest x), y to port, z up; z = 0 is the design waterline (keel at z = -T);
the stem meets the waterline at x = 0, the ship lies at x < 0 (the raked stem
above the waterline reaches x > 0).  See docs/reference/hull.md for the geometry and the
angle definitions.

Triangles are numpy arrays of shape (n, 3, 3): triangle, corner, xyz; corners
ordered counter-clockwise seen from outside (outward normal by the right-hand
rule).
"""

import math

import numpy as np

from .stl import MeshError, signed_volume

__all__ = [
    "HullParams", "HullError", "make_hull", "triangle_quality",
    "slice_plane", "section_area", "hydrostatics", "volume_by_slices",
    "measure_main_dimensions", "measure_stem_angle", "measure_waterline_angle",
    "measure_bow_length", "measure_flare_angle", "measure_all",
]


class HullError(ValueError):
    """Inconsistent or infeasible hull parameters."""


# ---------------------------------------------------------------------------
# Generator
# ---------------------------------------------------------------------------

class HullParams(object):
    """Main dimensions (m, degrees) and form parameters of the hull.

    length        length overall (extreme x extent, stem head to transom)
    breadth       moulded breadth (the largest y extent; reached at every height)
    draught       design draught T (keel at z = -T)
    depth         hull height above the keel D (deck at z = D - T)
    stem_angle    phi: stem line vs the waterline plane (centre plane)
    waterline_angle  alpha: half angle of the design waterline at the stem
    flare_angle   beta: hull surface vs the vertical in the transverse section
                  at half the bow length aft of the stem, at the waterline
    resolution    target triangle edge length h
    stern_length  length of the tapering stern (default 0.2 * length)
    transom_breadth_ratio   transom half-breadth / (B/2)
    transom_immersion       depth of the transom's lower edge below the waterline
    """

    def __init__(self, length=124.0, breadth=22.0, draught=7.8, depth=13.0,
                 stem_angle=20.0, waterline_angle=34.0, flare_angle=53.0,
                 resolution=1.0, stern_length=None, transom_breadth_ratio=0.8,
                 transom_immersion=None):
        self.length = float(length)
        self.breadth = float(breadth)
        self.draught = float(draught)
        self.depth = float(depth)
        self.stem_angle = float(stem_angle)
        self.waterline_angle = float(waterline_angle)
        self.flare_angle = float(flare_angle)
        self.resolution = float(resolution)
        self.stern_length = 0.2 * self.length if stern_length is None else float(stern_length)
        self.transom_breadth_ratio = float(transom_breadth_ratio)
        self.transom_immersion = 0.3 * self.draught if transom_immersion is None else float(transom_immersion)
        self._derive()

    def _derive(self):
        L, B, T, D, h = self.length, self.breadth, self.draught, self.depth, self.resolution
        for name in ("length", "breadth", "draught", "depth", "resolution", "stern_length"):
            if not getattr(self, name) > 0:
                raise HullError("%s must be > 0 (got %g)" % (name, getattr(self, name)))
        if D <= T:
            raise HullError("depth (%g m) must exceed the draught (%g m) so the hull pierces the "
                            "free surface" % (D, T))
        for name in ("stem_angle", "waterline_angle", "flare_angle"):
            v = getattr(self, name)
            if not 0 < v < 90:
                raise HullError("%s must lie in (0, 90) degrees (got %g)" % (name, v))
        if not 0 < self.transom_breadth_ratio <= 1:
            raise HullError("transom_breadth_ratio must lie in (0, 1]")
        if not 0 < self.transom_immersion <= T:
            raise HullError("transom_immersion must lie in (0, T]")
        tp, ta, tb = (math.tan(math.radians(self.stem_angle)), math.tan(math.radians(self.waterline_angle)),
                      math.tan(math.radians(self.flare_angle)))
        b2 = 0.5 * B
        # Bow: every waterline is the same cubic Hermite curve y = (B/2) f(s), s = (x_stem(z) - x) / Lb,
        # f = 3s^2 - 2s^3 + a (s - 2s^2 + s^3), shifted along the stem x_stem(z) = z / tan(phi).
        # Entrance slope: (B/2) a / Lb = tan(alpha).  Section slope (flare) at fixed x:
        # dy/dz = (B/2) f'(s) / (Lb tan(phi)); f'(1/2) = 1.5 - a/4, so the flare at s = 1/2 is beta iff
        # Lb = 1.5 (B/2) / (tan(beta) tan(phi) + tan(alpha) / 4).
        self.bow_length = 1.5 * b2 / (tb * tp + 0.25 * ta)
        self.hermite_a = ta * self.bow_length / b2
        if self.hermite_a > 3.0:
            raise HullError("infeasible bow: tan(waterline angle) must not exceed 4 tan(flare) tan(stem) "
                            "(waterline would overshoot the breadth); got %.3f > %.3f"
                            % (ta, 4 * tb * tp))
        self.tan_stem = tp
        self.x_stem_head = (D - T) / tp          # forward-most point: stem at the deck
        self.x_aft = self.x_stem_head - L        # transom
        self.x_stern = self.x_aft + self.stern_length   # start of the stern taper
        x_shoulder_keel = -T / tp - self.bow_length
        if x_shoulder_keel - self.x_stern < h:
            raise HullError("no parallel middle body at the keel: bow (%.1f m at the waterline, shoulder at "
                            "x = %.1f m at the keel) and stern (from x = %.1f m) overlap; lengthen the hull or "
                            "shorten the stern" % (self.bow_length, x_shoulder_keel, self.x_stern))

    # waterline shape of the bow
    def bow_f(self, s):
        a = self.hermite_a
        return 3 * s ** 2 - 2 * s ** 3 + a * (s - 2 * s ** 2 + s ** 3)

    def bow_fp(self, s):
        a = self.hermite_a
        return 6 * s - 6 * s ** 2 + a * (1 - 4 * s + 3 * s ** 2)

    def as_dict(self):
        keys = ("length", "breadth", "draught", "depth", "stem_angle", "waterline_angle", "flare_angle",
                "resolution", "stern_length", "transom_breadth_ratio", "transom_immersion", "bow_length",
                "x_stem_head", "x_aft", "x_stern")
        return dict((k, getattr(self, k)) for k in keys)


def _graded_nodes(total, h, h_first, ramp):
    """Node positions in [0, total] with spacing growing linearly from h_first to h over `ramp`."""
    xs = np.linspace(0.0, total, 4001)
    g = np.minimum(h, h_first + (h - h_first) * xs / ramp)
    inv = 1.0 / g
    cum = np.concatenate([[0.0], np.cumsum(0.5 * (inv[1:] + inv[:-1]) * np.diff(xs))])
    n = max(2, int(math.ceil(cum[-1])))
    nodes = np.interp(np.linspace(0.0, cum[-1], n + 1), cum, xs)
    nodes[0], nodes[-1] = 0.0, total
    return nodes


class _Mesh(object):
    def __init__(self):
        self.points = []
        self.n = 0
        self.tris = []     # (indices array (m,3), expected outward axis vector)

    def add(self, pts):
        pts = np.asarray(pts, float).reshape(-1, 3) + 0.0    # +0.0 turns -0.0 into 0.0
        idx = np.arange(self.n, self.n + len(pts))
        self.points.append(pts)
        self.n += len(pts)
        return idx

    def add_tris(self, tri_idx, expected):
        self.tris.append((np.asarray(tri_idx, int).reshape(-1, 3), np.asarray(expected, float)))

    def triangles(self):
        P = np.concatenate(self.points)
        out = []
        for idx, e in self.tris:
            t = P[idx]
            nrm = np.cross(t[:, 1] - t[:, 0], t[:, 2] - t[:, 0])
            d = nrm @ e
            if np.any(np.abs(d) <= 1e-12 * np.einsum("ij,ij->i", nrm, nrm) ** 0.5):
                raise MeshError("internal: triangle with undetermined orientation")
            flip = d < 0
            t[flip] = t[flip][:, ::-1]
            out.append(t)
        return np.concatenate(out)


def _grid_quads(idx, P):
    """Triangles of a structured grid of node indices idx[i, j] (positions P[i, j]); each quad is split
    along its shorter diagonal."""
    a, b, c, d = idx[:-1, :-1], idx[1:, :-1], idx[1:, 1:], idx[:-1, 1:]
    pa, pb, pc, pd = P[:-1, :-1], P[1:, :-1], P[1:, 1:], P[:-1, 1:]
    ac = np.sum((pc - pa) ** 2, axis=-1)
    bd = np.sum((pd - pb) ** 2, axis=-1)
    use_ac = (ac <= bd).ravel()
    a, b, c, d = a.ravel(), b.ravel(), c.ravel(), d.ravel()
    t1 = np.where(use_ac[:, None], np.stack([a, b, c], 1), np.stack([a, b, d], 1))
    t2 = np.where(use_ac[:, None], np.stack([a, c, d], 1), np.stack([b, c, d], 1))
    return np.concatenate([t1, t2])


def _zipper(ia, pa, ib, pb):
    """Triangulates the strip between two node rows (indices ia, ib; positions pa, pb), both ordered the
    same way, by advancing along the shorter diagonal."""
    tris = []
    i = j = 0
    m, n = len(ia) - 1, len(ib) - 1
    while i < m or j < n:
        if i == m:
            adv_b = True
        elif j == n:
            adv_b = False
        else:
            adv_b = np.sum((pb[j + 1] - pa[i]) ** 2) < np.sum((pa[i + 1] - pb[j]) ** 2)
        if adv_b:
            tris.append((ia[i], ib[j], ib[j + 1]))
            j += 1
        else:
            tris.append((ia[i], ia[i + 1], ib[j]))
            i += 1
    return tris


def make_hull(params=None, **kw):
    """Returns (triangles (n,3,3), HullParams).  Keyword arguments go to HullParams."""
    p = params if params is not None else HullParams(**kw)
    h = p.resolution
    T, D, b2 = p.draught, p.depth, 0.5 * p.breadth
    z_top = D - T
    tp = p.tan_stem
    Lb = p.bow_length

    # -- stations along the side (stem -> transom) ------------------------------------------------
    # bow: parameter s, nodes by arc length of the waterline, finer (h/4) at the stem
    ss = np.linspace(0.0, 1.0, 2001)
    arc = np.concatenate([[0.0], np.cumsum(np.hypot(Lb * np.diff(ss), b2 * np.diff(p.bow_f(ss))))])
    s_nodes = np.interp(_graded_nodes(arc[-1], h, 0.25 * h, 3.0 * h), arc, ss)
    s_nodes[0], s_nodes[-1] = 0.0, 1.0
    # parallel middle body: parameter t between the (raked) shoulder and x_stern
    mid_len_max = (z_top / tp - Lb) - p.x_stern
    n_mid = max(1, int(math.ceil(mid_len_max / h)))
    t_nodes = np.linspace(0.0, 1.0, n_mid + 1)[1:]
    # stern: xi = (x_stern - x) / stern_length
    n_st = max(1, int(math.ceil(p.stern_length / h)))
    xi_nodes = np.linspace(0.0, 1.0, n_st + 1)[1:]
    xi_nodes[-1] = 1.0

    # -- rows: z = z_bottom(x) (1 - v) below the waterline, z = z_top u above --------------------
    dz = h * min(1.0, 1.5 * math.sin(math.radians(p.stem_angle)))
    n1 = max(2, int(math.ceil(T / dz)))
    n2 = max(2, int(math.ceil(z_top / dz)))
    v = np.arange(n1 + 1) / float(n1)
    u = np.arange(1, n2 + 1) / float(n2)

    def rows(zb):
        return np.concatenate([zb * (1.0 - v), z_top * u])

    z_flat = rows(-T)
    nr = len(z_flat)
    cols = []
    for s in s_nodes:                                    # bow
        cols.append(np.stack([z_flat / tp - s * Lb, np.full(nr, b2 * p.bow_f(s)), z_flat], 1))
    cols[0][:, 1] = 0.0                                  # stem: exactly on the centre plane
    for t in t_nodes:                                    # parallel middle body
        xe = z_flat / tp - Lb
        cols.append(np.stack([(1.0 - t) * xe + t * p.x_stern, np.full(nr, b2), z_flat], 1))
    k_t = 1.0 - p.transom_breadth_ratio
    for xi in xi_nodes:                                  # stern
        zb = -T + (T - p.transom_immersion) * xi ** 2
        x = p.x_stern - xi * p.stern_length if xi < 1.0 else p.x_aft
        cols.append(np.stack([np.full(nr, x), np.full(nr, b2 * (1.0 - k_t * xi ** 2)), rows(zb)], 1))
    G = np.stack(cols)                                   # (stations, rows, 3), port side
    ns = len(G)

    m = _Mesh()
    port = m.add(G).reshape(ns, nr)
    Gs = G.copy()
    Gs[:, :, 1] *= -1.0
    stb = np.empty_like(port)
    stb[0] = port[0]
    stb[1:] = m.add(Gs[1:]).reshape(ns - 1, nr)
    m.add_tris(_grid_quads(port, G), (0, 1, 0))
    m.add_tris(_grid_quads(stb, Gs), (0, -1, 0))

    # -- bottom (row 0) and deck (last row): strips between stations, nodes across the breadth ------
    def across(row):
        ids, pos = [], []
        for i in range(ns):
            yv = G[i, row, 1]
            if i == 0:
                ids.append(np.array([port[0, row]]))
                pos.append(G[0, row][None, :])
                continue
            n = max(1, int(math.ceil(2.0 * yv / h)))
            ys = np.linspace(-yv, yv, n + 1)
            pts = np.stack([np.full(n + 1, G[i, row, 0]), ys, np.full(n + 1, G[i, row, 2])], 1)
            pts[0], pts[-1] = Gs[i, row], G[i, row]
            mid = m.add(pts[1:-1]) if n > 1 else np.array([], int)
            ids.append(np.concatenate([[stb[i, row]], mid, [port[i, row]]]))
            pos.append(pts)
        tris = []
        for i in range(ns - 1):
            tris += _zipper(ids[i], pos[i], ids[i + 1], pos[i + 1])
        return ids, pos, tris

    bot_ids, bot_pos, bot_tris = across(0)
    m.add_tris(bot_tris, (0, 0, -1))
    deck_ids, deck_pos, deck_tris = across(nr - 1)
    m.add_tris(deck_tris, (0, 0, 1))

    # -- transom: structured grid on the plane x = x_aft ------------------------------------------
    yb = bot_pos[-1][:, 1]
    zc = G[-1, :, 2]
    TI = np.empty((len(yb), nr), int)
    TP = np.empty((len(yb), nr, 3))
    TP[:, :, 0] = p.x_aft
    TP[:, :, 1] = yb[:, None]
    TP[:, :, 2] = zc[None, :]
    TI[:, 0] = bot_ids[-1]
    TI[:, -1] = deck_ids[-1]
    TI[0, :] = stb[-1]
    TI[-1, :] = port[-1]
    TP[0], TP[-1] = Gs[-1], G[-1]
    if len(yb) > 2:
        TI[1:-1, 1:-1] = m.add(TP[1:-1, 1:-1]).reshape(len(yb) - 2, nr - 2)
    m.add_tris(_grid_quads(TI, TP), (-1, 0, 0))

    tris = m.triangles()
    return tris, p


def triangle_quality(tris):
    """Returns (smallest angle in degrees, largest aspect ratio = longest edge / its altitude,
    smallest area) over all triangles."""
    t = np.asarray(tris, float)
    e = np.stack([t[:, 1] - t[:, 0], t[:, 2] - t[:, 1], t[:, 0] - t[:, 2]], 1)
    ln = np.linalg.norm(e, axis=2)
    area = 0.5 * np.linalg.norm(np.cross(e[:, 0], -e[:, 2]), axis=1)
    lmax = ln.max(axis=1)
    aspect = lmax ** 2 / (2.0 * area)
    angs = []
    for i in range(3):
        a, b = -e[:, (i + 2) % 3], e[:, i]
        c = np.einsum("ij,ij->i", a, b) / (ln[:, (i + 2) % 3] * ln[:, i])
        angs.append(np.degrees(np.arccos(np.clip(c, -1, 1))))
    return float(np.min(angs)), float(aspect.max()), float(area.min())


# ---------------------------------------------------------------------------
# Slicing and hydrostatics
# ---------------------------------------------------------------------------

_PLANE = {0: (1, 2), 1: (2, 0), 2: (0, 1)}     # in-plane coordinates (u, w), right-handed with the axis


def slice_plane(tris, axis, value):
    """Intersection of the surface with the plane coord[axis] = value: segments (m, 2, 3), each oriented
    along n x e_axis (n the outward normal), so that the section of a closed, outward-oriented surface
    is traversed clockwise seen from +axis in the in-plane coordinates (u, w) of _PLANE.
    A vertex exactly on the plane counts as below it (symbolic perturbation), so planes through mesh
    nodes give consistent, closed sections."""
    t = np.asarray(tris, float)
    d = t[:, :, axis] - value
    above = d > 0
    na = above.sum(axis=1)
    sel = (na == 1) | (na == 2)
    t, d, above = t[sel], d[sel], above[sel]
    pts = []
    for i, j in ((0, 1), (1, 2), (2, 0)):
        cr = above[:, i] != above[:, j]
        den = np.where(cr, d[:, i] - d[:, j], 1.0)
        lam = np.where(cr, d[:, i] / den, 0.0)
        pts.append((t[:, i] + lam[:, None] * (t[:, j] - t[:, i]), cr))
    P = np.stack([q for q, _ in pts], 1)
    C = np.stack([c for _, c in pts], 1)
    order = np.argsort(~C, axis=1, kind="stable")[:, :2]
    seg = np.take_along_axis(P, order[:, :, None], axis=1)
    nrm = np.cross(t[:, 1] - t[:, 0], t[:, 2] - t[:, 0])
    e = np.zeros(3)
    e[axis] = 1.0
    want = np.cross(nrm, e)
    flip = np.einsum("ij,ij->i", seg[:, 1] - seg[:, 0], want) < 0
    seg[flip] = seg[flip][:, ::-1]
    keep = np.linalg.norm(seg[:, 1] - seg[:, 0], axis=1) > 0
    return seg[keep]


def section_area(seg, axis, w_max=None):
    """Area enclosed by the oriented segments of slice_plane(.., axis, ..); with w_max, only the part
    with in-plane coordinate w <= w_max (w = z for axis x, x for axis y, y for axis z)."""
    iu, iw = _PLANE[axis]
    u0, w0, u1, w1 = seg[:, 0, iu], seg[:, 0, iw], seg[:, 1, iu], seg[:, 1, iw]
    if w_max is None:
        return float(-0.5 * np.sum(u0 * w1 - u1 * w0))
    # clockwise traversal: area = -oint u dw; the closing piece on w = w_max has dw = 0
    lo0, lo1 = w0 <= w_max, w1 <= w_max
    den = np.where(w1 != w0, w1 - w0, 1.0)
    lam = (w_max - w0) / den
    uc = u0 + lam * (u1 - u0)
    ua, wa, ub, wb = u0.copy(), w0.copy(), u1.copy(), w1.copy()
    c = lo0 & ~lo1
    ub[c], wb[c] = uc[c], w_max
    c = ~lo0 & lo1
    ua[c], wa[c] = uc[c], w_max
    use = lo0 | lo1
    return float(-np.sum((0.5 * (ua + ub) * (wb - wa))[use]))


def _clip_below(tris, z0):
    """Parts of the triangles with z <= z0, as triangles with the original orientation."""
    t = np.asarray(tris, float)
    below = t[:, :, 2] <= z0
    nb = below.sum(axis=1)
    out = [t[nb == 3]]
    for tri, b in zip(t[(nb == 1) | (nb == 2)], below[(nb == 1) | (nb == 2)]):
        if b.sum() == 1:
            k = int(np.argmax(b))
            K, A, Bv = tri[k], tri[(k + 1) % 3], tri[(k + 2) % 3]
            pa = K + (z0 - K[2]) / (A[2] - K[2]) * (A - K)
            pb = K + (z0 - K[2]) / (Bv[2] - K[2]) * (Bv - K)
            out.append(np.array([[K, pa, pb]]))
        else:
            r = int(np.argmin(b))
            K1, K2, R = tri[(r + 1) % 3], tri[(r + 2) % 3], tri[r]
            p2 = K2 + (z0 - K2[2]) / (R[2] - K2[2]) * (R - K2)
            p3 = K1 + (z0 - K1[2]) / (R[2] - K1[2]) * (R - K1)
            out.append(np.array([[K1, K2, p2], [K1, p2, p3]]))
    return np.concatenate(out)


def hydrostatics(tris, z_wl=0.0):
    """Displaced volume (divergence theorem over the wetted part; the waterplane cap contributes
    nothing for the field (0, 0, z - z_wl)), wetted surface area (hull surface below z_wl, without the
    waterplane) and waterplane area."""
    c = _clip_below(tris, z_wl)
    s = 0.5 * np.cross(c[:, 1] - c[:, 0], c[:, 2] - c[:, 0])
    vol = float(np.sum(s[:, 2] * (c[:, :, 2].mean(axis=1) - z_wl)))
    wet = float(np.sum(np.linalg.norm(s, axis=1)))
    awp = section_area(slice_plane(tris, 2, z_wl), 2)
    return dict(displaced_volume=vol, wetted_area=wet, waterplane_area=awp)


def volume_by_slices(tris, axis, n=400, z_wl=0.0):
    """Displaced volume as a midpoint sum of section areas: axis 2 integrates waterplane areas from the
    keel up to z_wl; axis 0 integrates transverse section areas below z_wl along x."""
    t = np.asarray(tris, float)
    if axis == 2:
        lo, hi = t[:, :, 2].min(), z_wl
    else:
        lo, hi = t[:, :, axis].min(), t[:, :, axis].max()
    dx = (hi - lo) / n
    tot = 0.0
    for k in range(n):
        c = lo + (k + 0.5) * dx
        seg = slice_plane(t, axis, c)
        if len(seg):
            tot += (section_area(seg, axis) if axis == 2 else section_area(seg, axis, w_max=z_wl)) * dx
    return tot


# ---------------------------------------------------------------------------
# Measurement from the triangles alone (uses only the coordinate convention)
# ---------------------------------------------------------------------------

def _cross_at(seg, iu, iw, w):
    """u values where the 2-d segments (in-plane coords iu, iw) cross the line w = const."""
    u0, w0, u1, w1 = seg[:, 0, iu], seg[:, 0, iw], seg[:, 1, iu], seg[:, 1, iw]
    c = ((w0 - w) * (w1 - w) <= 0) & (w0 != w1)
    lam = (w - w0[c]) / (w1[c] - w0[c])
    return u0[c] + lam * (u1[c] - u0[c])


def measure_main_dimensions(tris):
    """L (x extent), B (y extent), T (= -lowest z, the waterline being z = 0), depth (z extent), and
    the waterline length and breadth from the section at z = 0."""
    v = np.asarray(tris, float).reshape(-1, 3)
    wl = slice_plane(tris, 2, 0.0).reshape(-1, 3)
    return dict(L=float(np.ptp(v[:, 0])), B=float(np.ptp(v[:, 1])), T=float(-v[:, 2].min()),
                depth=float(np.ptp(v[:, 2])), x_min=float(v[:, 0].min()), x_max=float(v[:, 0].max()),
                LWL=float(np.ptp(wl[:, 0])), BWL=float(np.ptp(wl[:, 1])))


def measure_stem_angle(tris, half_window=1.0, n=9):
    """Stem angle: the forward-most point x_f(z) of horizontal sections at n levels in
    [-half_window, half_window] around the waterline; a least-squares line x_f(z) gives dx/dz and
    phi = atan(dz/dx) (angle between the stem line and the waterline plane). The window
    shrinks to half the freeboard for a deck lower than 2 half_window above the waterline."""
    freeboard = np.asarray(tris, float)[..., 2].max()
    half_window = min(half_window, 0.5 * freeboard)
    zs = np.linspace(-half_window, half_window, n)
    xf = np.array([slice_plane(tris, 2, z)[:, :, 0].max() for z in zs])
    slope = np.polyfit(zs, xf, 1)[0]
    return float(np.degrees(np.arctan2(1.0, slope)))


def _waterline_port(tris):
    wl = slice_plane(tris, 2, 0.0).reshape(-1, 3)
    x_stem = wl[:, 0].max()
    pts = np.unique(wl[wl[:, 1] >= 0][:, :2], axis=0)
    return x_stem, pts


def measure_bow_length(tris, rel_tol=1e-4):
    """Distance along x from the stem at the waterline to the forward-most waterline point whose
    half-breadth is within rel_tol * B_WL of the largest half-breadth."""
    x_stem, pts = _waterline_port(tris)
    ymax = pts[:, 1].max()
    full = pts[pts[:, 1] >= ymax - rel_tol * 2 * ymax]
    return float(x_stem - full[:, 0].max())


def measure_waterline_angle(tris, window=None):
    """Waterline entrance (half) angle at the stem: least-squares y = c1 xi + c2 xi^2 (xi = distance aft
    of the stem) through the stem point, fitted to the port half of the z = 0 section within `window`
    of the stem (default 15 % of the bow length; at least the three nearest points of the bow, a
    straight line through the stem if the bow has fewer than three); alpha = atan(c1)."""
    x_stem, pts = _waterline_port(tris)
    lbow = measure_bow_length(tris)
    if window is None:
        window = 0.15 * lbow
    xi = x_stem - pts[:, 0]
    sel = (xi > 0) & (xi <= window)
    if sel.sum() < 3:       # coarse mesh: the (up to) three nearest waterline points of the bow
        cand = np.where((xi > 0) & (xi <= lbow * (1 + 1e-9)))[0]
        sel = cand[np.argsort(xi[cand])[:3]]
    if len(pts[sel]) == 0:
        raise MeshError("no waterline points aft of the stem to measure the entrance angle")
    xs, ys = xi[sel], pts[sel, 1]
    if len(xs) < 3:         # too few points for the curvature term: straight line through the stem
        return float(np.degrees(np.arctan(np.sum(xs * ys) / np.sum(xs * xs))))
    c = np.linalg.lstsq(np.stack([xs, xs ** 2], 1), ys, rcond=None)[0]
    return float(np.degrees(np.arctan(c[0])))


def measure_flare_angle(tris, x_station=None, half_window=1.0, n=11):
    """Flare angle: in the transverse section x = x_station (default: half the bow length aft of the
    stem at the waterline), the port half-breadth y(z) at n levels in [-half_window, half_window]
    around the waterline (halved until the section spans it), least-squares quadratic,
    beta = atan|dy/dz| at z = 0 (the angle between the hull surface and the vertical in that section).
    Returns (beta in degrees, x_station)."""
    if x_station is None:
        x_stem, _ = _waterline_port(tris)
        x_station = x_stem - 0.5 * measure_bow_length(tris)
    seg = slice_plane(tris, 0, x_station)
    seg = seg[(seg[:, :, 1] > 0).any(axis=1)]
    for _ in range(8):      # near the raked stem the section may not span the window: shrink it
        zs = np.linspace(-half_window, half_window, n)
        ys = [_cross_at(seg, 1, 2, z) for z in zs]
        if all(len(y) for y in ys):
            c = np.polyfit(zs, [y.max() for y in ys], 2)
            return float(np.degrees(np.arctan(abs(c[1])))), float(x_station)
        half_window *= 0.5
    raise MeshError("the section x = %g does not cut the hull side around the waterline" % x_station)


def measure_all(tris):
    """All measured quantities (from the triangles only) as a dict."""
    d = measure_main_dimensions(tris)
    d["stem_angle"] = measure_stem_angle(tris)
    d["waterline_angle"] = measure_waterline_angle(tris)
    d["bow_length"] = measure_bow_length(tris)
    d["flare_angle"], d["flare_station_x"] = measure_flare_angle(tris)
    d.update(hydrostatics(tris))
    d["enclosed_volume"] = signed_volume(tris)
    # normal angle psi of the stem (Lindqvist 1989) from the measured angles
    d["normal_angle"] = float(np.degrees(np.arctan(np.tan(np.radians(d["stem_angle"]))
                                                   / np.sin(np.radians(d["waterline_angle"])))))
    d["block_coefficient"] = d["displaced_volume"] / (d["LWL"] * d["BWL"] * d["T"])
    d["min_angle_deg"], d["max_aspect_ratio"], d["min_area"] = triangle_quality(tris)
    return d
