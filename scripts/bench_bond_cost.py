#!/usr/bin/python3
"""Cost of fix bond/parallel: a two-layer sheet of 0.75 m spheres (paper properties,
about 10^4 particles) at rest, run with bonds and with Hertz contacts only, in the
same invocation; reports particle-steps per second and their ratio. Packing: HCP
(4.4 bonds per particle) or the paper's random packing made by scripts/make_level_ice.py
(2.9 bonds per particle, the sheet the ship cases use).
On a shared machine use --repeat N: each run is made N times (alternating Hertz-only
and bonded) and the fastest of each is kept. Prints a markdown table; with --out PAGE
it also replaces the script's section of that page (docs/validation/dem_cost.md).
Usage: bench_bond_cost.py [--binary build/bin/liggghts-ice] [--np 1 2] [--steps 2000] [--repeat 1]
                          [--packing hcp random] [--out docs/validation/dem_cost.md]"""
import argparse
import os
import re
import subprocess
import sys
import tempfile

from icefoam import ice_sheet, paths, report
from icefoam import liggghts as lr

parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
parser.add_argument("--binary", default=os.path.join(paths.ROOT, "build", "bin", "liggghts-ice"))
parser.add_argument("--np", type=int, nargs="+", default=[1, 2])
parser.add_argument("--steps", type=int, default=2000)
parser.add_argument("--repeat", type=int, default=1, help="runs of each case; the fastest counts")
parser.add_argument("--packing", choices=("hcp", "random"), nargs="+", default=["hcp", "random"])
parser.add_argument("--out", help="validation page whose bench_bond_cost.py section gets the table")
args = parser.parse_args()

# lattice hcp 0.75: nearest neighbours 0.75 m apart; z in [0, 0.6] lattice units = 2 layers
HCP = """
lattice hcp 0.75
region sheet block 0 93 0 27 -0.1 0.6 units lattice
create_atoms 1 region sheet
set group all diameter 0.75 density 900
"""
SHEET = """
timestep 5e-5
{bonds}
fix integ all nve/sphere
run {steps}
"""
BONDS = ("fix bonds all bond/parallel youngs_modulus 1e9 stiffness_ratio 2.5 "
         "tensile_strength 3e6 shear_strength 3e6 gap 0.0075")


def random_sheet_atoms():
    """The paper's random packing, 80 x 33 m (about 10^4 particles), as create_atoms lines."""
    data = os.path.join(tempfile.mkdtemp(prefix="bench_bond_"), "ice.data")
    subprocess.run([sys.executable, os.path.join(paths.SCRIPTS, "make_level_ice.py"), "-o", data, "--packing", "random",
                    "--layers", "2", "--diameter", "0.75", "--lx", "80", "--ly", "33", "--z-bottom", "0",
                    "--tile", "20", "--liggghts", args.binary, "--box", "-1", "81", "-1", "37", "-2", "2", "-q"],
                   check=True)
    return "".join("create_atoms 1 single %.12g %.12g %.12g units box\n" % tuple(x)
                   for x in ice_sheet.read_data(data)["x"]) + "set group all diameter 0.75 density 900\n"


lines = ["| packing | ranks | particles | bonds/particle | Hertz only (particle-steps/s) | bonded (particle-steps/s) "
         "| bonded / Hertz time |", "|---|---|---|---|---|---|---|"]
print("\n".join(lines), flush=True)
for packing in args.packing:
    sheet = lr.preamble((-1, 81, -1, 37, -2, 2)) + (random_sheet_atoms() if packing == "random" else HCP) + SHEET
    for nprocs in args.np:
        rates = {"hertz": 0.0, "bonded": 0.0}
        for _ in range(max(1, args.repeat)):
            for label, bonds in (("hertz", ""), ("bonded", BONDS)):
                _, out = lr.run(args.binary, sheet.format(bonds=bonds, steps=args.steps), nprocs=nprocs, timeout=3600)
                m = re.search(r"Loop time of ([0-9.eE+-]+) on \d+ procs for (\d+) steps with (\d+) atoms", out)
                loop, steps, atoms = float(m.group(1)), int(m.group(2)), int(m.group(3))
                rates[label] = max(rates[label], atoms * steps / loop)
                if bonds:
                    per_atom = float(re.search(r"\(([0-9.]+) per atom\)", out).group(1))
        lines.append("| %s | %d | %d | %.2f | %.3g | %.3g | %.2f |" % (packing, nprocs, atoms, per_atom, rates["hertz"],
                                                                    rates["bonded"], rates["hertz"] / rates["bonded"]))
        print(lines[-1], flush=True)
if args.out:
    report.write_section(args.out, "bench_bond_cost.py", "\n".join(lines))
