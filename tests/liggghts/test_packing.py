#!/usr/bin/python3
"""scripts/make_level_ice.py: a 10 m x 10 m sheet of d = 0.75 m spheres, random (by
LIGGGHTS) and hcp, checked independently of the generator's own code.

usage: test_packing.py LIGGGHTS_ICE_BINARY REPO_ROOT [--layers N] [--keep DIR]

Checks and tolerances (d = 0.75 m, N = 2 unless --layers):
  all packings
    - one diameter d in every Atoms line (exact to 1e-12 d), density rho_i
    - default vertical position: bottom of the sheet at -(rho_i/rho_w) * thickness (1e-9 m)
    - the generator's printed count, packing fraction and coordination equal this
      script's own brute-force values (1e-9 relative): they are the same quantity
    - LIGGGHTS fix bond/parallel (gap 0.0075 m) on the written sheet creates exactly
      the bonds the generator predicts (N Z / 2; integer, exact)
  random (walled sides)
    - thickness within 0.01 d of N d: the walls are N d apart and a sphere may
      overlap a wall by at most the overlap tolerance 0.005 d (twice: top and bottom)
    - no pair overlaps by more than 0.005 d (the generator's tolerance) + 1e-6 d
    - centres inside [d/2, L - d/2] laterally within 0.005 d (walled sides)
    - packing fraction in [0.52, 0.64]: random close packing of monodisperse
      spheres is 0.64 in bulk and walls only lower it; a slab of N d between
      walls cannot reach the N-layer HCP value either; 0.52 is below any jammed
      frictionless packing we know of at these thicknesses (measured 0.55-0.56)
    - mean coordination (surface gap <= 0.01 d) >= 4 (isostatic value of discs;
      jammed spheres away from walls have 6) and at most 2 % of the particles
      without a neighbour (rattlers that no bond would hold)
  hcp, periodic sides (the generator rounds Lx, Ly to whole cells)
    - thickness = d (1 + (N - 1) sqrt(2/3)) exactly (1e-9 relative)
    - packing fraction = N pi / (3 sqrt 3) / (1 + (N - 1) sqrt(2/3)) (1e-9 relative)
    - every particle of an outer layer has 9 neighbours (6 in plane + 3 in the
      adjacent layer), of an inner layer 12, of a single layer 6; so the mean is
      Z = (2 * 9 + (N - 2) * 12) / N = 12 - 6 / N (exact, integers)
    for N = 1, 2, 3, 4
  hcp, walled sides (lattice cut by the 10 x 10 m rectangle)
    - the points are exactly (1e-9 m) the lattice sites this script enumerates
      itself, so the packing fraction equals count * pi d^3/6 / (Lx Ly H) with that
      count (1e-12 relative); interior particles (> 1.5 d from the edges) have
      exactly the slab coordination 9 / 12 / 6
"""

import json
import math
import os
import re
import shutil
import subprocess
import sys
import tempfile

import numpy as np

from icefoam import liggghts, materials
from icefoam import testing

D = 0.75
LX = LY = 10.0
RHO_I, RHO_W = materials.DEFAULT["rho_ice"], materials.DEFAULT["rho_water"]   # make_level_ice.py's defaults
GAP = 0.01 * D
SQ23 = math.sqrt(2.0 / 3.0)


def read_atoms(path):
    rows = []
    section = None
    with open(path) as f:
        for line in f:
            s = line.split("#")[0].strip()
            if not s:
                continue
            w = s.split()
            if w[0][0].isalpha():
                section = w[0]
                continue
            if section == "Atoms":
                rows.append([float(v) for v in w[:7]])
    a = np.array(rows)
    return a[np.argsort(a[:, 0])]


def neighbours(x, periodic=None):
    """Brute force: surface gaps of all pairs (minimum image along x, y if periodic=(lx, ly))."""
    dv = x[:, None, :] - x[None, :, :]
    if periodic:
        for k, L in enumerate(periodic):
            dv[:, :, k] -= L * np.round(dv[:, :, k] / L)
    dist = np.sqrt((dv ** 2).sum(axis=2))
    np.fill_diagonal(dist, np.inf)
    return dist - D


def make(repo, binary, work, name, *args):
    out = os.path.join(work, name + ".data")
    js = os.path.join(work, name + ".json")
    cmd = [sys.executable, os.path.join(repo, "scripts", "make_level_ice.py"), "-o", out, "--json", js,
           "--liggghts", binary, "--lx", str(LX), "--ly", str(LY), "--diameter", str(D)] + list(args)
    res = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, universal_newlines=True,
                         timeout=1200)
    print(res.stdout.rstrip())
    if res.returncode != 0:
        raise RuntimeError("%s failed" % " ".join(cmd))
    with open(js) as f:
        return read_atoms(out), json.load(f), out


def bonds_by_liggghts(binary, work, data, name):
    """Bonds fix bond/parallel creates on the sheet (gap 0.0075 m)."""
    inp = os.path.join(work, name + "_bond.in")
    with open(inp, "w") as f:
        f.write("""atom_style granular
atom_modify map array
boundary f f f
newton off
communicate single vel yes
units si
read_data %s
neighbor 0.2 bin
neigh_modify delay 0
hard_particles yes
%stimestep 1e-5
fix bonds all bond/parallel youngs_modulus 1e9 stiffness_ratio 2.5 tensile_strength 3e6 shear_strength 3e6 gap %.10g
run 0
""" % (data, liggghts.ice_contact(), GAP))
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    res = subprocess.run([binary, "-in", inp, "-log", "none"], cwd=work, env=env, stdout=subprocess.PIPE,
                         stderr=subprocess.STDOUT, universal_newlines=True, timeout=300)
    m = re.search(r"created (\d+) bonds", res.stdout)
    if res.returncode != 0 or not m:
        print(res.stdout[-3000:])
        return None
    return int(m.group(1))


def hcp_sites(n_layers, lx, ly):
    """Independent enumeration: sites of the A/B triangular layers (B over the
    centroids of A triangles), layer spacing sqrt(2/3) d, lowest centres at d/2,
    every sphere inside [0, lx] x [0, ly]. The lattice is anchored with an A
    site at (d/2, d/2)."""
    h = math.sqrt(3.0) / 2.0 * D
    pts = []
    for k in range(n_layers):
        bx, by = (D / 2.0, h / 3.0) if k % 2 else (0.0, 0.0)
        for j in range(-2, int(ly / h) + 3):
            for i in range(-2, int(lx / D) + 3):
                x = D / 2.0 + i * D + (j % 2) * D / 2.0 + bx
                y = D / 2.0 + j * h + by
                if D / 2.0 - 1e-9 <= x <= lx - D / 2.0 + 1e-9 and D / 2.0 - 1e-9 <= y <= ly - D / 2.0 + 1e-9:
                    pts.append((x, y, D / 2.0 + k * SQ23 * D))
    return np.array(pts)


def common_checks(tag, a, summary, binary, work, data, periodic=None):
    x = a[:, 4:7]
    n = len(x)
    testing.check(np.all(np.abs(a[:, 2] - D) <= 1e-12 * D) and np.all(a[:, 3] == RHO_I),
            "%s: all %d spheres have diameter %g and density %g" % (tag, n, D, RHO_I))
    zlo, zhi = x[:, 2].min() - D / 2, x[:, 2].max() + D / 2
    H = zhi - zlo
    testing.check(abs(zlo + RHO_I / RHO_W * H) <= 1e-9, "%s: bottom at %.6f = -(rho_i/rho_w) * %.6f" % (tag, zlo, H))
    g = neighbours(x, periodic)
    z = (g <= GAP).sum(axis=1)
    nb = int((g <= GAP).sum() // 2)
    lx, ly = summary["lx"], summary["ly"]
    phi = n * math.pi * D ** 3 / 6.0 / (lx * ly * H)
    testing.check(summary["particles"] == n and abs(summary["packing_fraction"] - phi) <= 1e-9 * phi
            and abs(summary["mean_coordination"] - z.mean()) <= 1e-9 * max(1.0, z.mean()),
            "%s: generator's count %d, fraction %.6f, Z %.4f match this script's" %
            (tag, summary["particles"], summary["packing_fraction"], summary["mean_coordination"]))
    if periodic is None:
        created = bonds_by_liggghts(binary, work, data, tag.replace(" ", "_"))
        testing.check(created == nb, "%s: fix bond/parallel creates %s bonds, predicted N Z / 2 = %d (%.3f per particle)"
                % (tag, created, nb, nb / float(n)))
    return x, g, z, H, phi


def main():
    if len(sys.argv) < 3:
        print(__doc__)
        return 2
    binary = os.path.abspath(sys.argv[1])
    repo = os.path.abspath(sys.argv[2])
    layers = int(sys.argv[sys.argv.index("--layers") + 1]) if "--layers" in sys.argv else 2
    keep = sys.argv[sys.argv.index("--keep") + 1] if "--keep" in sys.argv else None
    work = keep or tempfile.mkdtemp(prefix="test_packing_")
    os.makedirs(work, exist_ok=True)
    try:
        # ---------------------------------------------------------------- hcp, periodic, N = 1..4
        for n_l in (1, 2, 3, 4):
            tag = "hcp periodic N=%d" % n_l
            a, s, data = make(repo, binary, work, "hcp_periodic_%d" % n_l, "--packing", "hcp", "--layers",
                              str(n_l), "--sides", "periodic", "-q")
            x, g, z, H, phi = common_checks(tag, a, s, binary, work, data, periodic=(s["lx"], s["ly"]))
            H0 = D * (1.0 + (n_l - 1) * SQ23)
            phi0 = n_l * math.pi / (3.0 * math.sqrt(3.0)) / (1.0 + (n_l - 1) * SQ23)
            testing.check(abs(H - H0) <= 1e-9 * H0, "%s: thickness %.6f = d (1 + (N-1) sqrt(2/3)) = %.6f (N d = %.4f)"
                    % (tag, H, H0, n_l * D))
            testing.check(abs(phi - phi0) <= 1e-9 * phi0, "%s: packing fraction %.6f = analytic %.6f" % (tag, phi, phi0))
            testing.check(g.min() >= -1e-9 * D, "%s: no overlap (smallest gap %.2e m)" % (tag, g.min()))
            layer = np.round((x[:, 2] - x[:, 2].min()) / (SQ23 * D)).astype(int)
            want = np.where((layer == 0) | (layer == n_l - 1), 9, 12) if n_l > 1 else np.full(len(x), 6)
            testing.check(np.array_equal(z, want), "%s: every particle has Z = 9 (outer) / 12 (inner) / 6 (single layer)"
                    % tag)
            testing.check(z.mean() == 12.0 - 6.0 / n_l, "%s: mean Z %.4f = 12 - 6/N = %.4f" % (tag, z.mean(), 12.0 - 6.0 / n_l))

        # ---------------------------------------------------------------- hcp, walled
        tag = "hcp walled N=%d" % layers
        a, s, data = make(repo, binary, work, "hcp_walled", "--packing", "hcp", "--layers", str(layers))
        x, g, z, H, phi = common_checks(tag, a, s, binary, work, data)
        sites = hcp_sites(layers, LX, LY)
        x0 = x.copy()
        x0[:, 2] -= x0[:, 2].min() - D / 2.0
        key = lambda p: np.lexsort((p[:, 2], p[:, 1], p[:, 0]))
        same = len(sites) == len(x0) and np.allclose(x0[key(x0)], sites[key(sites)], atol=1e-9, rtol=0)
        testing.check(same, "%s: %d spheres at exactly the %d lattice sites inside the rectangle" % (tag, len(x0), len(sites)))
        phi0 = len(sites) * math.pi * D ** 3 / 6.0 / (LX * LY * D * (1.0 + (layers - 1) * SQ23))
        testing.check(abs(phi - phi0) <= 1e-12 * phi0, "%s: packing fraction %.6f = analytic %.6f (infinite slab %.6f)"
                % (tag, phi, phi0, layers * math.pi / (3.0 * math.sqrt(3.0)) / (1.0 + (layers - 1) * SQ23)))
        inner = (x0[:, 0] > 1.5 * D + D / 2) & (x0[:, 0] < LX - 1.5 * D - D / 2) & \
                (x0[:, 1] > 1.5 * D + D / 2) & (x0[:, 1] < LY - 1.5 * D - D / 2)
        layer = np.round((x0[:, 2] - D / 2.0) / (SQ23 * D)).astype(int)
        want = np.where((layer == 0) | (layer == layers - 1), 9, 12) if layers > 1 else np.full(len(x0), 6)
        testing.check(inner.sum() > 0 and np.array_equal(z[inner], want[inner]),
                "%s: %d interior particles have the slab coordination; whole-sheet mean Z %.4f (slab %.4f)"
                % (tag, inner.sum(), z.mean(), 12.0 - 6.0 / layers))

        # ---------------------------------------------------------------- random, walled
        tag = "random walled N=%d" % layers
        a, s, data = make(repo, binary, work, "random", "--packing", "random", "--layers", str(layers), "--seed", "3")
        x, g, z, H, phi = common_checks(tag, a, s, binary, work, data)
        testing.check(abs(H - layers * D) <= 0.01 * D, "%s: thickness %.4f m within 0.01 d of N d = %.4f m"
                % (tag, H, layers * D))
        testing.check(-g.min() <= 0.005 * D + 1e-6 * D, "%s: largest overlap %.2e m = %.4f d <= 0.005 d"
                % (tag, max(0.0, -g.min()), max(0.0, -g.min()) / D))
        lo, hi = x[:, :2].min(axis=0), x[:, :2].max(axis=0)
        testing.check(np.all(lo >= D / 2 - 0.005 * D) and hi[0] <= LX - D / 2 + 0.005 * D and hi[1] <= LY - D / 2 + 0.005 * D,
                "%s: every sphere inside the %g x %g m rectangle (0.005 d)" % (tag, LX, LY))
        testing.check(0.52 <= phi <= 0.64, "%s: packing fraction %.4f in [0.52, 0.64] (%d particles, %d rounds)"
                % (tag, phi, len(x), len(s.get("rounds", []))))
        rattlers = int(np.sum(z == 0))
        testing.check(z.mean() >= 4.0 and rattlers <= 0.02 * len(x),
                "%s: mean Z %.3f >= 4, %d particles (%.1f %%) without a neighbour <= 2 %%; %.3f bonds per particle"
                % (tag, z.mean(), rattlers, 100.0 * rattlers / len(x), 0.5 * z.mean()))
    finally:
        if not keep:
            shutil.rmtree(work, ignore_errors=True)
    testing.finish()


if __name__ == "__main__":
    sys.exit(main())
