"""Small helpers for tests that run liggghts-ice on a generated input script."""
import os
import subprocess
import sys
import tempfile

import numpy as np

# A granular SI box; the ice contact model (ice_contact) follows it.
PREAMBLE = """units si
atom_style granular
atom_modify map array
boundary f f f
newton off
communicate single vel yes
processors {procs}
region box block {box} units box
create_box 1 box
neighbor 0.1 bin
neigh_modify delay 0
hard_particles yes
"""

# the paper's ice contact model, shared with the ship cases
ICE_CONTACT_FILE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "cases", "common", "DEM",
                                "in.ice_contact")


def ice_contact(restitution=0.5):
    """The LIGGGHTS lines of the paper's contact model, optionally with another restitution."""
    with open(ICE_CONTACT_FILE) as f:
        text = "".join(l for l in f if not l.startswith("#"))
    return text.replace("coefficientRestitution peratomtypepair 1 0.5",
                        "coefficientRestitution peratomtypepair 1 %g" % restitution)

MPI_ENV = dict(OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
               OMPI_MCA_rmaps_base_oversubscribe="1")


def preamble(box, procs="* * *", restitution=0.5):
    return PREAMBLE.format(box=" ".join(str(b) for b in box), procs=procs) + ice_contact(restitution)


def run(binary, script, nprocs=1, workdir=None, expect_fail=False, timeout=600):
    """Runs the input script; returns (workdir, screen output). Fails loudly."""
    workdir = workdir or tempfile.mkdtemp(prefix="ice_test_")
    with open(os.path.join(workdir, "in.test"), "w") as f:
        f.write(script)
    cmd = ["mpirun", "-np", str(nprocs), os.path.abspath(binary), "-in", "in.test", "-log", "log.test"]
    env = dict(os.environ, **MPI_ENV)
    p = subprocess.run(cmd, cwd=workdir, env=env, capture_output=True, timeout=timeout)
    out = (p.stdout + p.stderr).decode(errors="replace")
    if expect_fail:
        if p.returncode == 0 and "ERROR" not in out:
            fail("expected an error, but the run succeeded:\n" + out[-2000:])
    elif p.returncode != 0 or "ERROR" in out:
        fail("liggghts-ice failed (%s, rc %d) in %s:\n%s" % (" ".join(cmd), p.returncode, workdir, out[-3000:]))
    return workdir, out


def read_dump(path):
    """Reads a text 'dump custom' file: list of (step, {column: array sorted by id})."""
    frames = []
    with open(path) as f:
        lines = f.read().splitlines()
    i = 0
    while i < len(lines):
        if lines[i].startswith("ITEM: TIMESTEP"):
            step = int(lines[i + 1])
            n = int(lines[i + 3])
            cols = lines[i + 8].split()[2:]
            data = np.array([[float(v) for v in l.split()] for l in lines[i + 9:i + 9 + n]]).reshape(n, len(cols))
            data = data[np.argsort(data[:, cols.index("id")])]
            frames.append((step, {c: data[:, k] for k, c in enumerate(cols)}))
            i += 9 + n
        else:
            i += 1
    return frames


def read_table(path):
    """Reads whitespace columns written by 'fix print' (lines starting with # skipped)."""
    return np.loadtxt(path, comments="#", ndmin=2)


FAILURES = []


def check(name, measured, expected, rel_tol):
    err = abs(measured - expected) / abs(expected)
    ok = err <= rel_tol
    print("%-4s %-55s measured %-13.6g expected %-13.6g rel. error %.2e (tol %.1e)"
          % ("ok" if ok else "FAIL", name, measured, expected, err, rel_tol))
    if not ok:
        FAILURES.append(name)


def fail(msg):
    print("FAIL " + msg)
    sys.exit(1)


def finish():
    if FAILURES:
        print("%d check(s) failed: %s" % (len(FAILURES), ", ".join(FAILURES)))
        sys.exit(1)
    print("all checks passed")
