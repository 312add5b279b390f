#!/usr/bin/python3
"""The paper's Figures 10a and 10b for one case at several fluid levels: (a) the water
resistance of the hull, (b) the ice resistance, side by side, from completed runs of the
same case (DEM/post/resistance.txt, summary.json; at fluid_level frozen the water
resistance is the double body's, CFD/runInfo.json, constant in time; at live the transient's
history, CFD_live/postProcessing/forces, on the DEM's clock; still water has none).
Ice resistance drawn as its 1 s running mean with the mean over the averaging window;
the published values of Ni et al. (2020) as lines. With --page PAGE it also writes a table
of the runs (means, maxima, broken bonds, DEM wall time) into the script's section there.
With a frozen and a live run among them it also tabulates the surge velocity the ice meets at
both levels (ahead of the stem and alongside, 1-4 m deep).
Usage: plot_fluid_levels.py --run LABEL CASE_DIR [--run LABEL CASE_DIR ...] --out FIGURE.png [--page PAGE]"""
import argparse
import json
import os

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from icefoam import flow_grid, liggghts, live_fluid, reference, report


FLOW_REGIONS = (("ahead of the stem, 2-30 m", 2.0, 30.0), ("alongside the hull", -110.0, 0.0))   # ship-frame x (m)
FLOW_DEPTHS = (1.0, 2.0, 4.0)   # m below the calm surface
FLOW_BREADTH = 24.0             # m from the centre plane: the paper case's damage stays within it


def flow_comparison(frozen_case, live_case):
    """Markdown: the surge velocity the ice meets at the frozen and the live level, means over
    FLOW_REGIONS x |y| <= FLOW_BREADTH at FLOW_DEPTHS, in units of V, from the frozen run's
    DEM/flow_grid.dat and the live run's first, middle and last snapshot."""
    frozen = flow_grid.read(os.path.join(frozen_case, "DEM", "flow_grid.dat"))
    with open(os.path.join(live_case, "DEM", "post", "run.json")) as f:
        folder = json.load(f)["flow_snapshot_dir"]
    paths = flow_grid.snapshot_paths(folder)
    snaps = [flow_grid.read_snapshot(p) for p in (paths[0], paths[len(paths) // 2], paths[-1])]
    V = frozen["speed"]

    def mean_ux(grid, depth, x0, x1):
        x, y, z = flow_grid.node_coordinates(grid)
        k = int(np.argmin(np.abs(z + depth)))
        block = grid["values"][k][np.ix_(y <= FLOW_BREADTH, (x >= x0) & (x <= x1))][..., 0]
        return np.nanmean(block) / V

    rows = ["| region | depth (m) | frozen u_x / V | live u_x / V at t = %s s |" % ", ".join(
        "%.1f" % g["time"] for g in snaps), "|---|---|---|---|"]
    for name, x0, x1 in FLOW_REGIONS:
        for depth in FLOW_DEPTHS:
            rows.append("| %s | %g | %.3f | %s |" % (name, depth, mean_ux(frozen, depth, x0, x1),
                                                     ", ".join("%.3f" % mean_ux(g, depth, x0, x1) for g in snaps)))
    return "\n".join(rows)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--run", nargs=2, action="append", metavar=("LABEL", "CASE_DIR"), required=True)
    parser.add_argument("--out", required=True)
    parser.add_argument("--page")
    a = parser.parse_args()
    rows = ["| run | fluid level | mean ice resistance (MN) | max (MN) | bonds broken | water resistance (kN) | "
            "DEM loop time (s, ranks) | commit |", "|---|---|---|---|---|---|---|---|"]
    fig, (ax_w, ax_i) = plt.subplots(1, 2, figsize=(12, 4.5))
    speed_kn = thickness = None
    for label, case in a.run:
        post = os.path.join(case, "DEM", "post")
        with open(os.path.join(post, "summary.json")) as f:
            s = json.load(f)
        speed_kn, thickness = s["speed_kn"], s["thickness_m"]
        t, fx = np.loadtxt(os.path.join(post, "resistance.txt"), usecols=(0, 2), unpack=True)
        n = max(1, int(round(1.0 / np.median(np.diff(t)))))
        running = np.convolve(-fx, np.ones(n) / n, mode="valid")
        line, = ax_i.plot(t[n - 1:], running / 1e6, lw=1, label="%s (1 s running mean)" % label)
        lo, hi = s["t_bow_in_s"], s["t_far_edge_s"]
        sem = " +- %.2f" % (s["mean_standard_error_N"] / 1e6) if "mean_standard_error_N" in s else ""
        ax_i.hlines(s["mean_ice_resistance_N"] / 1e6, lo, hi, colors=line.get_color(), lw=2.5,
                    label="%s: mean %.2f%s MN" % (label, s["mean_ice_resistance_N"] / 1e6, sem))
        cfd = os.path.join(case, "CFD", "runInfo.json")
        level = json.load(open(os.path.join(post, "run.json")))["parameters"].get("fluid_level", "still")
        R = json.load(open(cfd))["R"] if level == "frozen" and os.path.isfile(cfd) else None
        record = json.load(open(os.path.join(post, "run.json")))
        if level == "live" and "live_warmup_s" in record:   # the transient on the DEM's clock
            t_w, R_w, R = live_fluid.water_resistance(case, record["live_warmup_s"], (lo, hi))
            ax_w.plot(t_w, R_w / 1e3, color=line.get_color(), lw=1,
                      label="%s: transient VOF%s" % (label, ", mean %.1f kN" % (R / 1e3) if R else ""))
        log = os.path.join(case, "DEM", "log.liggghts")
        timing = liggghts.loop_time(log) if os.path.isfile(log) else None
        loop = "%.0f (%d)" % (timing[0], record["ranks"]) if timing else "-"
        rows.append("| %s | %s | %.3f +- %.3f | %.2f | %d | %s | %s | %s |" % (
            label, level, s["mean_ice_resistance_N"] / 1e6, s.get("mean_standard_error_N", float("nan")) / 1e6,
            s["max_ice_resistance_N"] / 1e6, s["bonds_broken"], "%.1f" % (R / 1e3) if R else "-",
            loop, record["commit"]))
        if R is not None and level == "frozen":
            ax_w.plot([t[0], t[-1]], [R / 1e3, R / 1e3], color=line.get_color(), lw=2,
                      label="%s: double body %.1f kN (constant)" % (label, R / 1e3))
        elif level == "still":
            ax_w.plot([t[0], t[-1]], [0, 0], color=line.get_color(), lw=2, ls=":",
                      label="%s: no water resistance in still water" % label)
    for name, value in reference.published(speed_kn, thickness).items():
        ax_i.axhline(value / 1e6, color="k", ls="--" if "simulation" in name else "-.", lw=1,
                     label="%s %.2g MN" % (name, value / 1e6))
    water = reference.NI_2020_WATER.get(speed_kn)
    if water:
        ax_w.axhline(water / 1e3, color="k", ls="--", lw=1, label="Ni et al. 2020, Table 2: %.0f kN" % (water / 1e3))
    ax_w.set(xlabel="time (s)", ylabel="water resistance (kN)", title="(a) water resistance, %g kn" % speed_kn)
    ax_i.set(xlabel="time (s)", ylabel="ice resistance (MN)",
             title="(b) ice resistance, %g kn, %.2g m ice" % (speed_kn, thickness))
    for ax in (ax_w, ax_i):
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, loc="upper left")
    fig.tight_layout()
    fig.savefig(a.out, dpi=120)
    print("plot_fluid_levels: wrote %s" % a.out)
    table = "\n".join(rows)
    levels = {json.load(open(os.path.join(case, "DEM", "post", "run.json")))["parameters"].get("fluid_level", "still"):
              case for _, case in a.run}
    if "frozen" in levels and "live" in levels:
        table += ("\n\nThe water the ice meets (mean surge velocity over |y| <= %g m, the frozen run's grid and the "
                  "live run's first, middle and last snapshot):\n\n" % FLOW_BREADTH
                  + flow_comparison(levels["frozen"], levels["live"]))
    print(table)
    if a.page:
        report.write_section(a.page, "plot_fluid_levels.py", "![fluid levels](%s)\n\n%s" % (
            os.path.relpath(a.out, os.path.dirname(a.page)), table))


if __name__ == "__main__":
    main()
