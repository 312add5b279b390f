"""A level-ice sheet as a LIGGGHTS data file: hexagonal close packing or the paper's
random packing grown in LIGGGHTS (optionally one periodic tile repeated), its
packing measures and its vertical position in the water (scripts/make_level_ice.py
documents the options)."""
import math
import os
import shutil
import tempfile
import time

import numpy as np

from . import ice_sheet, paths, random_packing


def _default_liggghts():
    # the packing needs stock styles only: prefer the Debian binary, else ours
    for p in (shutil.which("liggghts") or "", os.path.join(paths.ROOT, "build", "bin", "liggghts-ice")):
        if p and os.path.isfile(p) and os.access(p, os.X_OK):
            return os.path.abspath(p)
    return "liggghts"


def make_sheet(a):
    """Builds the sheet that the settings a (make_level_ice.py's options) ask for, writes
    the data file a.output and returns its summary. Raises ValueError for settings
    that cannot make a sheet."""
    if a.layers < 1 or a.diameter <= 0 or a.lx < a.diameter or a.ly < a.diameter:
        raise ValueError("need layers >= 1, diameter > 0 and lx, ly >= diameter")
    d, n_layers = a.diameter, a.layers
    periodic = a.sides == "periodic"
    t0 = time.time()
    info = {}
    lx, ly = a.lx, a.ly
    if a.packing == "hcp":
        x, lx, ly = ice_sheet.hcp_points(n_layers, d, lx, ly, periodic=periodic)
        info["analytic_slab_packing_fraction"] = ice_sheet.hcp_slab_fraction(n_layers)
        info["analytic_slab_coordination"] = ice_sheet.hcp_slab_coordination(n_layers)
    else:
        work = a.workdir or tempfile.mkdtemp(prefix="level_ice_")
        s = random_packing.Settings(liggghts=os.path.abspath(a.liggghts) if a.liggghts else _default_liggghts(),
                                    np=a.np, seed=a.seed, overlap_tol=a.overlap_tol, grow_steps=a.grow_steps,
                                    relax_steps=a.relax_steps, max_rounds=a.max_rounds, verbose=not a.quiet)
        try:
            if a.tile:
                # one periodic tile, repeated; nx x ny tiles divide the rectangle exactly
                nx, ny = max(1, int(math.ceil(lx / a.tile))), max(1, int(math.ceil(ly / a.tile)))
                tx, ty = lx / nx, ly / ny
                if min(tx, ty) < 4.0 * d:
                    raise ValueError("--tile must give tiles of at least 4 d")
                xt, pinfo = random_packing.pack(d, a.rho_ice, tx, ty, n_layers, "periodic", os.path.abspath(work), s)
                x = np.concatenate([xt + (i * tx, j * ty, 0.0) for i in range(nx) for j in range(ny)])
                if not periodic:  # cut at the rectangle: drop spheres that cross its edges
                    r = 0.5 * d
                    x = x[(x[:, 0] >= r) & (x[:, 0] <= lx - r) & (x[:, 1] >= r) & (x[:, 1] <= ly - r)]
                pinfo.update(tiles=[nx, ny], tile_size=[tx, ty], tile_particles=len(xt))
            else:
                x, pinfo = random_packing.pack(d, a.rho_ice, lx, ly, n_layers, a.sides, os.path.abspath(work), s)
        finally:
            if not a.workdir:
                shutil.rmtree(work, ignore_errors=True)
        info.update(pinfo)

    m = ice_sheet.sheet_measures(x, d, lx, ly, a.gap * d, periodic_xy=periodic)
    rattlers = m["coordination_histogram"][0] if m["coordination_histogram"] else 0
    if a.rattlers == "drop" and rattlers:
        x = x[ice_sheet.unbonded_mask(x, d, lx, ly, a.gap * d, periodic) == False]  # noqa: E712
        m = ice_sheet.sheet_measures(x, d, lx, ly, a.gap * d, periodic_xy=periodic)
        info["rattlers_dropped"] = rattlers
        rattlers = 0
    thickness = m["thickness"]
    z_rel = x[:, 2] - (x[:, 2].min() - 0.5 * d)  # bottom of the sheet at 0
    if a.z_bottom is None:
        zb = -(a.rho_ice / a.rho_water) * thickness
    elif a.z_bottom == "hydrostatic":
        zb = ice_sheet.hydrostatic_shift(z_rel, d, a.rho_ice, a.rho_water)
    else:
        zb = float(a.z_bottom)
    out = x.copy()
    out[:, 0] += a.x0
    out[:, 1] += a.y0
    out[:, 2] = z_rel + zb
    order = np.lexsort((out[:, 2], out[:, 1], out[:, 0]))
    out = out[order]
    box = a.box or (a.x0 - d, a.x0 + lx + d, a.y0 - d, a.y0 + ly + d, zb - d, zb + thickness + d)
    lo, hi = out.min(axis=0) - 0.5 * d, out.max(axis=0) + 0.5 * d
    if any(lo[k] < box[2 * k] or hi[k] > box[2 * k + 1] for k in range(3)):
        raise ValueError("--box %s does not contain the sheet, which spans x %.4g..%.4g, y %.4g..%.4g, z %.4g..%.4g m"
                         % (" ".join("%g" % b for b in box), lo[0], hi[0], lo[1], hi[1], lo[2], hi[2]))
    title = ("level ice by make_level_ice: %s packing, %d layers, d = %g m, %g x %g m, sides %s"
             % (a.packing, n_layers, d, lx, ly, a.sides))
    ice_sheet.write_data(a.output, out, d, a.rho_ice, box, title)

    z_mean = m["mean_coordination"]
    summary = dict(packing=a.packing, layers=n_layers, diameter=d, lx=lx, ly=ly, sides=a.sides,
                   particles=m["particles"], thickness=thickness, nominal_thickness=n_layers * d,
                   packing_fraction=m["packing_fraction"], max_overlap=m["max_overlap"],
                   max_overlap_over_d=m["max_overlap"] / d, gap=a.gap * d, mean_coordination=z_mean,
                   coordination_histogram=m["coordination_histogram"], bonds_on_each_particle=z_mean,
                   bonds_per_particle=0.5 * z_mean, bonds=m["contacts"], unbonded=rattlers, z_bottom=zb,
                   seconds=time.time() - t0, output=os.path.abspath(a.output))
    summary.update(info)
    return summary
