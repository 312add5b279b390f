#!/usr/bin/python3
"""compute fragment/atom: fragment IDs, count, sizes and size histogram of bonded
bodies, identical under mpirun -np 1 and -np 2.

usage: test_fragments.py LIGGGHTS_ICE_BINARY REPO_ROOT [--keep DIR]

Case 'bodies' (run 0 after bonding): in a box periodic in x and y, split into two
subdomains at x = 0 under -np 2 ('processors * 1 1'):
  A  an 8 x 2 x 2 block of touching spheres across x = 0 (the rank boundary), 32 atoms
  B  a chain of 6 across the periodic y boundary
  C  a chain of 5 across the periodic x boundary (which is also a rank boundary)
  D  a 2 x 2 square of 4 atoms, inside one subdomain
  E  three isolated spheres
Atom tags are a random permutation, so the smallest tag of a body is not its first atom.
Expected labels come from an independent graph search in this script (surface gap
<= the bond gap, minimum image), and the counts are also checked against the
construction: 7 fragments, largest 32, mean 50/7, histogram bins 1:3, 3:3, 6:1.

Case 'cut': a 12 x 2 x 2 bonded bar along x (across x = 0) is bonded, then the parts
beyond three known planes are displaced by 0.1 m each (between columns 2|3, 5|6
- at the rank boundary x = 0 - and 9|10). The 4 axial bonds of each cut are then
stretched by 13 % (stress about 1.3e8 Pa >> 3e6 Pa) and break at the next step;
no other bond is loaded. Expected: 4 fragments of 12, 12, 16, 8 atoms, each labelled
by its smallest tag; 92 bonds before, 12 broken, 80 left.

Tolerances: fragment IDs, counts, sizes and histograms are integers and must match
exactly; the mean size to 1e-12 relative. -np 1 and -np 2 must agree exactly
(per-atom IDs and all global values).
"""

import os
import shutil
import subprocess
import sys
import tempfile

import numpy as np

from icefoam import liggghts
from icefoam import testing

D = 0.75
GAP = 0.0075
BOX = (-6.0, 6.0, -4.0, 4.0, 0.0, 3.0)

INPUT_HEAD = """atom_style granular
atom_modify map array
boundary p p f
newton off
communicate single vel yes
units si
processors * 1 1
read_data {data}
neighbor 0.3 bin
neigh_modify delay 0
hard_particles yes
{contact}timestep 1e-5
fix integr all nve/sphere
fix bonds all bond/parallel youngs_modulus 1e9 stiffness_ratio 2.5 tensile_strength 3e6 shear_strength 3e6 gap {gap}
compute frag all fragment/atom bonds
thermo_style custom step atoms f_bonds[1] f_bonds[2] c_frag[1] c_frag[2] c_frag[3] c_frag[4] c_frag[1][1]
thermo 1
thermo_modify norm no
"""

INPUT_REPORT = """variable nb equal f_bonds[1]
variable nbroken equal f_bonds[2]
variable n equal c_frag[1]
variable big equal c_frag[2]
variable mean equal c_frag[3]
variable lab equal c_frag[4]
print "RESULT bonds ${{nb}} broken ${{nbroken}} count ${{n}} largest ${{big}} mean ${{mean}} label ${{lab}}"
variable b loop {nbins}
label hist
variable hn equal c_frag[$b][1]
variable ha equal c_frag[$b][2]
print "HIST $b ${{hn}} ${{ha}}"
next b
jump SELF hist
"""


def write_data(path, x, tags):
    with open(path, "w") as f:
        f.write("test_fragments\n\n%d atoms\n1 atom types\n\n" % len(x))
        f.write("%g %g xlo xhi\n%g %g ylo yhi\n%g %g zlo zhi\n\nAtoms\n\n" % BOX)
        for t, p in zip(tags, x):
            f.write("%d 1 %g 900 %.10g %.10g %.10g\n" % (t, D, p[0], p[1], p[2]))


def wrap(x):
    lo = np.array([BOX[0], BOX[2]])
    L = np.array([BOX[1] - BOX[0], BOX[3] - BOX[2]])
    x = x.copy()
    x[:, :2] = lo + np.mod(x[:, :2] - lo, L)
    return x


def bodies():
    """Returns positions and the body index of each atom."""
    parts = []
    # A: 8 x 2 x 2 block across x = 0
    for i in range(8):
        for j in range(2):
            for k in range(2):
                parts.append(((-2.625 + i * D, -2.8 + j * D, 0.5 + k * D), 0))
    # B: chain of 6 along y across the periodic y boundary (y = +-4)
    for k in range(6):
        parts.append(((-4.5, 4.0 - 2.625 + k * D, 1.0), 1))
    # C: chain of 5 along x across the periodic x boundary (x = +-6)
    for k in range(5):
        parts.append(((6.0 - 1.5 + k * D, 0.0, 1.0), 2))
    # D: 2 x 2 square inside x > 0
    for j in range(2):
        for k in range(2):
            parts.append(((3.0 + j * D, -1.0, 1.0 + k * D), 3))
    # E: isolated spheres
    for p in ((-1.0, 1.0, 2.0), (1.0, 0.5, 2.2), (-3.0, -1.0, 2.5)):
        parts.append((p, 4 + len([q for q in parts if q[1] >= 4])))
    x = wrap(np.array([p for p, _ in parts], dtype=float))
    body = np.array([b for _, b in parts])
    return x, body


def components(x, tags, gap):
    """Independent reference: connected components of 'surface gap <= gap' with
    minimum image in x and y; label = smallest tag."""
    n = len(x)
    L = np.array([BOX[1] - BOX[0], BOX[3] - BOX[2], 0.0])
    dv = x[:, None, :] - x[None, :, :]
    for a in range(2):
        dv[:, :, a] -= L[a] * np.round(dv[:, :, a] / L[a])
    dist = np.sqrt((dv ** 2).sum(axis=2))
    adj = (dist <= D + gap) & ~np.eye(n, dtype=bool)
    label = np.zeros(n, dtype=int)
    for s in range(n):
        if label[s]:
            continue
        stack, members = [s], [s]
        label[s] = -1
        while stack:
            i = stack.pop()
            for j in np.where(adj[i] & (label == 0))[0]:
                label[j] = -1
                stack.append(j)
                members.append(j)
        label[members] = tags[members].min()
    return label


def run(binary, workdir, name, text, np_):
    path = os.path.join(workdir, name + ".in")
    with open(path, "w") as f:
        f.write(text)
    cmd = [binary, "-in", path, "-log", name + ".log"]
    if np_ > 1:
        cmd = ["mpirun", "-np", str(np_), "--oversubscribe"] + cmd
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    res = subprocess.run(cmd, cwd=workdir, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                         universal_newlines=True, timeout=300)
    if res.returncode != 0:
        raise RuntimeError("%s failed:\n%s" % (" ".join(cmd), res.stdout[-4000:]))
    return res.stdout


def parse(stdout, dump_path):
    out = {}
    hist = []
    for line in stdout.splitlines():
        w = line.split()
        if w and w[0] == "RESULT":
            out.update({w[k]: float(w[k + 1]) for k in range(1, len(w), 2)})
        elif w and w[0] == "HIST":
            hist.append((int(w[1]), float(w[2]), float(w[3])))
    out["hist"] = hist
    # last snapshot of the dump
    with open(dump_path) as f:
        lines = f.readlines()
    start = max(k for k, l in enumerate(lines) if l.startswith("ITEM: ATOMS"))
    cols = lines[start].split()[2:]
    rows = np.array([[float(v) for v in l.split()] for l in lines[start + 1:] if l.strip()])
    rows = rows[np.argsort(rows[:, cols.index("id")])]
    out["atoms"] = {c: rows[:, k] for k, c in enumerate(cols)}
    return out


def expected_hist(sizes, nbins=20):
    h = np.zeros((nbins, 2))
    for s in sizes:
        b = min(int(np.floor(np.log2(s))), nbins - 1)
        h[b] += (1, s)
    return h


def check_result(tag, res, tags, ref_label):
    ids = res["atoms"]["id"].astype(int)
    order = np.argsort(tags)
    testing.check(np.array_equal(ids, tags[order]), "%s: dump holds every atom" % tag)
    got = res["atoms"]["c_frag"].astype(int)
    want = ref_label[order]
    testing.check(np.array_equal(got, want), "%s: per-atom fragment ID = smallest tag of its body (exact; %d atoms differ)"
            % (tag, int(np.sum(got != want))))
    labels, sizes = np.unique(ref_label, return_counts=True)
    testing.check(res["count"] == len(labels), "%s: fragment count %g == %d" % (tag, res["count"], len(labels)))
    testing.check(res["largest"] == sizes.max(), "%s: largest fragment %g == %d" % (tag, res["largest"], sizes.max()))
    mean = len(ref_label) / float(len(labels))
    testing.check(abs(res["mean"] - mean) <= 1e-12 * mean, "%s: mean size %.12g == %.12g" % (tag, res["mean"], mean))
    big = labels[sizes == sizes.max()].min()
    testing.check(res["label"] == big, "%s: ID of the largest fragment %g == %d" % (tag, res["label"], big))
    h = expected_hist(sizes)
    got_h = np.array([[hn, ha] for _, hn, ha in res["hist"]])
    testing.check(got_h.shape == h.shape and np.array_equal(got_h, h),
            "%s: size histogram (log2 bins) exact: %s" % (tag, [(b + 1, int(n)) for b, (n, a) in enumerate(h) if n]))


def main():
    if len(sys.argv) < 3:
        print(__doc__)
        return 2
    binary = os.path.abspath(sys.argv[1])
    keep = sys.argv[sys.argv.index("--keep") + 1] if "--keep" in sys.argv else None
    work = keep or tempfile.mkdtemp(prefix="test_fragments_")
    os.makedirs(work, exist_ok=True)
    rng = np.random.RandomState(4)  # tag 1 lies outside the largest bodies
    results = {}
    try:
        # ---------------- case 'bodies'
        x, body = bodies()
        tags = rng.permutation(len(x)) + 1
        write_data(os.path.join(work, "bodies.data"), x, tags)
        ref = components(x, tags, GAP)
        # construction checks of the reference itself
        sizes = sorted(np.unique(ref, return_counts=True)[1].tolist())
        testing.check(sizes == [1, 1, 1, 4, 5, 6, 32], "bodies: reference components are the constructed bodies %s" % sizes)
        a_atoms = body == 0
        testing.check(x[a_atoms, 0].min() < 0.0 < x[a_atoms, 0].max(), "bodies: block A spans the rank boundary x = 0")
        c_atoms = body == 2
        testing.check(x[c_atoms, 0].min() < -5.0 and x[c_atoms, 0].max() > 5.0, "bodies: chain C spans the periodic x seam")
        text = INPUT_HEAD.format(data="bodies.data", gap=GAP, contact=liggghts.ice_contact())
        text += "dump d all custom 1 bodies_{np}.dump id x y z c_frag f_bonds\ndump_modify d sort id\n"
        text += "dump v all custom/vtk 1 bodies_{np}_*.vtk id type x y z radius c_frag f_bonds\n"
        text += "run 0\n" + INPUT_REPORT.format(nbins=20)
        for np_ in (1, 2):
            out = run(binary, work, "bodies_np%d" % np_, text.replace("{np}", str(np_)), np_)
            res = parse(out, os.path.join(work, "bodies_%d.dump" % np_))
            results[("bodies", np_)] = res
            check_result("bodies -np %d" % np_, res, tags, ref)
            vtk = os.path.join(work, "bodies_%d_0.vtk" % np_)
            has = os.path.exists(vtk) and b"c_frag" in open(vtk, "rb").read()
            testing.check(has, "bodies -np %d: dump custom/vtk writes the c_frag field" % np_)

        # ---------------- case 'cut'
        xb = []
        col = []
        for i in range(12):
            for j in range(2):
                for k in range(2):
                    xb.append((-4.125 + i * D, -1.0 + j * D, 0.5 + k * D))
                    col.append(i)
        xb = np.array(xb)
        col = np.array(col)
        tags_b = rng.permutation(len(xb)) + 1
        write_data(os.path.join(work, "cut.data"), xb, tags_b)
        # expected state after the cuts: displace as the input does, then components
        xc = xb.copy()
        for first in (3, 6, 10):
            xc[col >= first, 0] += 0.1
        ref_b = components(xc, tags_b, GAP)
        sizes_b = [int(np.sum(ref_b == l)) for l in sorted(set(ref_b), key=lambda l: xc[ref_b == l, 0].min())]
        testing.check(sizes_b == [12, 12, 16, 8], "cut: reference pieces along x are 12, 12, 16, 8 atoms: %s" % sizes_b)
        testing.check(xb[col == 5, 0].max() < 0.0 < xb[col == 6, 0].min(), "cut: the middle cut lies on the rank boundary x = 0")
        text = INPUT_HEAD.format(data="cut.data", gap=GAP, contact=liggghts.ice_contact())
        text += "run 0\n"
        text += "variable nb0 equal f_bonds[1]\nprint \"BONDS0 ${nb0}\"\n"
        for first in (3, 6, 10):
            xcut = -4.125 + (first - 0.5) * D
            text += "region r%d block %.6f INF INF INF INF INF units box\n" % (first, xcut)
            text += "group g%d region r%d\n" % (first, first)
        for first in (3, 6, 10):
            text += "displace_atoms g%d move 0.1 0 0 units box\n" % first
        text += "dump d all custom 1 cut_{np}.dump id x y z c_frag f_bonds\ndump_modify d sort id\n"
        text += "run 1\n" + INPUT_REPORT.format(nbins=20)
        for np_ in (1, 2):
            out = run(binary, work, "cut_np%d" % np_, text.replace("{np}", str(np_)), np_)
            res = parse(out, os.path.join(work, "cut_%d.dump" % np_))
            nb0 = [float(l.split()[1]) for l in out.splitlines() if l.startswith("BONDS0")]
            results[("cut", np_)] = res
            testing.check(nb0 == [92.0], "cut -np %d: 92 bonds before the cut (%s)" % (np_, nb0))
            testing.check(res["broken"] == 12 and res["bonds"] == 80,
                    "cut -np %d: 12 bonds broken, 80 left (%g, %g)" % (np_, res["broken"], res["bonds"]))
            check_result("cut -np %d" % np_, res, tags_b, ref_b)

        # ---------------- -np 1 == -np 2
        for case in ("bodies", "cut"):
            a, b = results[(case, 1)], results[(case, 2)]
            same = all(a[k] == b[k] for k in ("count", "largest", "mean", "label")) and a["hist"] == b["hist"] \
                and np.array_equal(a["atoms"]["c_frag"], b["atoms"]["c_frag"])
            testing.check(same, "%s: -np 1 and -np 2 give identical IDs, counts, sizes and histograms" % case)
    finally:
        if not keep:
            shutil.rmtree(work, ignore_errors=True)
    testing.finish()


if __name__ == "__main__":
    sys.exit(main())
