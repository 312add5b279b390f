#!/usr/bin/python3
"""The flow the ice sees: the water around the bow and along the side in the ice layer's depth,
from flow grid files (scripts/sample_flow.py, the frozen level's field), one row pair per grid.

    scripts/plot_ice_layer_flow.py --grid "h = 2 m" h2.grid --grid "h = 1 m" h1.grid --out flow.png
                                   [--depths 0 1.5 3] [--x-range -60 60]

For every grid and depth below the surface (default the top node layer, 1.5 m and 3 m: the
paper's ice is 1.5 m thick, the coupled cases' layers reach 2.25 m): the earth-frame horizontal
velocity |u_h| / V and the horizontal non-hydrostatic pressure gradient |grad_h p| in Pa/m
(colour, to their 98th percentile: the hull's no-slip nodes lie above it; arrows: direction);
the hull's waterline section in white. Prints, per grid and
depth, the largest |u_h| / V and |grad_h p| in the plotted window, and the rms difference of
each grid against the first on the nodes they share.
"""
import argparse
import sys

import numpy as np

from icefoam import flow_grid, hull as hull_geometry, stl


def layer(grid, depth):
    """(x, y, u_h (ny, nx, 2), g_h (ny, nx, 2)) of the node layer nearest to z = -depth."""
    x, y, z = flow_grid.node_coordinates(grid)
    k = int(np.argmin(np.abs(z + depth)))
    v = grid["values"][k]
    return x, y, z[k], v[..., 0:2], v[..., 3:5]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--grid", nargs=2, action="append", metavar=("LABEL", "FILE"), required=True)
    ap.add_argument("--depths", type=float, nargs="+", default=[0.0, 1.5, 3.0], help="m below z = 0")
    ap.add_argument("--x-range", type=float, nargs=2, default=[-60.0, 60.0], help="window along the ship [m]")
    ap.add_argument("--y-max", type=float, default=45.0, help="window across the ship [m]")
    ap.add_argument("--hull", default=None, help="hull STL for the waterline section (optional)")
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    grids = []
    for label, path in a.grid:
        try:
            grids.append((label, flow_grid.read(path)))
        except (OSError, flow_grid.FlowGridError) as e:
            sys.exit("plot_ice_layer_flow: %s: %s" % (path, e))
    waterline = None
    if a.hull:
        tris = stl.read_stl(a.hull)
        waterline = hull_geometry.slice_plane(tris, 2, 0.0)
    V = grids[0][1]["speed"]
    fig, axes = plt.subplots(2 * len(grids), len(a.depths), figsize=(4.2 * len(a.depths), 2.6 * 2 * len(grids)),
                             squeeze=False, sharex=True, sharey=True)
    for gi, (label, grid) in enumerate(grids):
        for di, depth in enumerate(a.depths):
            x, y, zk, u, g = layer(grid, depth)
            sx = (x >= a.x_range[0]) & (x <= a.x_range[1])
            sy = y <= a.y_max
            X, Y = np.meshgrid(x[sx], y[sy])
            for row, (field, scale, name) in enumerate(((u[np.ix_(sy, sx)], V, "|u_h| / V"),
                                                        (g[np.ix_(sy, sx)], 1.0, "|grad_h p| (Pa/m)"))):
                ax = axes[2 * gi + row, di]
                mag = np.linalg.norm(field, axis=-1) / scale
                im = ax.pcolormesh(X, Y, mag, shading="nearest", cmap="viridis",
                                   vmax=np.nanpercentile(mag, 98))     # the hull's no-slip nodes off the scale
                step = max(1, int(round(4.0 / grid["spacing"][0])))
                with np.errstate(invalid="ignore", divide="ignore"):
                    unit = field / np.linalg.norm(field, axis=-1, keepdims=True)   # arrows: direction only
                ax.quiver(X[::step, ::step], Y[::step, ::step], unit[::step, ::step, 0], unit[::step, ::step, 1],
                          color="w", scale=40, width=0.003)
                if waterline is not None:
                    for seg in waterline:
                        ax.plot(seg[:, 0], seg[:, 1], "w-", lw=1)
                ax.set_xlim(*a.x_range)
                ax.set_ylim(0, a.y_max)
                fig.colorbar(im, ax=ax, shrink=0.8, extend="max")
                ax.set_title("%s, z = %.2f m: %s" % (label, zk, name), fontsize=8)
                ax.set_aspect("equal")
                print("%-10s z = %6.2f m: max %s = %.3g" % (label, zk, name, np.nanmax(mag)))
    for ax in axes[-1]:
        ax.set_xlabel("x from the stem (m)")
    for ax in axes[:, 0]:
        ax.set_ylabel("y (m)")
    fig.tight_layout()
    fig.savefig(a.out, dpi=110)
    print("plot_ice_layer_flow: %s" % a.out)
    ref_label, ref = grids[0]
    for label, grid in grids[1:]:
        for depth in a.depths:
            x0, y0, z0, u0, g0 = layer(ref, depth)
            x1, y1, z1, u1, g1 = layer(grid, depth)
            ix = [int(np.argmin(np.abs(x1 - xv))) for xv in x0]
            iy = [int(np.argmin(np.abs(y1 - yv))) for yv in y0]
            same = (np.abs(x1[ix] - x0) < 1e-6)[None, :] & (np.abs(y1[iy] - y0) < 1e-6)[:, None]
            du = (u1[np.ix_(iy, ix)] - u0)[same]
            dg = (g1[np.ix_(iy, ix)] - g0)[same]
            ok = np.isfinite(du).all(axis=1) & np.isfinite(dg).all(axis=1)
            print("%s against %s, z = %.2f / %.2f m: rms |du_h| / V = %.4f, rms |dgrad_h p| = %.3g Pa/m (%d nodes)"
                  % (label, ref_label, z0, z1, np.sqrt(np.mean(np.sum(du[ok] ** 2, axis=1))) / V,
                     np.sqrt(np.mean(np.sum(dg[ok] ** 2, axis=1))), ok.sum()))


if __name__ == "__main__":
    main()
