#!/usr/bin/python3
"""Water resistance against wall time for the two CFD modes, from grid_study outputs.

    scripts/plot_cost_accuracy.py --transient gs_vof/grid_study.csv --steady gs_db/grid_study.csv \\
        [--out cost_accuracy.png]

One point per mesh (labelled with h): the transient VOF run's mean R (its grid_study window)
against the run's wall time, and the steady double body's converged R against its wall
time. The dashed line is the finest transient mesh's R. Prints the points as a table.
"""
import argparse
import csv

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--transient", required=True, help="grid_study.csv of the transient runs")
    ap.add_argument("--steady", required=True, help="grid_study.csv of the --double-body runs")
    ap.add_argument("--out", default="cost_accuracy.png")
    a = ap.parse_args()
    transient = [(float(r["h_m"]), float(r["wall_s"]), float(r["R_N"]) / 1e3) for r in read(a.transient)]
    steady = [(float(r["h_m"]), float(r["wall_s"]), float(r["R_N"]) / 1e3) for r in read(a.steady)]
    reference = min(transient)[2]       # the finest transient mesh

    fig, ax = plt.subplots(figsize=(7, 4.5))
    for rows, style, label in ((transient, "o-", "transient VOF"),
                               (steady, "s-", "steady double body")):
        ax.plot([w for _, w, _ in rows], [R for _, _, R in rows], style, label=label)
        for h, w, R in rows:
            ax.annotate(f"h = {h:g} m", (w, R), textcoords="offset points", xytext=(5, 4), fontsize=8)
    ax.axhline(reference, color="k", ls="--", lw=0.8, label=f"finest transient mesh, {reference:.1f} kN")
    ax.set_xscale("log")
    ax.set_xlabel("wall time, serial [s]")
    ax.set_ylabel("water resistance, 5 kn [kN]")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(a.out, dpi=110)
    print("| mode | h | wall | R | R / finest transient |\n|---|---|---|---|---|")
    for name, rows in (("transient", transient), ("steady", steady)):
        for h, w, R in rows:
            print(f"| {name} | {h:g} m | {w:.0f} s | {R:.1f} kN | {R / reference:.3f} |")
    print(f"plot_cost_accuracy: wrote {a.out}")


if __name__ == "__main__":
    main()
