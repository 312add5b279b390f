#!/usr/bin/python3
"""Parametric hull (scripts/make_hull, scripts/pylib/hull.py): the STL it writes is
closed and outward oriented, and L, B, T and the stem, waterline entrance and
flare angles measured back from the triangles alone match the inputs, for the
paper's hull (Ni et al. 2020, Table 1) and for a second, different parameter set;
the displaced volume agrees between the divergence theorem, two slice sums and
the continuum formula of the construction; a mesh with one triangle removed is
rejected with a message naming the file; the measurement code itself is checked
on a hand-built planar-bow polyhedron with exactly known angles.

Usage: test_hull.py REPO_ROOT [LIGGGHTS_BINARY]   (/usr/bin/python3 with numpy; about 10 s)
With LIGGGHTS_BINARY (e.g. build/bin/liggghts-ice) it also loads the default STL with
'fix mesh/surface/stress' + 'fix wall/gran ... mesh' for one step and requires no mesh warning.

Tolerances: lengths 0.5 % (the construction is exact, so measured L, B, T agree
to round-off); angles 1 deg: the facets are chords of a curved surface, so a
measured tangent angle carries a discretisation error of order h x curvature
(0.05-0.15 deg seen at h = 0.5-2 m) plus the bias of the local least-squares
fits (< 0.05 deg); 1 deg is ten times that and still half the rounding unit of
the integer degrees in Table 1.  Volumes 1 % (seen: < 0.01 %)."""

import math
import os
import shutil
import subprocess
import sys
import tempfile
import time

import numpy as np

from icefoam import hull, liggghts, paths, testing
from icefoam import stl as stl_io

PY = paths.PYTHON
MAKE_HULL = os.path.join(paths.SCRIPTS, "make_hull.py")


def continuum_volume(p):
    """Displaced volume of the construction itself (docs/reference/hull.md), integrated by hand:
    bow waterplane area B Lb (1/2 + a/12) at every height, middle body B (x_shoulder(z) - x_stern),
    stern of vertical sides y = (B/2)(1 - k xi^2) over a bottom z_b = -T + c xi^2."""
    B, T, Lb, a, tp = p.breadth, p.draught, p.bow_length, p.hermite_a, p.tan_stem
    v_bow = B * Lb * (0.5 + a / 12.0) * T
    v_mid = B * (T * (-Lb - p.x_stern) - T * T / (2.0 * tp))
    k, c = 1.0 - p.transom_breadth_ratio, T - p.transom_immersion
    v_stern = B * p.stern_length * (T - c / 3.0 - k * T / 3.0 + k * c / 5.0)
    return v_bow + v_mid + v_stern


def check_hull(label, args, kw, workdir):
    stl = os.path.join(workdir, label + ".stl")
    t0 = time.time()
    r = subprocess.run([PY, MAKE_HULL, "--out", stl] + args, capture_output=True, text=True, timeout=300)
    testing.check(r.returncode == 0 and "bow length" in r.stdout and "displaced volume" in r.stdout
           and "wetted surface" in r.stdout,
           "%s: make_hull exits 0 and reports the bow length, volume and wetted area" % label, (r.stdout + r.stderr)[-800:] if r.returncode else "")
    if r.returncode:
        return
    tris = stl_io.read_stl(stl)
    topo = stl_io.check_closed(tris, stl)
    testing.check(topo["euler_characteristic"] == 2, "%s: closed, every edge shared by two oppositely oriented triangles, Euler characteristic 2"
           % label, str(topo))
    vol = stl_io.check_outward(tris, stl)
    testing.check(vol > 0, "%s: outward (signed volume > 0)" % label, "%.1f m^3" % vol)
    amin, asp, _ = hull.triangle_quality(tris)
    testing.check(amin > 5.0 and asp < 50.0, "%s: triangles well shaped for LIGGGHTS (smallest angle > 5 deg > its 0.5 deg soft limit, "
           "aspect ratio < 50)" % label, "min angle %.2f deg, aspect %.2f" % (amin, asp))

    p = hull.HullParams(**kw)
    h = p.resolution
    m = hull.measure_all(tris)
    for key, want in (("L", p.length), ("B", p.breadth), ("T", p.draught), ("depth", p.depth)):
        testing.check_within("%s: %s" % (label, key), m[key], want, 0.005 * want)
    testing.check_within("%s: stem angle" % label, m["stem_angle"], p.stem_angle, 1.0)
    testing.check_within("%s: waterline entrance angle" % label, m["waterline_angle"], p.waterline_angle, 1.0)
    testing.check_within("%s: flare angle (frame at half the bow length, x = %.2f m)" % (label, m["flare_station_x"]),
          m["flare_angle"], p.flare_angle, 1.0)
    testing.check_within("%s: bow length vs the construction (one resolution step)" % label, m["bow_length"], p.bow_length, h)
    testing.check_within("%s: stem at the waterline at x = 0" % label, m["x_max"] - (p.depth - p.draught) / p.tan_stem, 0.0, 1e-6)

    v_div = m["displaced_volume"]
    v_z = hull.volume_by_slices(tris, 2, n=200)
    v_x = hull.volume_by_slices(tris, 0, n=400)
    v_c = continuum_volume(p)
    testing.check_within("%s: displaced volume, divergence theorem vs waterplane-area sum (rel.)" % label, v_div / v_z, 1.0, 0.01)
    testing.check_within("%s: displaced volume, divergence theorem vs transverse-section sum (rel.)" % label,
          v_div / v_x, 1.0, 0.01)
    testing.check_within("%s: displaced volume vs the construction's continuum formula (rel.)" % label, v_div / v_c, 1.0, 0.01)
    testing.check(0 < m["wetted_area"] < hull.hydrostatics(tris, z_wl=1e9)["wetted_area"],
           "%s: wetted area positive and below the total surface" % label)
    print("     %s: %d triangles, V = %.1f (div) %.1f (z-slices) %.1f (x-sections) %.1f (continuum) m^3, "
          "S_wet = %.1f m^2, %.1f s" % (label, len(tris), v_div, v_z, v_x, v_c, m["wetted_area"], time.time() - t0))
    return stl, tris


def planar_bow_box(phi, alpha, b=5.0, t=3.0, d=2.0, lx=40.0):
    """Convex polyhedron with a planar wedge bow: stem x = z / tan(phi); bow planes through the stem
    with waterline half angle alpha; sides y = +-b; bottom z = -t, deck z = d, transom x = -lx.
    Its frame angle (from the vertical) is atan(tan(alpha) / tan(phi)) everywhere on the bow."""
    tp, ta = math.tan(math.radians(phi)), math.tan(math.radians(alpha))
    S0, S1 = (-t / tp, 0, -t), (d / tp, 0, d)
    Q = lambda sgn, z: (z / tp - b / ta, sgn * b, z)  # noqa: E731
    A = lambda sgn, z: (-lx, sgn * b, z)  # noqa: E731
    faces = [[S0, S1, Q(1, d), Q(1, -t)], [S0, S1, Q(-1, d), Q(-1, -t)],
             [Q(1, -t), Q(1, d), A(1, d), A(1, -t)], [Q(-1, -t), Q(-1, d), A(-1, d), A(-1, -t)],
             [S0, Q(1, -t), A(1, -t), A(-1, -t), Q(-1, -t)], [S1, Q(1, d), A(1, d), A(-1, d), Q(-1, d)],
             [A(1, -t), A(1, d), A(-1, d), A(-1, -t)]]
    tris = []
    for f in faces:
        f = np.array(f, float)
        for i in range(1, len(f) - 1):
            tris.append([f[0], f[i], f[i + 1]])
    tris = np.array(tris)
    c = tris.reshape(-1, 3).mean(axis=0)
    n = np.cross(tris[:, 1] - tris[:, 0], tris[:, 2] - tris[:, 0])
    flip = np.einsum("ij,ij->i", n, tris.mean(axis=1) - c) < 0
    tris[flip] = tris[flip][:, ::-1]
    return tris


LIGGGHTS_INPUT = """units si
atom_style granular
atom_modify map array sort 0 0.0
boundary f f f
newton off
communicate single vel yes
region box block -140 20 -30 30 -15 15 units box
create_box 1 box
neighbor 0.1 bin
neigh_modify delay 0
hard_particles yes
{contact}fix hull all mesh/surface/stress file {stl} type 1
fix wall all wall/gran model hertz tangential history mesh n_meshes 1 meshes hull
timestep 1e-4
create_atoms 1 single 5 0 10 units box
set group all diameter 0.75 density 900
fix integ all nve/sphere
run 1
"""


def check_liggghts(binary, stl, ntri, workdir):
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    r = subprocess.run([binary, "-log", "none"], input=LIGGGHTS_INPUT.format(stl=stl, contact=liggghts.ice_contact()), capture_output=True,
                       text=True, env=env, cwd=workdir, timeout=300)
    out = r.stdout + r.stderr
    ok = (r.returncode == 0 and "mesh hull containing %d triangle(s) successful" % ntri in out
          and "WARNING" not in out and "ERROR" not in out)
    testing.check(ok, "LIGGGHTS loads the STL as a mesh wall with no warning", "" if ok else out[-1500:])


def main():
    workdir = tempfile.mkdtemp(prefix="hull_test_")
    t_start = time.time()

    r = subprocess.run([PY, MAKE_HULL, "--help"], capture_output=True, text=True, timeout=60)
    testing.check(r.returncode == 0 and "--flare-angle" in r.stdout and "--resolution" in r.stdout, "make_hull --help")
    r = subprocess.run([PY, MAKE_HULL, "--out", os.path.join(workdir, "x.stl"), "--depth", "5"],
                       capture_output=True, text=True, timeout=60)
    testing.check(r.returncode != 0 and "depth" in r.stderr and "Traceback" not in r.stderr,
           "infeasible input (depth below the draught) gives a clear error", r.stderr.strip())

    # measurement code on a polyhedron with exactly known angles (independent of the generator)
    for phi, alpha in ((20.0, 34.0), (30.0, 25.0)):
        box = planar_bow_box(phi, alpha)
        stl_io.check_closed(box, "planar-bow box")
        stl_io.check_outward(box, "planar-bow box")
        testing.check_within("planar-bow box %g/%g: stem angle" % (phi, alpha), hull.measure_stem_angle(box), phi, 1e-6)
        testing.check_within("planar-bow box %g/%g: waterline angle" % (phi, alpha), hull.measure_waterline_angle(box),
              alpha, 1e-6)
        frame = math.degrees(math.atan(math.tan(math.radians(alpha)) / math.tan(math.radians(phi))))
        testing.check_within("planar-bow box %g/%g: frame angle of a plane = atan(tan a / tan phi)" % (phi, alpha),
              hull.measure_flare_angle(box)[0], frame, 1e-6)
        testing.check_within("planar-bow box %g/%g: bow length b / tan(alpha)" % (phi, alpha), hull.measure_bow_length(box),
              5.0 / math.tan(math.radians(alpha)), 1e-9)
        hs = hull.hydrostatics(box)
        v_exact = 10.0 * 3.0 * (40.0 - 5.0 / math.tan(math.radians(alpha)) / 2.0) - \
            10.0 * 3.0 * 3.0 / (2.0 * math.tan(math.radians(phi)))
        testing.check_within("planar-bow box %g/%g: displaced volume (rel.)" % (phi, alpha), hs["displaced_volume"] / v_exact,
              1.0, 1e-9)

    # the paper's hull (defaults) and a second, different parameter set
    res = check_hull("default", [], {}, workdir)
    kw2 = dict(length=100.0, breadth=18.0, draught=6.0, depth=11.0, stem_angle=25.0, waterline_angle=30.0,
               flare_angle=45.0, resolution=0.8)
    args2 = ["--length", "100", "--breadth", "18", "--draught", "6", "--depth", "11", "--stem-angle", "25",
             "--waterline-angle", "30", "--flare-angle", "45", "--resolution", "0.8"]
    check_hull("second", args2, kw2, workdir)
    # a low deck (freeboard 0.5 m, under the stem-angle measurement's +-1 m window)
    check_hull("low deck", ["--depth", "8.3"], dict(depth=8.3), workdir)

    # a deliberately broken mesh is rejected, naming the file
    if res:
        stl, tris = res
        opened = os.path.join(workdir, "opened.stl")
        stl_io.write_stl(opened, np.delete(tris, 1234, axis=0))
        try:
            stl_io.check_closed(stl_io.read_stl(opened), opened)
            msg = ""
        except stl_io.MeshError as e:
            msg = str(e)
        testing.check(opened in msg and "3 open edges" in msg,
               "one triangle removed: rejected, message names the file and 3 open edges", msg)
        flipped = tris.copy()
        flipped[77] = flipped[77][::-1]
        try:
            stl_io.check_closed(flipped, "flipped.stl")
            msg = ""
        except stl_io.MeshError as e:
            msg = str(e)
        testing.check("flipped.stl" in msg and "3 edges whose two triangles are inconsistently oriented" in msg,
               "one triangle flipped: rejected (3 inconsistently oriented edges)", msg)
        try:
            stl_io.check_outward(tris[:, ::-1], "inward.stl")
            msg = ""
        except stl_io.MeshError as e:
            msg = str(e)
        testing.check("inward.stl" in msg and "inward" in msg, "all triangles reversed: rejected as inward", msg)

    if res and len(sys.argv) > 2:
        check_liggghts(sys.argv[2], res[0], len(res[1]), workdir)

    print("%.1f s" % (time.time() - t_start))
    if not testing.failures():
        shutil.rmtree(workdir, ignore_errors=True)
    testing.finish()


if __name__ == "__main__":
    main()
