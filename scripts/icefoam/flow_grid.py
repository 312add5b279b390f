"""The coupling grid file: a fluid field on a regular grid in the ship's frame, read by
`fix fluid/force frozen_flow` (coupling/src/grid_field.cpp). Format and meaning:
docs/reference/flow_grid.md. This module writes, reads and checks such files; the
OpenFOAM side that fills one from a double-body solution is icefoam.hull_cfd.sample.
read_snapshot reads a live snapshot (format version 2, written by iceInterFoam, set up by
icefoam.hull_cfd.live); column_surface gives its free surface per column."""
import glob
import hashlib
import math
import os

import numpy as np

MAGIC = "# icefoam flow grid 1"
COLUMNS = ("ux", "uy", "uz", "gx", "gy", "gz")


class FlowGridError(Exception):
    pass


def file_sha256(path):
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()


def write(path, origin, spacing, values, speed, hull_sha256, mirror_y, surface=0.0, comment=""):
    """values: array (nz, ny, nx, 6) of ux uy uz gx gy gz (NaN where there is no water);
    the rows go x fastest, then y, then z, as the C++ reader expects."""
    values = np.asarray(values, dtype=float)
    nz, ny, nx, nc = values.shape
    if nc != len(COLUMNS):
        raise FlowGridError("values need %d columns (%s), got %d" % (len(COLUMNS), " ".join(COLUMNS), nc))
    with open(path, "w") as f:
        f.write(MAGIC + "\n")
        for line in comment.splitlines():
            f.write("# %s\n" % line)
        f.write("speed %r\n" % float(speed))
        f.write("hull_sha256 %s\n" % hull_sha256)
        f.write("surface %r\n" % float(surface))
        f.write("mirror_y %d\n" % (1 if mirror_y else 0))
        f.write("origin %r %r %r\n" % tuple(float(v) for v in origin))
        f.write("spacing %r %r %r\n" % tuple(float(v) for v in spacing))
        f.write("counts %d %d %d\n" % (nx, ny, nz))
        f.write("columns %s\n" % " ".join(COLUMNS))
        f.write("data\n")
        np.savetxt(f, values.reshape(-1, nc), fmt="%.9g")


def _header(f, path):
    """Reads the header lines of the open file f up to 'data': a dict of word lists."""
    first = f.readline().rstrip("\n")
    if first != MAGIC:
        raise FlowGridError("%s: not a flow grid file (first line %r, expected %r)" % (path, first, MAGIC))
    header = {}
    for line in f:
        words = line.split()
        if words == ["data"]:
            return header
        if words and not line.startswith("#"):
            header[words[0]] = words[1:]
    raise FlowGridError("%s: no 'data' line" % path)


def read_header(path):
    """The header without the data (speed and hull_sha256 parsed): enough for check_matches."""
    with open(path) as f:
        header = _header(f, path)
    try:
        return dict(header, speed=float(header["speed"][0]), hull_sha256=header["hull_sha256"][0])
    except (KeyError, IndexError, ValueError):
        raise FlowGridError("%s: the header lacks a valid 'speed' or 'hull_sha256' line" % path)


def read(path):
    """Returns a dict: speed, hull_sha256, surface, mirror_y, origin, spacing, counts
    (nx, ny, nz) and values (nz, ny, nx, 6)."""
    with open(path) as f:
        header = _header(f, path)
        data = np.loadtxt(f, ndmin=2)
    nx, ny, nz = (int(v) for v in header["counts"])
    if data.shape != (nx * ny * nz, len(COLUMNS)):
        raise FlowGridError("%s: %d x %d numbers after 'data', expected %d x %d" % (
            path, data.shape[0], data.shape[1], nx * ny * nz, len(COLUMNS)))
    return dict(speed=float(header["speed"][0]), hull_sha256=header["hull_sha256"][0],
                surface=float(header["surface"][0]), mirror_y=header["mirror_y"][0] == "1",
                origin=[float(v) for v in header["origin"]], spacing=[float(v) for v in header["spacing"]],
                counts=(nx, ny, nz), values=data.reshape(nz, ny, nx, len(COLUMNS)))


MAGIC_LIVE = "# icefoam flow grid 2"
DONE, FAILED = "done", "failed"   # the markers of a fluid run that ended, normally or not


def snapshot_path(folder, k):
    """Snapshot k of a live folder (as coupling::snapshotPath names it)."""
    return os.path.join(folder, "snapshot_%06d.bin" % k)


def snapshot_paths(folder):
    """The snapshots in a live folder, in the order written."""
    return sorted(glob.glob(os.path.join(folder, "snapshot_*.bin")))
COLUMNS_LIVE = COLUMNS + ("alpha",)


def read_snapshot(path):
    """A live snapshot (version 2): a dict with time, speed, hull_sha256, mirror_y, origin,
    spacing, counts (nx, ny, nz), comments (the '#' lines after the first, without '# ') and
    values, an array (nz, ny, nx, 7) of float (ux uy uz gx gy gz alpha; NaN where no fluid cell
    holds the node)."""
    with open(path, "rb") as f:
        blob = f.read()
    lines, pos = [], 0
    while True:
        end = blob.find(b"\n", pos)
        if end < 0:
            raise FlowGridError("%s: no 'data float32' line" % path)
        line = blob[pos:end].decode("ascii", errors="replace")
        pos = end + 1
        if not lines and line != MAGIC_LIVE:
            raise FlowGridError("%s: not a live snapshot (first line %r, expected %r)" % (path, line, MAGIC_LIVE))
        lines.append(line)
        if line == "data float32":
            break
    header = {}
    comments = []
    for line in lines[1:-1]:
        if line.startswith("#"):
            comments.append(line[2:] if line.startswith("# ") else line[1:])
        elif line.split():
            header[line.split()[0]] = line.split()[1:]
    try:
        nx, ny, nz = (int(v) for v in header["counts"])
        out = dict(time=float(header["time"][0]), speed=float(header["speed"][0]),
                   hull_sha256=header["hull_sha256"][0], mirror_y=header["mirror_y"][0] == "1",
                   origin=[float(v) for v in header["origin"]], spacing=[float(v) for v in header["spacing"]],
                   counts=(nx, ny, nz), comments=comments)
    except (KeyError, IndexError, ValueError) as e:
        raise FlowGridError("%s: bad or missing header line (%s)" % (path, e))
    if tuple(header.get("columns", ())) != COLUMNS_LIVE:
        raise FlowGridError("%s: columns %s, expected %s" % (path, " ".join(header.get("columns", [])),
                                                            " ".join(COLUMNS_LIVE)))
    n = nx * ny * nz * len(COLUMNS_LIVE)
    if len(blob) - pos != 4 * n:
        raise FlowGridError("%s: %d bytes after 'data float32', expected %d (%d x %d x %d nodes, 7 float32 each)"
                            % (path, len(blob) - pos, 4 * n, nx, ny, nz))
    out["values"] = np.frombuffer(blob, dtype="<f4", count=n, offset=pos).astype(float).reshape(
        nz, ny, nx, len(COLUMNS_LIVE))
    return out


def column_surface(grid):
    """The free surface per column (ny, nx) of a live snapshot, as the DEM takes it:
    eta = z_0 + integral of alpha dz over the column (trapezoid rule over the nodes, alpha = 1
    below the bottom node); NaN for a column with a NaN node (the hull)."""
    alpha = grid["values"][..., 6]
    dz = grid["spacing"][2]
    eta = grid["origin"][2] + dz * (alpha.sum(axis=0) - 0.5 * (alpha[0] + alpha[-1]))
    return np.where(np.isfinite(alpha).all(axis=0), eta, np.nan)


def node_coordinates(grid):
    """The node coordinates (x, y, z) as 1-D arrays."""
    return [grid["origin"][a] + grid["spacing"][a] * np.arange(grid["counts"][a]) for a in range(3)]


def face_speeds(grid):
    """Largest earth-frame |u| on each outer face of the grid: front (x max), aft (x min),
    side (y max), near side (y min, a full grid only: a half grid's y = 0 is its mirror plane)
    and bottom; the top layer is the surface, no face."""
    speed = np.linalg.norm(grid["values"][..., :3], axis=-1)
    faces = dict(front=speed[:, :, -1], aft=speed[:, :, 0], side=speed[:, -1], bottom=speed[0])
    if not grid["mirror_y"]:
        faces["near side"] = speed[:, 0]
    return {k: float(np.nanmax(v)) if np.isfinite(v).any() else 0.0 for k, v in faces.items()}


# the faces through which undisturbed ice enters the grid, where the water should be at rest;
# not the aft face (the wake) or the bottom (along the keel)
ENTRY_FACES = ("front", "side", "near side")


def face_speed(grid):
    """Largest |u| on the entry faces (ENTRY_FACES): above ~0 the grid is too small."""
    return max(v for k, v in face_speeds(grid).items() if k in ENTRY_FACES)


def check_matches(grid, path, speed, hull_stl):
    """Refuses a grid made for another speed or hull (FlowGridError naming both)."""
    if not math.isclose(grid["speed"], speed, rel_tol=1e-6, abs_tol=1e-9):
        raise FlowGridError("%s holds the flow at %.6g m/s; this run's ship speed is %.6g m/s: make the "
                            "field at this speed (scripts/sample_flow.py)" % (path, grid["speed"], speed))
    sha = file_sha256(hull_stl)
    if grid["hull_sha256"] != sha:
        raise FlowGridError("%s was made around another hull (sha256 %s...); this run's %s has %s...: make "
                            "the field around this hull" % (path, grid["hull_sha256"][:12], hull_stl, sha[:12]))
