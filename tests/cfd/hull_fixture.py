#!/usr/bin/python3
"""Fixture hull for the CFD tests until scripts/make_hull exists: closed hull-like STL, L=124, B=22, T=7.8, deck z=5.2, bow at x=0 (lofted superellipse sections, transom stern, raked forefoot)."""
import numpy as np, sys
L, B, T, Zd = 124.0, 22.0, 7.8, 5.2
nx, nb, nw = 61, 10, 4
out = sys.argv[1] if len(sys.argv) > 1 else "hull.stl"
def halfb(x):
    s = -x / (0.25 * L)
    if s < 1: return max(B / 2 * (1 - (1 - s) ** 2), 0.15)
    xs = x + 0.85 * L
    if xs < 0: return B / 2 * (0.6 + 0.4 * (1 - (xs / (0.15 * L)) ** 2))
    return B / 2
def draft(x):
    s = -x / (0.2 * L)
    return T * (0.35 + 0.65 * min(s, 1.0) ** 0.5)
def ring(x):
    b, t = halfb(x), draft(x)
    pts = []
    # starboard (y<0): deck centre -> deck edge -> side -> bilge -> keel; then port mirrored
    th = np.linspace(0, np.pi / 2, nb)[::-1]       # keel excluded/included below
    half = [(0.0, Zd), (b, Zd)]
    for z in np.linspace(Zd, 0, nw + 1)[1:]: half.append((b, z))
    for a in np.linspace(0, np.pi / 2, nb)[1:]:
        half.append((b * np.cos(a) ** 0.5, -t * np.sin(a) ** 0.5))
    half[-1] = (0.0, -t)
    port = half
    stbd = [(-y, z) for (y, z) in half[1:-1]][::-1]
    return np.array([(x, y, z) for (y, z) in port + stbd])
xs = np.linspace(-L, 0, nx)
rings = [ring(x) for x in xs]
m = len(rings[0])
tris = []
for i in range(nx - 1):
    a, b = rings[i], rings[i + 1]
    for j in range(m):
        k = (j + 1) % m
        tris.append((a[j], a[k], b[k])); tris.append((a[j], b[k], b[j]))
for r, flip in ((rings[0], True), (rings[-1], False)):
    c = r.mean(axis=0)
    for j in range(m):
        k = (j + 1) % m
        t = (c, r[j], r[k])
        tris.append(t[::-1] if flip else t)
def nrm(t):
    n = np.cross(t[1] - t[0], t[2] - t[0]); l = np.linalg.norm(n); return n / l if l else n
# orient outward: check signed volume
vol = sum(np.dot(t[0], np.cross(t[1], t[2])) for t in tris) / 6
if vol < 0: tris = [t[::-1] for t in tris]; vol = -vol
with open(out, "w") as f:
    f.write("solid hull\n")
    for t in tris:
        n = nrm(t); f.write(f"facet normal {n[0]:g} {n[1]:g} {n[2]:g}\n outer loop\n")
        for p in t: f.write(f"  vertex {p[0]:.6f} {p[1]:.6f} {p[2]:.6f}\n")
        f.write(" endloop\nendfacet\n")
    f.write("endsolid hull\n")
print("volume", vol, "tris", len(tris))
