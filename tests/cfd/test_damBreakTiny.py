#!/usr/bin/python3
"""Serial vs parallel (2 ranks) run of tests/cfd/damBreakTiny with iceInterFoam.

Checks (physics against physics, see TOLERANCES below):
  1. water volume sum(alpha*V) is conserved over every time step (serial and parallel);
  2. serial and decomposePar/mpirun -np 2/reconstructPar runs agree at every write time:
     surge-front position, alpha field (volume-weighted L1) and velocity in the water;
  3. the surge front moves as a gravity current should: it advances at every write time,
     and its mean speed is a plausible fraction of Ritter's dry-bed front speed 2*sqrt(g*H0)
     (the inviscid upper bound; experiments run at roughly 2/3 of it).

Usage: test_damBreakTiny.py <ICEFOAM_SOURCE_DIR> <CMAKE_BINARY_DIR> [--keep]
"""
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time

import numpy as np

from icefoam import testing
from icefoam.openfoam import read_internal_field, write_times

# Tolerances. Measured serial/parallel differences are <= 4e-6 (alpha L1, U RMS) and
# < 1e-5 m (front): solver tolerances (1e-9..1e-10) and the decomposition only.
# A 1 % change of g gives front 1.7e-3 m, alpha L1 6.7e-3, U RMS 3.6e-3 at t = 0.2 s,
# so the tolerances sit ~250x above the noise and below a 1 % physical change.
VOLUME_REL_TOL = 1e-6      # max |V(t) - V(0)| / V(0), MULES is conservative to solver tolerance
FRONT_ABS_TOL = 1e-3       # m: serial vs parallel front position (cell size is 5 mm)
ALPHA_L1_TOL = 1e-3        # sum|a_s - a_p| V / sum a_s V
U_REL_TOL = 1e-3           # water-weighted RMS |U_s - U_p| / sqrt(g H0)
RITTER_FRACTION = (0.4, 1.0)   # mean front speed / (2 sqrt(g H0)), 0.08 s .. end

A, H0, G = 0.1, 0.2, 9.81  # column width, height [m], gravity [m/s^2] (setFieldsDict, constant/g)
L_TANK, H_TANK, T_END = 0.5, 0.25, 0.2   # blockMeshDict, controlDict
CASE = "tests/cfd/damBreakTiny"


def sh(cmd, cwd, env, log):
    """Run a bash command with the OpenFOAM env sourced; fail with the log's tail."""
    full = '. "$ICEFOAM_ROOT/scripts/openfoam_env.sh" && ' + cmd
    with open(os.path.join(cwd, log), "w") as f:
        r = subprocess.run(["bash", "-c", full], cwd=cwd, env=env, stdout=f, stderr=subprocess.STDOUT)
    if r.returncode != 0:
        with open(os.path.join(cwd, log)) as f:
            tail = f.read()[-3000:]
        raise RuntimeError(f"'{cmd}' failed in {cwd} (rc {r.returncode}):\n{tail}")


def water_volume_history(case):
    """(time, sum alpha*V) from the waterVolume function object, all time steps."""
    path = os.path.join(case, "postProcessing", "waterVolume", "0", "volFieldValue.dat")
    data = np.loadtxt(path, comments="#")
    return data[:, 0], data[:, 1]


def front_position(alpha, C, dy):
    """x where alpha crosses 0.5 along the bottom cell row (linear interpolation)."""
    row = C[:, 1] < dy
    order = np.argsort(C[row, 0])
    x, a = C[row, 0][order], alpha[row][order]
    wet = np.nonzero(a >= 0.5)[0]
    i = wet.max()
    if i + 1 >= len(x):
        return x[-1]
    return x[i] + (a[i] - 0.5) / (a[i] - a[i + 1]) * (x[i + 1] - x[i])


def main():
    args = [a for a in sys.argv[1:] if not a.startswith("--")]
    keep = "--keep" in sys.argv
    if len(args) != 2:
        sys.exit(__doc__)
    src, build = (os.path.abspath(a) for a in args)
    exe = os.path.join(src, "build", "openfoam", "bin", "iceInterFoam")
    if not os.access(exe, os.X_OK):
        sys.exit(f"FAIL: solver not built: {exe}")

    env = dict(os.environ, ICEFOAM_ROOT=src, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    scratch = os.path.join(build, "tests", "cfd")
    os.makedirs(scratch, exist_ok=True)
    work = tempfile.mkdtemp(prefix="damBreakTiny_", dir=scratch)
    runs = {}
    for name, opts in (("serial", ""), ("parallel", "-np 2")):
        case = os.path.join(work, name)
        shutil.copytree(os.path.join(src, CASE), case)
        t0 = time.time()
        sh(f"./Allclean && ./Allrun {opts}", case, env, "log.Allrun")
        sh("postProcess -func writeCellVolumes -time 0 && postProcess -func writeCellCentres -time 0",
           case, env, "log.postProcess")
        print(f"{name}: ran in {time.time() - t0:.1f} s")
        runs[name] = case

    s, p = runs["serial"], runs["parallel"]
    with open(os.path.join(p, "log.iceInterFoam")) as f:
        testing.check(re.search(r"^nProcs\s*:\s*2\s*$", f.read(), re.M) is not None, "parallel run used 2 ranks")
    V = read_internal_field(os.path.join(s, "0", "V"))
    C = read_internal_field(os.path.join(s, "0", "C"))
    testing.check(np.array_equal(C, read_internal_field(os.path.join(p, "0", "C"))),
          "reconstructed mesh has the serial cell order")
    dy = 2 * C[:, 1].min()      # bottom-row cell height
    uref = np.sqrt(G * H0)

    # 1. volume conservation
    for name, case in runs.items():
        v0 = float(np.sum(read_internal_field(os.path.join(case, "0", "alpha.water")) * V))
        t, vol = water_volume_history(case)
        drift = np.max(np.abs(vol - v0)) / v0
        v_col = A * H0 * V.sum() / (L_TANK * H_TANK)     # column area x 2D thickness
        testing.check(abs(v0 - v_col) / v_col < 1e-9 and drift <= VOLUME_REL_TOL,
              f"{name}: water volume V0 = {v0:.6e} m^3, max |V(t)-V0|/V0 = {drift:.2e}"
              f" over {len(t)} steps (tol {VOLUME_REL_TOL:g})")

    # 2. serial vs parallel at every write time
    times = write_times(s)
    testing.check(times == write_times(p) and times and float(times[-1]) == T_END,
          f"same write times, ending at {T_END} s: {times}")
    fronts = []
    for tn in times:
        a_s = read_internal_field(os.path.join(s, tn, "alpha.water"))
        a_p = read_internal_field(os.path.join(p, tn, "alpha.water"))
        U_s = read_internal_field(os.path.join(s, tn, "U"))
        U_p = read_internal_field(os.path.join(p, tn, "U"))
        xf_s, xf_p = front_position(a_s, C, dy), front_position(a_p, C, dy)
        l1 = np.sum(np.abs(a_s - a_p) * V) / np.sum(a_s * V)
        w = a_s * V
        du = np.sqrt(np.sum(w * np.sum((U_s - U_p) ** 2, axis=1)) / np.sum(w)) / uref
        testing.check(abs(xf_s - xf_p) <= FRONT_ABS_TOL and l1 <= ALPHA_L1_TOL and du <= U_REL_TOL,
              f"t = {tn:5s}: front serial {xf_s:.4f} m, parallel {xf_p:.4f} m (tol {FRONT_ABS_TOL:g});"
              f" alpha L1 {l1:.1e} (tol {ALPHA_L1_TOL:g}); U RMS {du:.1e} (tol {U_REL_TOL:g})")
        fronts.append((float(tn), xf_s))

    # 3. physical plausibility of the surge front
    tf = np.array(fronts)
    testing.check(np.all(np.diff(tf[:, 1]) > 0) and tf[0, 1] > A, f"front advances: {np.round(tf[:, 1], 4).tolist()} m")
    late = tf[tf[:, 0] >= 0.08 - 1e-9]      # after the initial acceleration
    speed = (late[-1, 1] - late[0, 1]) / (late[-1, 0] - late[0, 0])
    ritter = 2 * uref
    lo, hi = RITTER_FRACTION
    testing.check(lo * ritter <= speed <= hi * ritter,
          f"front speed {speed:.3f} m/s = {speed / ritter:.2f} x Ritter 2 sqrt(g H0) = {ritter:.3f} m/s"
          f" (allowed {lo}..{hi})")

    if testing.failures() or keep:
        print(f"cases kept in {work}")
    else:
        shutil.rmtree(work)
    testing.finish()


if __name__ == "__main__":
    main()
