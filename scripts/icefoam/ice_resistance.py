"""Ice resistance of a ship-in-ice run (DEM/post/resistance.txt): the mean and maximum
over a window that opens when the whole bow is in the ice and closes when the stem
comes within one characteristic length of the sheet's far edge, beside Lindqvist's
formula; how far the damage spread; the crack sequence from the particle dumps; the
plots post/resistance.png and post/ice_snapshots.png; post/summary.json. The inputs are
the run's own record, post/run.json (icefoam.ship_run), and what LIGGGHTS wrote."""
import json
import math
import os

import numpy as np

from . import case, hull as hull_geometry, lindqvist, liggghts, reference, stl

BATCHES = 5    # batch means for the standard error of the mean
PIECE = 10     # a piece cut out of the sheet has at least PIECE particles


def averaging_window(params, speed, hull, ice, mat):
    """Times (s) of first contact, of the whole bow in the ice (the shoulder, raked
    parallel to the stem, has passed the ice edge at the bottom of the sheet: the stem
    has travelled start_gap + bow_length + |z_bottom| / tan(stem angle)) and of the stem
    one characteristic length l_c from the far edge (where the ice ahead of the bow no
    longer deflects as in an endless sheet); and l_c."""
    gap = case.number(params, "start_gap")
    l_c = lindqvist.characteristic_length(ice["thickness"], mat["flexural_modulus"], mat["flexural_poisson"],
                                          mat["rho_water"], mat["gravity"])
    t_contact = gap / speed
    t_bow_in = (gap + hull["bow_length"] + abs(ice["z_bottom"]) / math.tan(math.radians(hull["stem_angle"]))) / speed
    t_far_edge = (gap + case.number(params, "sheet_length") - l_c) / speed
    return t_contact, t_bow_in, t_far_edge, l_c


def resistance_statistics(t, resistance, t_contact, t_bow_in, t_far_edge):
    """Mean and maximum over the window, the means of its halves and the standard error
    of the mean from BATCHES consecutive batch means, std(batch means) / sqrt(BATCHES);
    a run too short for a window reports the loads since first contact, flagged so."""
    after = (t >= t_bow_in) & (t <= t_far_edge)
    out = {}
    if after.sum() >= 2:
        window = resistance[after]
        out["mean_ice_resistance_N"] = float(window.mean())
        out["max_ice_resistance_N"] = float(window.max())
        out["half_window_means_N"] = [float(window[:len(window) // 2].mean()), float(window[len(window) // 2:].mean())]
        batches = [float(b.mean()) for b in np.array_split(window, BATCHES)]
        out["batch_means_N"] = batches
        out["mean_standard_error_N"] = float(np.std(batches, ddof=1) / math.sqrt(BATCHES))
        return out, after
    contact = t >= t_contact
    out["mean_ice_resistance_N"] = float(resistance[contact].mean()) if contact.any() else 0.0
    out["max_ice_resistance_N"] = float(resistance[contact].max()) if contact.any() else 0.0
    return out, after


def window_basis(has_window, t_end, t_bow_in, t_far_edge, l_c):
    if has_window:
        return "from the whole bow in the ice to the stem %.0f m (l_c) from the far edge (%.1f s <= t <= %.1f s)" \
            % (l_c, t_bow_in, min(t_far_edge, t_end))
    if t_far_edge <= t_bow_in:
        why = ("the sheet is too short: the stem is l_c = %.0f m from its far edge (%.1f s) before the whole "
               "bow is in the ice (%.1f s)" % (l_c, t_far_edge, t_bow_in))
    else:
        why = "the run ends at %.1f s, before the whole bow is in the ice (%.1f s)" % (t_end, t_bow_in)
    return why + ": mean and max since first contact"


def damage_extent(post, half_width, length, diameter):
    """Particles that lost bonds (initial.txt against final.txt, written when the run
    ends; none for a run still going) and how far they reach against the tethered edges."""
    if not os.path.isfile(os.path.join(post, "final.txt")):
        return {}, np.zeros((0, 5))
    initial = np.loadtxt(os.path.join(post, "initial.txt"), skiprows=9, ndmin=2)
    final = np.loadtxt(os.path.join(post, "final.txt"), skiprows=9, ndmin=2)
    initial, final = initial[np.argsort(initial[:, 0])], final[np.argsort(final[:, 0])]
    damaged = initial[final[:, 4] < initial[:, 4]]
    if not len(damaged):
        return {}, damaged
    near_edge = (np.abs(damaged[:, 2]) > half_width - 2 * diameter) | (damaged[:, 1] > length - 2 * diameter)
    return {"damage_half_width_m": float(np.percentile(np.abs(damaged[:, 2]), 95)),
            "damaged_particles": int(len(damaged)),
            "damaged_next_to_tethered_edges": int(near_edge.sum()),
            "damaged_next_to_tethered_edges_fraction": float(near_edge.mean())}, damaged


def stem_at(when, t, stem_x):
    """The stem's x at time when, from the run's samples (t, stem_x): linear between them,
    and beyond them along the first or last interval (the stem moves at constant speed)."""
    if when < t[0] or when > t[-1]:
        k = 0 if when < t[0] else -2
        return float(stem_x[k] + (when - t[k]) * (stem_x[k + 1] - stem_x[k]) / (t[k + 1] - t[k]))
    return float(np.interp(when, t, stem_x))


def read_broken_bonds(post):
    """The run's record of broken bonds (fix bond/parallel broken_bonds, post/broken_bonds.txt):
    (steps, midpoints (n, 3), modes), or None for a run without one."""
    path = os.path.join(post, "broken_bonds.txt")
    if not os.path.isfile(path):
        return None
    with open(path) as f:
        rows = [line.split() for line in f if line.strip() and not line.startswith("#")]
    steps = np.array([int(r[0]) for r in rows], dtype=int)
    midpoints = np.array([[float(v) for v in r[3:6]] for r in rows]).reshape(-1, 3)
    return steps, midpoints, np.array([r[6] for r in rows])


def crack_sequence(post, dt, t, stem_x, record):
    """Per particle dump: damaged particles (fewer bonds than at the start), how far
    ahead of the stem and abeam the damage reaches, and the pieces cut out of the sheet
    (fragments of at least PIECE particles besides the sheet itself). Radial cracks
    lengthen the damage without cutting pieces; circumferential cracks cut them. The stem
    position at a dump is the run's own (resistance.txt's stem_x at times t); the bonds
    broken by then, in tension and in shear, come from the run's record of broken bonds.
    Returns (rows, snapshots for the top views, bonds per particle at the start)."""
    dumps = liggghts.vtk_series(post)
    rows, snapshots, bonds0 = [], [], None
    if not dumps:
        return rows, snapshots, bonds0
    first = liggghts.read_vtk(dumps[0][1])
    order0 = np.argsort(first["id"])
    x0, bonds0 = first["x"][order0], first["f_bonds"][order0]
    for step, path in dumps:
        d = liggghts.read_vtk(path)
        order = np.argsort(d["id"])
        damaged_now = d["f_bonds"][order] < bonds0
        _, sizes = np.unique(d["c_fragments"], return_counts=True)
        sizes = np.sort(sizes)[::-1]
        stem = stem_at(step * dt, t, stem_x)
        row = {"t": step * dt, "stem_x": stem, "damaged": int(damaged_now.sum()),
               "pieces": int((sizes[1:] >= PIECE).sum()), "largest_piece": int(sizes[1]) if len(sizes) > 1 else 0,
               "damage_ahead_of_stem_m": float(x0[damaged_now, 0].max() - stem) if damaged_now.any() else 0.0,
               "damage_half_width_m": float(np.abs(x0[damaged_now, 1]).max()) if damaged_now.any() else 0.0}
        if record is not None:
            steps, midpoints, modes = record
            by_now = steps <= step
            row["bonds_broken_in_tension"] = int((by_now & (modes == "tension")).sum())
            row["bonds_broken_in_shear"] = int((by_now & (modes == "shear")).sum())
            # the crack tip: the farthest bond broken so far, where it broke, against the stem now
            row["broken_bond_ahead_of_stem_m"] = float(midpoints[by_now, 0].max() - stem) if by_now.any() else 0.0
        rows.append(row)
        snapshots.append((step * dt, {"x": d["x"][order], "fragment": d["c_fragments"][order], "damaged": damaged_now}))
    return rows, snapshots, bonds0


def read_run_record(dem):
    path = os.path.join(dem, "post", "run.json")
    if not os.path.isfile(path):
        raise SystemExit("post_ice_resistance: %s not found: run the case with scripts/run_ship_case.py "
                         "(it records the run's inputs there)" % path)
    with open(path) as f:
        return json.load(f)


def summarize(dem):
    """The summary of the run in the case's DEM folder (see the module's doc); also
    returns what the plots need."""
    run = read_run_record(dem)
    params, mat, speed = run["parameters"], run["materials"], run["ship_speed_m_s"]
    with open(os.path.join(dem, "hull.json")) as f:
        hull = json.load(f)["parameters"]
    with open(os.path.join(dem, "ice.json")) as f:
        ice = json.load(f)
    post = os.path.join(dem, "post")
    path = os.path.join(post, "resistance.txt")
    if not os.path.isfile(path):
        raise SystemExit("post_ice_resistance: %s not found: run the case first" % path)
    data = np.loadtxt(path, comments="#", ndmin=2)
    t, stem_x, resistance = data[:, 0], data[:, 1], -data[:, 2]

    t_contact, t_bow_in, t_far_edge, l_c = averaging_window(params, speed, hull, ice, mat)
    summary = {"speed_kn": float(params["speed_kn"]), "thickness_m": ice["thickness"],
               "particles": ice["particles"], "t_first_contact_s": t_contact, "t_bow_in_s": t_bow_in,
               "characteristic_length_m": l_c, "t_far_edge_s": t_far_edge,
               "t_end_s": float(t[-1]), "bonds_broken": float(data[-1, 6])}
    stats, after = resistance_statistics(t, resistance, t_contact, t_bow_in, t_far_edge)
    summary.update(stats)
    # the first impact: while the stem advances one sphere diameter past the ice edge
    first = (t >= t_contact) & (t <= t_contact + case.number(params, "diameter") / speed)
    summary["first_contact_peak_N"] = float(resistance[first].max()) if first.any() else 0.0
    summary["basis"] = window_basis(after.sum() >= 2, t[-1], t_bow_in, t_far_edge, l_c)

    extent, _ = damage_extent(post, 0.5 * case.number(params, "sheet_width"), case.number(params, "sheet_length"),
                              case.number(params, "diameter"))
    summary.update((k, v) for k, v in extent.items() if k != "damaged_next_to_tethered_edges_fraction")
    dt = case.number(params, "dt")
    record = read_broken_bonds(post)
    rows, snapshots, bonds0 = crack_sequence(post, dt, t, stem_x, record)
    if rows:
        if record is not None:
            t_break = float(record[0].min() * dt) if len(record[0]) else None
        else:
            broken = data[:, 6] > 0
            t_break = float(t[broken][0]) if broken.any() else None
        t_piece = next((r["t"] for r in rows if r["pieces"] > 0), None)
        summary["crack_sequence"] = {"t_first_bond_broken_s": t_break, "t_first_piece_s": t_piece,
                                     "piece_min_particles": PIECE, "dumps": rows}
    summary["lindqvist_N"] = lindqvist.resistance(hull["length"], hull["breadth"], hull["draught"], hull["stem_angle"],
                                                  hull["waterline_angle"], ice["thickness"], speed,
                                                  youngs_modulus=mat["flexural_modulus"],
                                                  poisson=mat["flexural_poisson"], rho_ice=mat["rho_ice"],
                                                  rho_water=mat["rho_water"], friction=mat["ice_friction"],
                                                  g=mat["gravity"])["total"]
    summary["inputs"] = {"run": run, "hull": hull, "ice": ice}
    plot_data = dict(t=t, stem_x=stem_x, resistance=resistance, after=after, snapshots=snapshots, bonds0=bonds0,
                     extent=extent, params=params, hull_stl=os.path.join(dem, "hull.stl"))
    return summary, plot_data


def report(summary, extent, half_width):
    """The summary as the lines the runner prints."""
    out = ["ice resistance, %s:" % summary["basis"],
           "  mean %.3g MN, max %.3g MN (%d particles, %.2f m ice, %.1f kn, %.0f bonds broken)"
           % (summary["mean_ice_resistance_N"] / 1e6, summary["max_ice_resistance_N"] / 1e6, summary["particles"],
              summary["thickness_m"], summary["speed_kn"], summary["bonds_broken"])]
    if "half_window_means_N" in summary:
        out.append("  means of the window's two halves: %.3g and %.3g MN (a steady mean has them close)"
                   % tuple(m / 1e6 for m in summary["half_window_means_N"]))
        out.append("  standard error of the mean %.2g MN (%.0f %%), from %d batch means: %s MN"
                   % (summary["mean_standard_error_N"] / 1e6, 100 * summary["mean_standard_error_N"]
                      / summary["mean_ice_resistance_N"], BATCHES,
                      ", ".join("%.3g" % (b / 1e6) for b in summary["batch_means_N"])))
    if extent:
        out.append("  %d particles lost bonds; 95 %% of them within |y| = %.1f m of the sheet's %.1f m half width; "
                   "%d next to the tethered edges%s"
                   % (extent["damaged_particles"], extent["damage_half_width_m"], half_width,
                      extent["damaged_next_to_tethered_edges"],
                      " (the sheet is too small)" if extent["damaged_next_to_tethered_edges_fraction"] > 0.05 else ""))
    if "crack_sequence" in summary:
        cs = summary["crack_sequence"]
        out.append("  crack sequence: first bond broken at %s s, first piece (>= %d particles) cut out at %s s"
                   % ("%.2f" % cs["t_first_bond_broken_s"] if cs["t_first_bond_broken_s"] is not None else "-", PIECE,
                      "%.1f" % cs["t_first_piece_s"] if cs["t_first_piece_s"] is not None else "-"))
        out.append("     t (s)  damaged  ahead of stem (m)  half width (m)  pieces  largest piece"
                   "  broken: tension  shear")
        for r in cs["dumps"]:
            out.append("  %8.1f  %7d  %17.1f  %14.1f  %6d  %13d  %15s  %5s"
                       % (r["t"], r["damaged"], r["damage_ahead_of_stem_m"], r["damage_half_width_m"], r["pieces"],
                          r["largest_piece"], r.get("bonds_broken_in_tension", "-"), r.get("bonds_broken_in_shear", "-")))
    out.append("  Lindqvist (1989): %.3g MN; %s" % (summary["lindqvist_N"] / 1e6,
                                                 reference.describe(summary["speed_kn"], summary["thickness_m"])))
    return out


def plot_resistance(path, summary, plot_data):
    """The resistance history with the window (or, on a run too short for one, the time since
    first contact), its mean, the running mean, Lindqvist's value and the published values
    at this speed and thickness."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    t, resistance, after = plot_data["t"], plot_data["resistance"], plot_data["after"]
    t_bow_in, t_far_edge = summary["t_bow_in_s"], summary["t_far_edge_s"]
    empirical = summary["lindqvist_N"]
    fig, ax = plt.subplots(figsize=(8, 4))
    ax.plot(t, resistance / 1e6, lw=0.8, label="ice resistance (DEM)")
    ax.axvline(t_bow_in, color="gray", ls=":", label="whole bow in ice")
    if t_far_edge < t[-1]:
        ax.axvline(t_far_edge, color="gray", ls="-.", lw=0.8, label="stem l_c from the far edge")
    mean = summary["mean_ice_resistance_N"] / 1e6
    if after.sum() >= 2:
        window = resistance[after]
        error = summary["mean_standard_error_N"] / 1e6
        ax.hlines(mean, t_bow_in, min(t_far_edge, t[-1]), colors="red", linestyles="--",
                  label="mean %.2f +- %.2f MN (standard error)" % (mean, error))
        ax.plot(t[after], np.cumsum(window) / np.arange(1, len(window) + 1) / 1e6, color="red", lw=0.8,
                label="running mean since the whole bow is in")
    else:
        ax.hlines(mean, summary["t_first_contact_s"], t[-1], colors="red", linestyles="--",
                  label="mean since first contact %.2f MN (no window: too short)" % mean)
    ax.axhline(empirical / 1e6, color="green", ls="-.", lw=0.8, label="Lindqvist %.2f MN" % (empirical / 1e6))
    for (label, value), style in zip(reference.published(summary["speed_kn"], summary["thickness_m"]).items(),
                                     ("-", "--")):
        ax.axhline(value / 1e6, color="purple", ls=style, lw=0.8, label="%s %.1f MN" % (label, value / 1e6))
    ax.set_xlabel("time (s)")
    ax.set_ylabel("ice resistance (MN)")
    ax.set_title("%.1f kn, %.2f m level ice" % (summary["speed_kn"], summary["thickness_m"]))
    ax.legend(loc="upper left", fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def plot_snapshots(path, summary, plot_data):
    """Top views of the sheet as the paper's Figure 9: the sheet grey, particles that lost
    bonds red (the cracks), each piece in its own colour, loose particles black; the stem
    as a dashed line. Dumps: the first at or after the first broken bond, the first piece,
    the whole bow in the ice, the end of the averaging window; and the last."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    params, snapshots, bonds0 = plot_data["params"], plot_data["snapshots"], plot_data["bonds0"]
    waterline = hull_geometry.slice_plane(stl.read_stl(plot_data["hull_stl"]), 2, 0.0)[:, :, :2]
    diameter = case.number(params, "diameter")
    rows = summary["crack_sequence"]["dumps"]
    gap = case.number(params, "start_gap")
    length, half_width = case.number(params, "sheet_length"), 0.5 * case.number(params, "sheet_width")
    times = [r["t"] for r in rows]
    wanted = [summary["crack_sequence"]["t_first_bond_broken_s"], summary["crack_sequence"]["t_first_piece_s"],
              summary["t_bow_in_s"], summary["t_far_edge_s"]]
    picks = sorted({next((k for k, tk in enumerate(times) if tk >= w - 1e-9), len(times) - 1)
                    for w in wanted if w is not None} | {len(times) - 1})
    nrows = (len(picks) + 1) // 2
    width = 6.0
    height = width * (2 * half_width + 10) / (length + gap + 10)
    fig, axes = plt.subplots(nrows, 2, figsize=(2 * width, (height + 0.9) * nrows), squeeze=False)
    # marker area (points^2) of a sphere of the run's diameter at the axes' scale
    points_per_metre = 72.0 * 0.8 * width / (length + gap + 10)
    area = (diameter * points_per_metre) ** 2
    for ax in axes.flat[len(picks):]:
        ax.set_visible(False)
    for ax, k in zip(axes.flat, picks):
        when, d = snapshots[k]
        _, inverse, counts = np.unique(d["fragment"], return_inverse=True, return_counts=True)
        size = counts[inverse]
        sheet = size == counts.max()
        piece = ~sheet & (size >= 2)
        loose = (size == 1) & (bonds0 > 0)
        crack = sheet & d["damaged"]
        ax.scatter(d["x"][sheet, 0], d["x"][sheet, 1], s=area, c="0.75", lw=0, label="intact sheet")
        ax.scatter(d["x"][crack, 0], d["x"][crack, 1], s=area, c="red", lw=0, label="damaged (lost bonds)")
        ax.scatter(d["x"][piece, 0], d["x"][piece, 1], s=area, c=inverse[piece] % 20, cmap="tab20", lw=0,
                   label="pieces (one colour each)")
        ax.scatter(d["x"][loose, 0], d["x"][loose, 1], s=area, c="k", lw=0, label="loose particles")
        for seg in waterline + [rows[k]["stem_x"], 0.0]:
            ax.plot(seg[:, 0], seg[:, 1], color="navy", lw=0.8)
        ax.set_aspect("equal")
        ax.set_xlim(-gap - 5, length + 5)
        ax.set_ylim(-half_width - 5, half_width + 5)
        ax.set_title("t = %.1f s: %d damaged particles, %d pieces; hull waterline in blue"
                     % (when, rows[k]["damaged"], rows[k]["pieces"]), fontsize=9)
        ax.set_xlabel("x along the track (m)", fontsize=8)
        ax.set_ylabel("y (m)", fontsize=8)
        ax.tick_params(labelsize=7)
    handles, labels = axes.flat[0].get_legend_handles_labels()
    legend = fig.legend(handles, labels, loc="lower center", ncol=4, fontsize=8)
    for handle in legend.legend_handles if hasattr(legend, "legend_handles") else legend.legendHandles:
        handle.set_sizes([20.0])
    fig.tight_layout(rect=(0, 0.05, 1, 1))
    fig.savefig(path, dpi=110)
    plt.close(fig)


def post_process(dem):
    """Summarizes the run, writes post/summary.json and the plots, prints the report."""
    summary, plot_data = summarize(dem)
    post = os.path.join(dem, "post")
    for line in report(summary, plot_data["extent"], 0.5 * case.number(plot_data["params"], "sheet_width")):
        print(line)
    with open(os.path.join(post, "summary.json"), "w") as f:
        json.dump(summary, f, indent=1)
    plot_resistance(os.path.join(post, "resistance.png"), summary, plot_data)
    print("  plot: %s" % os.path.join(post, "resistance.png"))
    if plot_data["snapshots"]:
        plot_snapshots(os.path.join(post, "ice_snapshots.png"), summary, plot_data)
        print("  ice top views: %s" % os.path.join(post, "ice_snapshots.png"))
    return summary
