#!/usr/bin/python3
"""Water resistance history of a hullCalmWater run or a hullDoubleBody steady run (forces function object).

    scripts/plot_hull_resistance.py --case DIR [--out resistance.png] [--ittc] [--csv out.csv]

Reads DIR/postProcessing/forces/<t0>/force.dat (all restarts), takes the
resistance of the full ship as R = -2 F_x (half domain, ship moving along +x;
pressure and viscous parts likewise) and plots R(t). With --ittc the ITTC-1957
friction line R_F = 0.5 rho V^2 S C_F, C_F = 0.075 / (log10 Re - 2)^2, is drawn
(V, S, L from DIR/system/caseParameters and DIR/meshInfo.json).
Prints the mean over the last --window seconds (default: last quarter).
The at-rest hydrostatic x-force of the discrete hull (meshInfo.json "hydrostatic_force_half",
a quadrature offset of warped faces, zero for the exact hull) is subtracted.
"""
import argparse
import json
import os

import numpy as np

from icefoam.hull_cfd.resistance import ittc, resistance
from icefoam.openfoam import read_case_parameters


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--case", required=True)
    ap.add_argument("--out", default=None, help="PNG (default DIR/resistance.png)")
    ap.add_argument("--window", type=float, default=None, help="averaging window at the end [s, or iterations]")
    ap.add_argument("--ittc", action="store_true", help="draw the ITTC-1957 friction resistance")
    ap.add_argument("--csv", default=None, help="also write t, R, R_pressure, R_viscous")
    a = ap.parse_args()
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    r = resistance(a.case, a.window)
    info_path = os.path.join(a.case, "meshInfo.json")
    steady = os.path.exists(info_path) and json.load(open(info_path)).get("model") == "doubleBody"
    fig, ax = plt.subplots(figsize=(8, 4.5))
    ax.plot(r["t"], r["R"] / 1e3, label="total")
    ax.plot(r["t"], r["Rp"] / 1e3, lw=0.8, label="pressure")
    ax.plot(r["t"], r["Rv"] / 1e3, lw=0.8, label="viscous")
    msg = f"mean of last {r['window']:.3g} {'iterations' if steady else 's'}: {r['mean'] / 1e3:.1f} kN (p {r['mean_p'] / 1e3:.1f}, v {r['mean_v'] / 1e3:.1f})"
    if a.ittc:
        p = read_case_parameters(a.case)
        info = json.load(open(info_path))
        RF, CF, Re = ittc(p["speed"], info.get("waterline_length", info["hull_length"]), info["wetted_area_full"], p["rhoWater"])
        ax.axhline(RF / 1e3, color="k", ls="--", lw=0.8, label=f"ITTC-57 friction {RF / 1e3:.1f} kN")
        msg += f"; ITTC-57 R_F {RF / 1e3:.1f} kN (Re {Re:.3g}, C_F {CF:.3g}), ratio {r['mean'] / RF:.2f}"
    ax.set_xlabel("SIMPLE iteration (steady double body)" if steady else "t [s]")
    ax.set_ylabel("water resistance [kN] (full ship)")
    lo, hi = np.percentile(r["R"] / 1e3, [1, 99])
    ax.set_ylim(min(0, lo) - 0.1 * (hi - lo), hi + 0.3 * (hi - lo))
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_title(os.path.basename(os.path.abspath(a.case)), fontsize=9)
    out = a.out or os.path.join(a.case, "resistance.png")
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    if a.csv:
        np.savetxt(a.csv, np.c_[r["t"], r["R"], r["Rp"], r["Rv"]], delimiter=",",
                   header="t_s,R_N,R_pressure_N,R_viscous_N", comments="")
    print(msg)
    print(f"plot_hull_resistance: wrote {out}")


if __name__ == "__main__":
    main()
