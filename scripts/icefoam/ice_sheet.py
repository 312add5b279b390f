"""Geometry of level-ice sheets: HCP layers, neighbour search, packing measures,
LAMMPS/LIGGGHTS data files. numpy only (no scipy on the project's machines)."""

import math

import numpy as np

SQRT3 = math.sqrt(3.0)
HCP_LAYER_SPACING = math.sqrt(2.0 / 3.0)  # in units of d


# ----------------------------------------------------------------------------
# HCP


def hcp_thickness(layers, d):
    """Height from the bottom of the lowest to the top of the highest sphere."""
    return d * (1.0 + (layers - 1) * HCP_LAYER_SPACING)


def hcp_slab_fraction(layers):
    """Packing fraction of an infinite N-layer HCP slab (basal planes horizontal),
    slab = space between the planes touching the outer layers' spheres:
    N layers of areal density 2/(sqrt(3) d^2), sphere volume pi d^3/6."""
    return layers * math.pi / (3.0 * SQRT3) / (1.0 + (layers - 1) * HCP_LAYER_SPACING)


def hcp_slab_coordination(layers):
    """Mean contact number of an infinite N-layer HCP slab: 6 in-plane neighbours,
    3 in each adjacent layer; outer layers have one adjacent layer:
    (2 * 9 + (N - 2) * 12) / N = 12 - 6 / N (N >= 2), 6 for N = 1 (same formula)."""
    return 12.0 - 6.0 / layers


def hcp_points(layers, d, lx, ly, periodic=False):
    """Centres of an ABAB... HCP stack with basal planes parallel to z = 0.

    walled (periodic=False): every sphere lies inside [0, lx] x [0, ly]; the
    rectangle is kept and the lattice is cut by it.
    periodic=True: lx, ly are rounded to a whole number of lattice cells
    (nx * d, ny * sqrt(3)/2 * d with ny even) so the lattice is seamless;
    returns the adjusted lx, ly.
    z of the lowest centres is d/2. Returns (points (n, 3), lx, ly)."""
    h = 0.5 * SQRT3 * d  # row spacing in a layer
    shift_b = (0.5 * d, h / 3.0)  # B sites over the centroids of A triangles
    pts = []
    if periodic:
        nx = max(3, int(round(lx / d)))
        ny = max(4, 2 * int(round(ly / (2.0 * h))))
        lx, ly = nx * d, ny * h
        for k in range(layers):
            sx, sy = shift_b if k % 2 else (0.0, 0.0)
            z = 0.5 * d + k * HCP_LAYER_SPACING * d
            for j in range(ny):
                for i in range(nx):
                    x = (0.25 * d + i * d + (0.5 * d if j % 2 else 0.0) + sx) % lx
                    y = (0.25 * h + j * h + sy) % ly
                    pts.append((x, y, z))
    else:
        eps = 1e-9 * d
        for k in range(layers):
            sx, sy = shift_b if k % 2 else (0.0, 0.0)
            z = 0.5 * d + k * HCP_LAYER_SPACING * d
            j = 0
            while 0.5 * d + j * h + sy <= ly - 0.5 * d + eps:
                y = 0.5 * d + j * h + sy
                x0 = 0.5 * d + (0.5 * d if j % 2 else 0.0) + sx
                if x0 - 0.5 * d >= d - eps:  # a whole sphere fits before the first site
                    x0 -= d
                i = 0
                while x0 + i * d <= lx - 0.5 * d + eps:
                    pts.append((x0 + i * d, y, z))
                    i += 1
                j += 1
    return np.array(pts, dtype=float).reshape(-1, 3), lx, ly


# ----------------------------------------------------------------------------
# neighbour search


def pairs_within(x, radius, gap, box=None, periodic=(False, False, False)):
    """All pairs (i < j) whose surface gap |x_i - x_j| - r_i - r_j <= gap.
    Cell lists in numpy. box = (lo(3), hi(3)) is needed for periodic axes.
    Returns (i, j, surface_gap)."""
    x = np.asarray(x, dtype=float)
    n = len(x)
    r = np.broadcast_to(np.asarray(radius, dtype=float), (n,))
    if n < 2:
        return np.zeros(0, int), np.zeros(0, int), np.zeros(0)
    cut = 2.0 * float(r.max()) + max(gap, 0.0)
    if box is None:
        lo = x.min(axis=0) - 1e-9
        hi = x.max(axis=0) + 1e-9
    else:
        lo, hi = (np.asarray(b, dtype=float) for b in box)
    length = hi - lo
    ncell = np.maximum(1, np.floor(length / cut).astype(int))
    per = np.array(periodic, dtype=bool)
    # a periodic axis needs >= 3 cells for the 27 offsets to be distinct
    small = per & (ncell < 3)
    if np.any(small):
        ncell[small] = 1
    csize = length / ncell
    c = np.floor((x - lo) / csize).astype(int)
    c = np.where(per, np.mod(c, ncell), np.clip(c, 0, ncell - 1))
    key = (c[:, 0] * ncell[1] + c[:, 1]) * ncell[2] + c[:, 2]
    order = np.argsort(key, kind="stable")
    skey = key[order]
    ncells_total = int(np.prod(ncell))
    start = np.searchsorted(skey, np.arange(ncells_total), side="left")
    count = np.searchsorted(skey, np.arange(ncells_total), side="right") - start
    maxocc = int(count.max())
    table = -np.ones((ncells_total, maxocc), dtype=int)
    slot = np.arange(n) - start[skey]
    table[skey, slot] = order

    offsets = []
    rng = [range(-1, 2) if (ncell[a] > 1 or not per[a]) else range(0, 1) for a in range(3)]
    for dx in rng[0]:
        for dy in rng[1]:
            for dz in rng[2]:
                offsets.append((dx, dy, dz))
    ii, jj, gg = [], [], []
    for off in offsets:
        cn = c + np.array(off)
        valid = np.ones(n, dtype=bool)
        for a in range(3):
            if per[a]:
                cn[:, a] = np.mod(cn[:, a], ncell[a])
            else:
                valid &= (cn[:, a] >= 0) & (cn[:, a] < ncell[a])
        kn = (cn[:, 0] * ncell[1] + cn[:, 1]) * ncell[2] + cn[:, 2]
        kn = np.where(valid, kn, 0)
        cand = table[kn]  # (n, maxocc)
        cand = np.where(valid[:, None], cand, -1)
        i_idx = np.repeat(np.arange(n), maxocc)
        j_idx = cand.ravel()
        m = j_idx > i_idx
        i_idx, j_idx = i_idx[m], j_idx[m]
        dvec = x[j_idx] - x[i_idx]
        for a in range(3):
            if per[a]:
                dvec[:, a] -= length[a] * np.round(dvec[:, a] / length[a])
        dist = np.sqrt(np.einsum("ij,ij->i", dvec, dvec))
        g = dist - r[i_idx] - r[j_idx]
        m = g <= gap
        ii.append(i_idx[m])
        jj.append(j_idx[m])
        gg.append(g[m])
    i_all = np.concatenate(ii)
    j_all = np.concatenate(jj)
    g_all = np.concatenate(gg)
    # the same pair can be reached through two offsets when an axis has few cells
    pair_key = i_all.astype(np.int64) * n + j_all
    _, first = np.unique(pair_key, return_index=True)
    return i_all[first], j_all[first], g_all[first]


def unbonded_mask(x, d, lx, ly, gap, periodic_xy=False):
    """True for particles without any neighbour within the surface gap."""
    n = len(x)
    box = None
    if periodic_xy:
        box = ((0.0, 0.0, x[:, 2].min() - d), (lx, ly, x[:, 2].max() + d))
    i, j, _ = pairs_within(x, np.full(n, 0.5 * d), gap, box=box, periodic=(periodic_xy, periodic_xy, False))
    return coordination(n, i, j) == 0


def coordination(n, i, j):
    z = np.bincount(i, minlength=n) + np.bincount(j, minlength=n)
    return z


# ----------------------------------------------------------------------------
# measures


def sheet_measures(x, d, lx, ly, gap, periodic_xy=False):
    """Thickness, packing fraction, overlaps and coordination of a monodisperse sheet."""
    n = len(x)
    r = 0.5 * d
    zlo, zhi = x[:, 2].min() - r, x[:, 2].max() + r
    thickness = zhi - zlo
    box = None
    if periodic_xy:
        box = ((0.0, 0.0, zlo - d), (lx, ly, zhi + d))
    i, j, g = pairs_within(x, np.full(n, r), gap, box=box, periodic=(periodic_xy, periodic_xy, False))
    z = coordination(n, i, j)
    vol = n * math.pi * d ** 3 / 6.0
    return {
        "particles": n,
        "thickness": thickness,
        "packing_fraction": vol / (lx * ly * thickness),
        "max_overlap": float(max(0.0, -g.min())) if len(g) else 0.0,
        "mean_coordination": float(z.mean()) if n else 0.0,
        "coordination_histogram": np.bincount(z).tolist(),
        "contacts": int(len(g)),
    }


def submerged_volume(zc, r):
    """Volume of a sphere (centre height zc, radius r) below z = 0."""
    h = np.clip(r - zc, 0.0, 2.0 * r)  # depth of the cap below the waterline
    return math.pi * h * h * (3.0 * r - h) / 3.0


def hydrostatic_shift(z_rel, d, rho_i, rho_w):
    """Shift s such that spheres with centres z_rel + s float in still water
    (z = 0 waterline): sum rho_w V_sub = rho_i V. Bisection."""
    r = 0.5 * d
    target = rho_i / rho_w * len(z_rel) * 4.0 / 3.0 * math.pi * r ** 3
    lo, hi = -z_rel.max() - r, -z_rel.min() + r  # fully submerged .. fully dry
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        v = submerged_volume(z_rel + mid, r).sum()
        if v > target:
            lo = mid  # too deep: raise
        else:
            hi = mid
    return 0.5 * (lo + hi)


# ----------------------------------------------------------------------------
# data files


def write_data(path, x, d, rho, box, title, types=None):
    """LAMMPS/LIGGGHTS data file for atom_style granular:
    Atoms lines 'id type diameter density x y z'."""
    n = len(x)
    types = np.ones(n, dtype=int) if types is None else np.asarray(types, dtype=int)
    ntypes = int(types.max()) if n else 1
    dia = np.broadcast_to(np.asarray(d, dtype=float), (n,))
    with open(path, "w") as f:
        f.write("%s\n\n%d atoms\n%d atom types\n\n" % (title, n, ntypes))
        f.write("%.10g %.10g xlo xhi\n%.10g %.10g ylo yhi\n%.10g %.10g zlo zhi\n\n" % tuple(box))
        f.write("Atoms\n\n")
        for k in range(n):
            f.write("%d %d %.10g %.10g %.12g %.12g %.12g\n" % (k + 1, types[k], dia[k], rho, x[k, 0], x[k, 1], x[k, 2]))


def read_data(path):
    """Reads the Atoms section of a granular data file (ours or write_data's).
    Returns dict with id, type, diameter, density, x (sorted by id) and the box."""
    box = [0.0] * 6
    rows = []
    with open(path) as f:
        lines = f.readlines()
    k = 0
    section = None
    while k < len(lines):
        s = lines[k].split("#")[0].strip()
        k += 1
        if not s:
            continue
        w = s.split()
        if len(w) >= 4 and w[2] in ("xlo", "ylo", "zlo"):
            a = "xyz".index(w[2][0])
            box[2 * a], box[2 * a + 1] = float(w[0]), float(w[1])
            continue
        if w[0][0].isalpha():
            section = w[0]
            continue
        if section == "Atoms":
            rows.append([float(v) for v in w[:7]])
    a = np.array(rows, dtype=float).reshape(-1, 7)
    a = a[np.argsort(a[:, 0])]
    return {
        "id": a[:, 0].astype(int),
        "type": a[:, 1].astype(int),
        "diameter": a[:, 2],
        "density": a[:, 3],
        "x": a[:, 4:7].copy(),
        "box": box,
    }
