#!/usr/bin/python3
"""Hull in calm water: scripts/mesh_hull.py + cases/common/CFD/hullCalmWater + iceInterFoam.

Coarse mesh (h = 4 m, about 5e3 cells, half domain); bounds and measured values in
docs/reference/hull_cfd.md:
  0. mesh_hull refuses an open STL, a hull that does not cross the waterline, a
     domain that does not fit the hull, a double body without the pinned waterline and a
     surface aspect that is no power of 2
     (exit 2, message);
  1. hull at rest (static mesh), REST_T s: the flat free surface stays flat
     (water volume conserved, interface cells stay within one cell of z = 0),
     spurious water velocity below bounds near and far from the hull, and the
     pressure in the water away from the free surface is hydrostatic, p = -rho g z;
  2. 5 kn (ramp RAMP s), END s, solid-body moving mesh: resistance R = -2 F_x > 0,
     of the right order against ITTC-1957 friction (R_F = 0.5 rho V^2 S C_F),
     serial and decomposePar + mpirun -np 2 within SERIAL_PARALLEL_TOL;
  3. steady double body (mesh_hull --double-body, simpleFoam in the ship frame): exactly the
     water cells of the same mesh; converges; Bernoulli p + |U|^2/2 = V^2/2 in the outer flow
     within BERNOULLI_TOL; R_viscous / R_F in VISCOUS_RATIO; serial and np 2 within
     SERIAL_PARALLEL_TOL; transient-only options refused.
  Before 1, run_hull refuses a transient step beyond the stability map's bounds (--max-dt,
  --max-co), before running anything.

Usage: test_hullCalmWater.py <ICEFOAM_SOURCE_DIR> <CMAKE_BINARY_DIR> [--keep]
Hull: scripts/make_hull.py --out hull.stl.
"""
import json
import os
import shutil
import subprocess
import sys
import tempfile

import numpy as np

from icefoam import materials, testing
from icefoam.case import KNOT
from icefoam.hull_cfd import resistance as hull_resistance
from icefoam.hull_cfd import rest_check
from icefoam.hull_cfd import run as hull_run
from icefoam.openfoam import read_internal_field

H = 4.0                      # basic cell size [m] (background 32 m)
REST_T = 10.0                # s, hull at rest
SPEED_KN, RAMP, END, WINDOW = 5.0, 5.0, 15.0, 5.0   # moving run; mean over the last WINDOW s
RHO, G = materials.DEFAULT["rho_water"], materials.DEFAULT["gravity"]

# Tolerances (make_hull hull, h = 4 m; measured values in docs/reference/hull_cfd.md, "Measured"):
# At rest the calm water is an exact discrete equilibrium once no cell straddles z = 0
# (mesh_hull pins the snapped waterline points, scripts/pin_waterline.py), snGrad(rho) is
# uncorrected and the time step stays below ~0.5 sqrt(h/g) (run_hull's default 0.4 sqrt(h/g)):
# measured 6e-14 m/s at 10 s (was 2.1 m/s with the plain snapped mesh). The bounds are physics:
# 1 % of the 5 kn ship speed anywhere in the water, no mixed cells, volume to round-off.
V_SHIP = SPEED_KN * KNOT
VOLUME_REL_TOL = 1e-9        # water volume change / volume at rest (measured 0)
SURFACE_BAND = 1e-6          # mixed cells (0.01 < alpha < 0.99) at rest: none (measured none)
U_FAR_MAX = 0.001 * V_SHIP   # m/s, water > 20 m from the hull at rest (measured 6e-14)
U_NEAR_MAX = 0.01 * V_SHIP   # m/s, water anywhere at rest (measured 6e-14)
P_HYDRO_REL_TOL = 1e-4       # |p - (-rho g z)| / (rho g |z|), water cells with z < -2H and > 20 m from the hull
ITTC_RATIO = (1.0, 10.0)     # R / R_F: friction is a lower bound; form + wave + coarse-mesh pressure on top
VISCOUS_RATIO = (0.5, 2.0)   # R_viscous / R_F (Spalding wall function at y+ ~ 1e4..1e5; measured 0.81)
SERIAL_PARALLEL_TOL = 0.01   # |R_s - R_p| / R_s, means over the last WINDOW s
BERNOULLI_TOL = 0.01        # |p + |U|^2/2 - V^2/2| / (V^2/2), double body, ahead of the bow and beside the hull (measured 0.25 %)


def sh(cmd, cwd, log, env=None, check=True):
    full = '. "$ICEFOAM_ROOT/scripts/openfoam_env.sh" && ' + cmd
    with open(os.path.join(cwd, log), "w") as f:
        r = subprocess.run(["bash", "-c", full], cwd=cwd, env=env, stdout=f, stderr=subprocess.STDOUT)
    out = open(os.path.join(cwd, log)).read()
    if check and r.returncode != 0:
        raise RuntimeError(f"'{cmd}' failed (rc {r.returncode}):\n{out[-3000:]}")
    return r.returncode, out


def write_stl(tris, path):
    with open(path, "w") as f:
        f.write("solid s\n")
        for t in tris:
            f.write("facet normal 0 0 0\n outer loop\n")
            for p in t:
                f.write("  vertex %.6f %.6f %.6f\n" % tuple(p))
            f.write(" endloop\nendfacet\n")
        f.write("endsolid s\n")


def main():
    root = os.path.abspath(sys.argv[1])
    keep = "--keep" in sys.argv
    env = dict(os.environ, ICEFOAM_ROOT=root, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    work = tempfile.mkdtemp(prefix="hullCalmWater_")
    try:
        stl = os.path.join(work, "hull.stl")
        subprocess.run([os.path.join(root, "scripts", "make_hull.py"), "--out", stl], check=True)
        mesh = [os.path.join(root, "scripts", "mesh_hull.py")]
        runh = [os.path.join(root, "scripts", "run_hull.py")]

        # 0. error handling
        tris = []
        with open(stl) as f:
            pts = [tuple(map(float, l.split()[1:4])) for l in f if l.strip().startswith("vertex")]
        tris = [pts[i:i + 3] for i in range(0, len(pts), 3)]
        write_stl(tris[:-3], os.path.join(work, "open.stl"))
        write_stl([[(p[0], p[1], p[2] - 50) for p in t] for t in tris], os.path.join(work, "sunk.stl"))
        for name, args, expect in (
                ("open STL", ["--stl", os.path.join(work, "open.stl")], "open edges"),
                ("hull below the waterline", ["--stl", os.path.join(work, "sunk.stl")], "waterline"),
                ("domain too short ahead", ["--stl", stl, "--upstream", "0.05"], "does not fit"),
                ("a double body without the pinned waterline", ["--stl", stl, "--double-body", "--no-pin"],
                 "needs the pinned waterline"),
                ("a surface aspect that is no power of 2", ["--stl", stl, "--surface-aspect", "3"], "power of 2")):
            r = subprocess.run(mesh + args + ["--cell-size", str(H), "--case", os.path.join(work, "bad"),
                                              "--check-only"], capture_output=True, text=True)
            testing.check(r.returncode == 2 and expect in r.stderr, f"mesh_hull rejects {name}: rc {r.returncode}, "
                  f"'{r.stderr.strip()[:120]}'")

        # mesh
        case = os.path.join(work, "h4")
        subprocess.run(mesh + ["--stl", stl, "--cell-size", str(H), "--case", case], check=True, env=env)
        info = json.load(open(os.path.join(case, "meshInfo.json")))
        testing.check(info["checkMesh_ok"], f"checkMesh OK, {info['cells']} cells")
        # the stability map's bounds on the transient's step (docs/validation/stability_map.md)
        too_long = 1.01 * hull_run.MAX_DT_FACTOR * (H / materials.DEFAULT["gravity"]) ** 0.5
        for option, value, expect in (("--max-dt", "%.4g" % too_long, "sqrt(h/g)"),
                                      ("--max-co", "%g" % (1.01 * hull_run.MAX_COURANT), "--max-co")):
            r = subprocess.run(runh + ["--case", case, "--speed-kn", "5", option, value], capture_output=True,
                               text=True, env=env)
            testing.check(r.returncode == 2 and expect in r.stderr and "stability map" in r.stderr
                          and not os.path.exists(os.path.join(case, "log.iceInterFoam")),
                          f"run_hull refuses {option} {value} beyond the stability map, before running: rc "
                          f"{r.returncode}, {r.stderr.strip()[-300:]}")

        # 1. at rest
        subprocess.run(runh + ["--case", case, "--speed-kn", "0", "--end", str(REST_T)], check=True, env=env)
        rest = rest_check.analyse(case, "%g" % REST_T)
        n_water = int((read_internal_field(os.path.join(case, "0", "C"))[:, 2] < 0).sum())   # for the double body
        dv = rest["volume_rel_change"]
        testing.check(dv < VOLUME_REL_TOL, f"at rest: water volume change {dv:.2e} < {VOLUME_REL_TOL:g}")
        testing.check(rest["mixed_zmax"] < SURFACE_BAND, f"at rest: {rest['mixed_cells']} mixed cells, up to "
                      f"|z| = {rest['mixed_zmax']:.2f} m (< {SURFACE_BAND:g} m: the surface stays on the z = 0 faces)")
        testing.check(rest["u_far_max"] < U_FAR_MAX, f"at rest {REST_T:g} s: max |U| in water > 20 m from hull "
                      f"{rest['u_far_max']:.2e} m/s < {U_FAR_MAX:g}")
        testing.check(rest["u_water_max"] < U_NEAR_MAX, f"at rest {REST_T:g} s: max |U| in water "
                      f"{rest['u_water_max']:.3f} m/s < {U_NEAR_MAX:g} (rms {rest['u_water_rms']:.3f})")
        err = rest["p_hydro_err"]
        testing.check(err < P_HYDRO_REL_TOL, f"at rest: hydrostatic p = -rho g z within {err:.2e} < "
                      f"{P_HYDRO_REL_TOL:g} (water cells deeper than 2h and > 20 m from the hull)")

        # 2. moving, serial and parallel
        res = {}
        for np_ in (1, 2):
            subprocess.run(runh + ["--case", case, "--speed-kn", str(SPEED_KN), "--ramp", str(RAMP),
                                   "--end", str(END), "--max-co", "0.5", "--np", str(np_), "--no-reconstruct"],
                           check=True, env=env)
            res[np_] = hull_resistance.resistance(case, WINDOW)
            res[np_]["run"] = json.load(open(os.path.join(case, "runInfo.json")))
            if np_ == 1:
                subprocess.run([os.path.join(root, "scripts", "plot_hull_resistance.py"), "--case", case, "--ittc",
                                "--window", str(WINDOW), "--out", os.path.join(work, "resistance.png")],
                               check=True, env=env)
        V = SPEED_KN * KNOT
        RF, CF, Re = hull_resistance.ittc(V, info.get("waterline_length", info["hull_length"]), info["wetted_area_full"], RHO)
        Rs, Rp = res[1]["mean"], res[2]["mean"]
        print(f"INFO R serial {Rs / 1e3:.2f} kN (pressure {res[1]['mean_p'] / 1e3:.2f}, viscous "
              f"{res[1]['mean_v'] / 1e3:.2f}), parallel {Rp / 1e3:.2f} kN, ITTC-57 R_F {RF / 1e3:.2f} kN "
              f"(S {info['wetted_area_full']:.0f} m2, Re {Re:.3g}); wall s per simulated s: serial "
              f"{res[1]['run']['wall_s_per_sim_s']}, np 2 {res[2]['run']['wall_s_per_sim_s']}")
        testing.check(ITTC_RATIO[0] < Rs / RF < ITTC_RATIO[1], f"R / R_F = {Rs / RF:.2f} in {ITTC_RATIO}")
        testing.check(VISCOUS_RATIO[0] < res[1]["mean_v"] / RF < VISCOUS_RATIO[1],
              f"R_viscous / R_F = {res[1]['mean_v'] / RF:.2f} in {VISCOUS_RATIO}")
        d = abs(Rs - Rp) / abs(Rs)
        testing.check(d < SERIAL_PARALLEL_TOL, f"serial vs np 2: {d * 100:.2f} % < {SERIAL_PARALLEL_TOL * 100:g} %")

        # 3. steady double body on the same mesh's water cells
        dbcase = os.path.join(work, "h4db")
        subprocess.run(mesh + ["--stl", stl, "--cell-size", str(H), "--case", dbcase, "--double-body"],
                       check=True, env=env)
        dbinfo = json.load(open(os.path.join(dbcase, "meshInfo.json")))
        testing.check(dbinfo["cells"] == n_water and dbinfo["checkMesh_ok"] and dbinfo["waterplane_faces"] > 0,
              f"double body: {dbinfo['cells']} cells = the {n_water} water cells of the VOF mesh, "
              f"{dbinfo['waterplane_faces']} waterplane faces, checkMesh OK")
        r = subprocess.run(runh + ["--case", dbcase, "--ramp", "10"], capture_output=True, text=True, env=env)
        testing.check(r.returncode != 0 and "are for the transient" in r.stderr,
              f"run_hull refuses --ramp on the double-body case: rc {r.returncode}")
        steady = {}
        for np_ in (1, 2):
            r = subprocess.run(runh + ["--case", dbcase, "--speed-kn", str(SPEED_KN), "--np", str(np_)],
                               capture_output=True, text=True, env=env)
            print(r.stdout.strip())
            steady[np_] = json.load(open(os.path.join(dbcase, "runInfo.json")))
            testing.check(r.returncode == 0, f"double body np {np_} converges: stopped by {steady[np_]['stopped_by']} "
                  f"after {steady[np_]['steps']} iterations, {steady[np_]['solver_wall_s']:.1f} s")
        Rs, Rp = steady[1]["R"], steady[2]["R"]
        d = abs(Rs - Rp) / abs(Rs)
        testing.check(d < SERIAL_PARALLEL_TOL, f"double body serial vs np 2: {Rs / 1e3:.2f} / {Rp / 1e3:.2f} kN, "
              f"{d * 100:.2f} % < {SERIAL_PARALLEL_TOL * 100:g} %")
        testing.check(VISCOUS_RATIO[0] < steady[2]["R_viscous"] / RF < VISCOUS_RATIO[1],
              f"double body R_viscous / R_F = {steady[2]['R_viscous'] / RF:.2f} in {VISCOUS_RATIO}")
        # Bernoulli in the outer (irrotational) flow: ahead of the bow and beside the hull
        sh("postProcess -func writeCellCentres -time 0", dbcase, "log.C", env)
        Cd = read_internal_field(os.path.join(dbcase, "0", "C"))
        last = max((d for d in os.listdir(dbcase) if d.isdigit() and int(d) > 0), key=int)
        Ud, pd = (read_internal_field(os.path.join(dbcase, last, f)) for f in ("U", "p"))
        q = 0.5 * V ** 2
        lo, hi = info["hull_bbox"]
        outer = (Cd[:, 0] > hi[0] + 5) | ((Cd[:, 1] > hi[1] + 20) & (Cd[:, 0] > lo[0]) & (Cd[:, 0] < hi[0]))
        dev = np.abs(pd[outer] + 0.5 * np.sum(Ud[outer] ** 2, axis=1) - q) / q
        testing.check(dev.max() < BERNOULLI_TOL, f"double body: Bernoulli p + |U|^2/2 = V^2/2 within {dev.max():.2e} "
              f"< {BERNOULLI_TOL:g} of V^2/2 ({outer.sum()} outer cells)")
    finally:
        if keep:
            print("kept", work)
        else:
            shutil.rmtree(work, ignore_errors=True)
    testing.finish()


if __name__ == "__main__":
    main()
