#!/usr/bin/python3
"""Writes a LIGGGHTS data file (atom_style granular, Atoms lines
'id type diameter density x y z') of a level ice sheet: spheres of one
diameter d over a rectangle Lx x Ly, in N layers.

  random  the paper's method (Ni et al. 2020, Sec. 2.3): LIGGGHTS inserts
          seeds of diameter 0.4 d at random positions and grows them to d
          (fix adapt) under damped, gravity-free, frictionless dynamics between
          walls at z = 0 and z = N d (sides walled or periodic); rounds of new
          seeds fill the room left until none is (seeds that cannot reach d
          within the overlap tolerance are removed). Thickness N d. The
          particle count is an outcome: the first round places seeds for a
          packing fraction of 0.50, later rounds add what still fits (details:
          scripts/icefoam/random_packing.py). About 15 s CPU for 10 x 10 m,
          2 layers; cost grows with the area: use --tile for large sheets
          (one periodic tile packed, then repeated) and --np for MPI.
  hcp     hexagonal close packing, basal planes horizontal, N layers ABAB...;
          thickness d (1 + (N - 1) sqrt(2/3)), i.e. thinner than N d for N > 1.

It prints the particle count, thickness, packing fraction, largest overlap,
mean coordination number Z (neighbours with surface gap <= --gap) and so the
expected bonds (fix bond/parallel with the same gap): Z bonds on each
particle, Z/2 bonds per particle in total.

Vertical position: --z-bottom Z puts the sheet's bottom (lowest sphere
surface) at Z; the default puts the fraction rho_i/rho_w of the thickness
below z = 0 (bottom at -(rho_i/rho_w) * thickness); --z-bottom hydrostatic
solves still-water equilibrium of the spheres themselves (sum of submerged
sphere volumes * rho_w = mass), which is higher for a porous sheet.
"""

import argparse
import json
import sys

from icefoam import level_ice, materials


def main(argv=None):
    ap = argparse.ArgumentParser(prog="make_level_ice", description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("-o", "--output", required=True, help="data file to write")
    ap.add_argument("--packing", choices=("random", "hcp"), default="random")
    ap.add_argument("--layers", type=int, default=2, help="number of particle layers N (default 2)")
    ap.add_argument("--diameter", type=float, default=0.75, help="sphere diameter d [m] (default 0.75)")
    ap.add_argument("--lx", type=float, required=True, help="sheet length along x [m]")
    ap.add_argument("--ly", type=float, required=True, help="sheet width along y [m]")
    ap.add_argument("--x0", type=float, default=0.0, help="x of the sheet's lower corner (default 0)")
    ap.add_argument("--y0", type=float, default=0.0, help="y of the sheet's lower corner (default 0)")
    ap.add_argument("--z-bottom", default=None,
                    help="z of the sheet bottom [m], or 'hydrostatic'; default -(rho_i/rho_w)*thickness")
    ap.add_argument("--rho-ice", type=float, default=materials.DEFAULT["rho_ice"],
                    help="particle density (default: cases/common/materials.in)")
    ap.add_argument("--rho-water", type=float, default=materials.DEFAULT["rho_water"],
                    help="water density (default: cases/common/materials.in)")
    ap.add_argument("--sides", choices=("wall", "periodic"), default="wall",
                    help="lateral boundary while packing: walls (straight sheet edges, default) or periodic "
                         "(no edge effect; hcp then rounds Lx, Ly to whole lattice cells)")
    ap.add_argument("--gap", type=float, default=materials.DEFAULT["bond_gap"],
                    help="coordination / bond gap as a fraction of d (default: bond_gap of cases/common/materials.in, "
                         "as fix bond/parallel's gap in the ship cases)")
    ap.add_argument("--overlap-tol", type=float, default=0.005,
                    help="random: largest overlap allowed, fraction of d (default 0.005)")
    ap.add_argument("--seed", type=int, default=1, help="random: seed (default 1)")
    ap.add_argument("--np", type=int, default=1, help="random: MPI ranks for LIGGGHTS (default 1)")
    ap.add_argument("--liggghts", default=None, help="LIGGGHTS binary (default: liggghts on PATH, else build/bin/liggghts-ice)")
    ap.add_argument("--grow-steps", type=int, default=6000, help="random: growth steps per round (default 6000)")
    ap.add_argument("--relax-steps", type=int, default=3000, help="random: relaxation steps per run (default 3000)")
    ap.add_argument("--max-rounds", type=int, default=12, help="random: most filling rounds (default 12)")
    ap.add_argument("--tile", type=float, default=None,
                    help="random: pack one periodic tile of about this size [m] and repeat it over the sheet "
                         "(for large sheets; with --sides wall the spheres crossing the rectangle's edges are "
                         "dropped, so the edges are rough)")
    ap.add_argument("--rattlers", choices=("keep", "drop"), default="keep",
                    help="particles without any neighbour within the gap get no bond: keep them (default) "
                         "or drop them")
    ap.add_argument("--workdir", default=None, help="random: keep the LIGGGHTS inputs, logs and data here")
    ap.add_argument("--box", type=float, nargs=6, metavar=("XLO", "XHI", "YLO", "YHI", "ZLO", "ZHI"),
                    help="simulation box written to the data file (default: the sheet plus d on every side)")
    ap.add_argument("--json", default=None, help="also write the summary as JSON here")
    ap.add_argument("-q", "--quiet", action="store_true")
    a = ap.parse_args(argv)

    try:
        summary = level_ice.make_sheet(a)
    except ValueError as e:
        ap.error(str(e))
    if not a.quiet:
        print("make_level_ice: %s packing, %d layer(s), d = %g m, sheet %g x %g m (%s sides)"
              % (a.packing, summary["layers"], summary["diameter"], summary["lx"], summary["ly"], a.sides))
        print("  particles            %d" % summary["particles"])
        print("  thickness            %.4f m (N d = %.4f m)" % (summary["thickness"], summary["nominal_thickness"]))
        print("  packing fraction     %.4f  (N pi d^3/6 / (Lx Ly thickness))" % summary["packing_fraction"])
        if a.packing == "hcp":
            print("  infinite-slab value  %.4f; Z = 12 - 6/N = %.4f" % (summary["analytic_slab_packing_fraction"],
                                                                     summary["analytic_slab_coordination"]))
        else:
            print("  rounds               %d (%d LIGGGHTS runs, first round %d seeds)"
                  % (len(summary["rounds"]), summary["liggghts_runs"], summary["initial_seeds"]))
            if "tiles" in summary:
                print("  tiles                %d x %d of %.3f x %.3f m, %d particles each"
                      % (summary["tiles"][0], summary["tiles"][1], summary["tile_size"][0], summary["tile_size"][1],
                         summary["tile_particles"]))
        print("  largest overlap      %.3g m (%.3g d)" % (summary["max_overlap"], summary["max_overlap_over_d"]))
        print("  mean coordination Z  %.3f (surface gap <= %.3g m); histogram %s"
              % (summary["mean_coordination"], summary["gap"], summary["coordination_histogram"]))
        print("  without neighbour    %d particle(s)%s" % (summary["unbonded"], " (%d dropped)" % summary["rattlers_dropped"]
                                                          if "rattlers_dropped" in summary else ""))
        print("  expected bonds       %d: %.3f on each particle, %.3f per particle"
              % (summary["bonds"], summary["bonds_on_each_particle"], summary["bonds_per_particle"]))
        print("  sheet bottom         z = %.4f m, top z = %.4f m"
              % (summary["z_bottom"], summary["z_bottom"] + summary["thickness"]))
        print("  wrote %s (%.1f s)" % (a.output, summary["seconds"]))
    if a.json:
        with open(a.json, "w") as f:
            json.dump(summary, f, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
