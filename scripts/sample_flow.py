#!/usr/bin/python3
"""The frozen-flow coupling grid from a converged steady double body.

    scripts/sample_flow.py --case CFD_CASE --hull hull.stl --out flow_grid.dat [--spacing 1] [--box x0 x1 y1 z0]

CFD_CASE: made by scripts/mesh_hull.py --double-body and run by scripts/run_hull.py (serial, or
reconstructed). Samples U and grad(p) of its latest time onto a regular grid with OpenFOAM's
own sampling (postProcess, an array set, cellPoint) and writes the grid file of
docs/reference/flow_grid.md. Default box (from the hull STL): x from x_aft - 0.25 L to
x_stem + 0.5 L, y from 0 to B/2 + 2 B, z from 2 m below the keel to the top layer z = -0.01 m.
Prints the largest |u| on the grid's outer faces and warns above 2 % of V.
Errors (exit 2): case missing, not a double body or not converged (no time folder > 0), hull
STL missing, bad box or spacing; an OpenFOAM step that fails: exit 1, its log named.
More: scripts/icefoam/hull_cfd/sample.py.
"""
import argparse
import sys

from icefoam.hull_cfd import sample


def main():
    ap = argparse.ArgumentParser(prog="sample_flow", description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--case", required=True, help="the converged double-body OpenFOAM case")
    ap.add_argument("--hull", required=True, help="the hull STL the case was meshed around (its sha256 goes "
                                                  "into the file)")
    ap.add_argument("--out", required=True, help="the grid file to write")
    ap.add_argument("--spacing", type=float, default=1.0, help="node spacing in x, y and z [m] (default 1)")
    ap.add_argument("--box", type=float, nargs=4, metavar=("X0", "X1", "Y1", "Z0"), default=None,
                    help="grid extent [m, hull frame]: x from X0 to X1, y from 0 to Y1, z from Z0 up to the top "
                         "layer (default from the hull, see above)")
    a = ap.parse_args()
    try:
        sample.sample_double_body(a.case, a.out, a.hull, box=a.box, spacing=a.spacing)
    except sample.OpenFOAMError as e:
        print("sample_flow: error: %s" % e, file=sys.stderr)
        return 1
    except sample.SampleError as e:
        print("sample_flow: error: %s" % e, file=sys.stderr)
        return 2
    except OSError as e:
        print("sample_flow: error: %s" % e, file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
