"""The live coupling grid, fluid side: system/couplingGrid for iceInterFoam.

With that dictionary in a transient (hullCalmWater) case, iceInterFoam writes a snapshot of the
water (U, grad(p_rgh), alpha.water) on a regular grid carried with the ship after every fluid
step from `writeFrom` on (format version 2 of docs/reference/flow_grid.md, read in Python by
icefoam.flow_grid.read_snapshot). `scripts/run_hull.py --coupling-grid T0` writes it with
write_coupling_grid; a launcher can call the same function (or coupling_grid_dict for the text).

Grid: x and y as the frozen level's default box (icefoam.hull_cfd.sample.default_box: x_aft -
0.25 L .. x_stem + 0.5 L, y 0 .. B/2 + 2 B, rounded out to whole spacings, the stem x = 0 a
node), z from that box's bottom (2 m below the keel) rounded down to a whole spacing up to TOP =
+2 m, so that z = 0 is a node layer and the columns span the free surface: the DEM takes the
surface per column as eta = z_0 + the integral of alpha dz, and iceInterFoam's node alpha is the
water fraction of the vertical segment of one spacing around the node, so that integral is the
column's water (exact at rest for any top above the surface plus half a spacing).
"""
import math
import os

from .. import flow_grid, report
from ..openfoam import foam_header, read_case_parameters
from .sample import SampleError, default_box

DIRECTORY = "couplingGrid"   # relative to the case
SPACING = 1.0                # m (as the frozen level's default, docs/reference/flow_grid.md)
TOP = 2.0                    # m: the top node layer (rounded up to a whole spacing)
WRITE_FROM_STEPS = 2.0       # writeFrom = timeOffset - this many maxDeltaT


class LiveGridError(Exception):
    """A case or setting the live grid cannot use (the message says which)."""


def _hull(case):
    hull_stl = os.path.join(case, "constant", "triSurface", "hull.stl")
    if not os.path.isfile(hull_stl):
        raise LiveGridError(f"case {case} has no constant/triSurface/hull.stl (made by scripts/mesh_hull.py)")
    return hull_stl


def grid_layout(hull_stl, spacing=SPACING, top=TOP):
    """(origin, counts) of the live grid around hull_stl: origin (x0, 0, z_bottom), counts
    (nx, ny, nz), from the bottom of default_box to top [m], both rounded out to whole spacings,
    so z = 0 is a node layer."""
    if not spacing > 0:
        raise LiveGridError(f"coupling grid spacing {spacing:g} m: needs > 0")
    if not top > 0:
        raise LiveGridError(f"coupling grid top {top:g} m: needs > 0 (the columns must cross the surface)")
    try:
        x0, x1, y1, z0 = default_box(hull_stl, spacing)
    except SampleError as e:
        raise LiveGridError(str(e))
    kb = math.floor(z0 / spacing + 1e-9)       # the bottom layer, a whole number of spacings below 0
    kt = math.ceil(top / spacing - 1e-9)
    counts = (int(round((x1 - x0) / spacing)) + 1, int(round(y1 / spacing)) + 1, kt - kb + 1)
    return (float(x0), 0.0, kb * spacing), counts


def coupling_grid_dict(case, time_offset, speed, max_dt=None, spacing=SPACING, top=TOP, directory=DIRECTORY,
                       comment=None, write_fields=False):
    """(text of system/couplingGrid, layout dict) for the transient case `case` (made by
    mesh_hull, set up by run_hull): snapshot time = fluid time - time_offset [s], written from
    fluid time time_offset - 2 max_dt on (max_dt: the case's maxDeltaT from system/caseParameters
    when None), speed [m/s] copied into every snapshot, the sha256 of the case's
    constant/triSurface/hull.stl, the grid of grid_layout. write_fields: iceInterFoam also writes
    the fields it interpolates (couplingGridGradPrgh, couplingGridAlphaU, couplingGridAlphaGradPrgh)
    at the case's write times, for checks."""
    case = os.path.abspath(case)
    hull_stl = _hull(case)
    if max_dt is None:
        try:
            max_dt = read_case_parameters(case)["maxDeltaT"]
        except (OSError, KeyError):
            raise LiveGridError(f"case {case}: no maxDeltaT in system/caseParameters (written by scripts/run_hull.py)")
    if not max_dt > 0:
        raise LiveGridError(f"maxDeltaT {max_dt:g} s: needs > 0")
    origin, counts = grid_layout(hull_stl, spacing, top)
    write_from = time_offset - WRITE_FROM_STEPS * max_dt
    sha = flow_grid.file_sha256(hull_stl)
    lines = comment if comment is not None else [
        "made by icefoam.hull_cfd.live at commit %s" % report.commit(),
        "hull %s" % hull_stl]
    v = lambda a: "(%s)" % " ".join(repr(float(c)) for c in a)
    text = foam_header("dictionary", "couplingGrid") + f"""// The live coupling grid (docs/reference/flow_grid.md, "Live snapshots"): written by
// icefoam.hull_cfd.live; iceInterFoam writes a snapshot after every step from writeFrom on.
origin      {v(origin)};   // m, first node, ship frame (the hull STL's)
spacing     {v([spacing] * 3)};   // m
counts      ({counts[0]} {counts[1]} {counts[2]});   // {counts[0] * counts[1] * counts[2]} nodes
mirrorY     yes;   // nodes on y >= 0 (the half-domain case)
speed       {float(speed)!r};   // m/s, copied into every header
hullSha256  "{sha}";   // of constant/triSurface/hull.stl
timeOffset  {float(time_offset)!r};   // s: a snapshot's time = fluid time - timeOffset
writeFrom   {float(write_from)!r};   // s of fluid time ({WRITE_FROM_STEPS:g} maxDeltaT = {WRITE_FROM_STEPS * max_dt:g} s before timeOffset)
directory   "{directory}";   // relative to the case
comment     ({" ".join('"%s"' % l.replace('"', "'") for l in lines)});
""" + ("writeFields yes;   // the interpolated fields at write times, for checks\n" if write_fields else "")
    layout = dict(origin=list(origin), spacing=spacing, counts=list(counts), nodes=int(math.prod(counts)),
                  time_offset=float(time_offset), write_from=float(write_from), speed=float(speed),
                  hull_sha256=sha, directory=os.path.join(case, directory))
    return text, layout


def write_coupling_grid(case, time_offset, speed, **kw):
    """Writes case/system/couplingGrid (coupling_grid_dict's text, same arguments); returns its
    layout dict with the path added."""
    text, layout = coupling_grid_dict(case, time_offset, speed, **kw)
    path = os.path.join(os.path.abspath(case), "system", "couplingGrid")
    with open(path, "w") as f:
        f.write(text)
    layout["path"] = path
    return layout
