"""Reading and writing ASCII OpenFOAM files: dictionary headers, the internalField of
a vol field, polyMesh lists (points, faces, owner/neighbour, boundary), the
caseParameters dictionary and the forces function object's output; and running an
OpenFOAM command in a case with its output logged."""
import glob
import os
import re
import subprocess
import time

import numpy as np

from . import paths


class CommandError(RuntimeError):
    """An OpenFOAM command that failed; the message names it, its log and the log's tail."""


def run_logged(cmd, case, log, tail=2500):
    """Runs cmd (bash, in the OpenFOAM environment of scripts/openfoam_env.sh) in case with its
    output in case/log; returns the seconds it took, or raises CommandError."""
    t0 = time.time()
    path = os.path.join(case, log)
    with open(path, "w") as f:
        r = subprocess.run(["bash", "-c", f'. "{paths.OPENFOAM_ENV}" && {cmd}'], cwd=case, stdout=f,
                           stderr=subprocess.STDOUT)
    if r.returncode != 0:
        with open(path, errors="replace") as f:
            text = f.read()[-tail:]
        raise CommandError(f"'{cmd}' failed (rc {r.returncode}), see {case}/{log}:\n{text}")
    return time.time() - t0


def cell_centres(case):
    """The cell centres of the case's mesh at time 0 (postProcess writeCellCentres, logged in
    case/log.writeCellCentres), an (n, 3) array."""
    run_logged("postProcess -func writeCellCentres -time 0", case, "log.writeCellCentres")
    return read_internal_field(os.path.join(case, "0", "C"))


def foam_header(cls, obj, loc="system"):
    return ("FoamFile\n{\n    version 2.0;\n    format ascii;\n"
            f"    class {cls};\n    location \"{loc}\";\n    object {obj};\n}}\n\n")


def read_internal_field(path):
    """The internalField of the file at path: an array (n,) or (n, 3); a uniform value as
    one scalar or vector."""
    with open(path) as f:
        text = f.read()
    m = re.search(r"internalField\s+(uniform|nonuniform)\s+", text)
    if not m:
        raise ValueError("%s: no ASCII internalField" % path)
    rest = text[m.end():]
    if m.group(1) == "uniform":
        return np.array([float(v) for v in rest[: rest.index(";")].strip("() \n").split()])
    m2 = re.match(r"List<(\w+)>\s*(\d+)\s*\(", rest)
    n = int(m2.group(2))
    body = rest[m2.end():]
    body = body[: body.index(")\n;")] if m2.group(1) != "scalar" else body[: body.index(")")]
    return np.array(body.replace("(", " ").replace(")", " ").split(), dtype=float).reshape(n, -1).squeeze()


def write_times(case):
    """The case's time folders after 0, in time order."""
    return sorted((d for d in os.listdir(case) if re.fullmatch(r"[0-9.eE+-]+", d) and d != "0"), key=float)


# polyMesh

def read_list(path):
    """Body of an ascii OpenFOAM list file: (header text, count, text after the opening parenthesis)."""
    with open(path) as f:
        text = f.read()
    m = re.search(r"^(\d+)\s*\n\s*\(", text, re.M)
    n = int(m.group(1))
    return text[: m.start()], n, text[m.end():]


def read_points(path):
    head, n, body = read_list(path)
    vals = np.array(body[: body.rindex(")")].replace("(", " ").replace(")", " ").split(), dtype=float)
    return head, vals.reshape(n, 3)


def read_faces(path):
    _, n, body = read_list(path)
    faces = [list(map(int, f.split())) for f in re.findall(r"\d+\(([\d ]+)\)", body)]
    assert len(faces) == n, (len(faces), n)
    return faces


def read_labels(path):
    _, n, body = read_list(path)
    v = np.array(body[: body.index(")")].split(), dtype=int)
    assert len(v) == n
    return v


def read_boundary(path):
    """{patch: (startFace, nFaces)}."""
    with open(path) as f:
        text = f.read()
    out = {}
    for name, body in re.findall(r"\n\s*(\w+)\s*\{([^}]*)\}", text):
        m1, m2 = re.search(r"nFaces\s+(\d+)", body), re.search(r"startFace\s+(\d+)", body)
        if m1 and m2:
            out[name] = (int(m2.group(1)), int(m1.group(1)))
    return out


# case output

def read_case_parameters(case):
    """{name: float} of system/caseParameters."""
    p = {}
    with open(os.path.join(case, "system", "caseParameters")) as f:
        for m in re.finditer(r"^(\w+)\s+([-0-9.eE+]+);", f.read(), re.M):
            p[m.group(1)] = float(m.group(2))
    return p


def read_forces(case):
    """(t, total_x, pressure_x, viscous_x) of the forces function object, sorted, restarts merged:
    a restart's rows (postProcessing/forces/<its start time>/) replace the earlier run's from
    its start time on."""
    files = sorted(glob.glob(os.path.join(case, "postProcessing", "forces", "*", "force*.dat")),
                   key=lambda p: float(os.path.basename(os.path.dirname(p))))
    if not files:
        raise SystemExit(f"no postProcessing/forces/*/force.dat in {case}: has the case run?")
    rows = {}
    for fn in files:
        start = float(os.path.basename(os.path.dirname(fn)))
        rows = {t: r for t, r in rows.items() if t <= start}
        with open(fn) as f:
            for line in f:
                if line.startswith("#") or not line.strip():
                    continue
                v = line.replace("(", " ").replace(")", " ").split()
                rows[float(v[0])] = [float(v[1]), float(v[4]), float(v[7])]
    t = np.array(sorted(rows))
    F = np.array([rows[k] for k in t])
    return t, F[:, 0], F[:, 1], F[:, 2]
