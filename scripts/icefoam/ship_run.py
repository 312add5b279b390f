"""Runs a ship-in-level-ice case: makes the hull STL and the ice sheet, runs LIGGGHTS
(liggghts-ice) on the case's DEM/in.liggghts, then post-processes the ice resistance.

The case's DEM/in.liggghts is the one source of its parameters (its 'variable NAME
index VALUE' lines, with cases/common/materials.in for the materials); overrides
NAME VALUE apply to both LIGGGHTS (as liggghts -var) and the Python side."""
import json
import os
import subprocess
import sys
import time

from . import case, ice_resistance, materials, paths, report

REQUIRED = ("speed_kn", "diameter", "layers", "packing", "sheet_length", "sheet_width", "start_gap", "run_time", "dt")


def _step(dem, name, cmd, log):
    start = time.time()
    print("run_ship_case: %s ..." % name, flush=True)
    with open(os.path.join(dem, log), "w") as out:
        p = subprocess.run(cmd, cwd=dem, stdout=out, stderr=subprocess.STDOUT)
    if p.returncode != 0:
        tail = open(os.path.join(dem, log)).read().splitlines()[-25:]
        sys.exit("run_ship_case: step '%s' failed (exit %d); log: %s\n%s"
                 % (name, p.returncode, os.path.join(dem, log), "\n".join(tail)))
    print("run_ship_case: %s done (%.0f s)" % (name, time.time() - start), flush=True)


def case_box(params, hull):
    """The simulation box: it holds the sheet and the hull over its whole path."""
    L, W = case.number(params, "sheet_length"), case.number(params, "sheet_width")
    gap = case.number(params, "start_gap")
    travel = case.ship_speed(params) * case.number(params, "run_time")
    half = max(0.5 * W, 0.5 * hull["breadth"]) + 5.0
    return [hull["x_aft"] - gap - 5.0, max(L, hull["x_stem_head"] - gap + travel) + 5.0,
            -half, half, -hull["draught"] - 5.0, hull["depth"] - hull["draught"] + 5.0]


def record_inputs(dem, params, overrides, np_):
    """Writes DEM/post/run.json: every input of the run and what the runner derives from
    them (the ship speed in m/s, which LIGGGHTS receives as ship_speed), so that the
    post-processing reads the run's own inputs."""
    record = {"case": os.path.dirname(dem), "parameters": params, "overrides": [list(o) for o in overrides],
              "materials": materials.load(overrides), "ship_speed_m_s": case.ship_speed(params), "ranks": np_,
              "commit": report.commit(), "started": time.strftime("%Y-%m-%dT%H:%M:%S%z")}
    os.makedirs(os.path.join(dem, "post"), exist_ok=True)
    with open(os.path.join(dem, "post", "run.json"), "w") as f:
        json.dump(record, f, indent=1)
    return record


def run(case_dir, np_=2, overrides=(), post_only=False):
    dem = os.path.join(os.path.abspath(case_dir), "DEM")
    script = os.path.join(dem, "in.liggghts")
    if not os.path.isfile(script):
        sys.exit("run_ship_case: %s not found (a case folder holds DEM/in.liggghts)" % script)
    if post_only and overrides:
        sys.exit("run_ship_case: --post-only reads the run's inputs from DEM/post/run.json; --var cannot change them")
    params = case.read_params(dem, overrides)
    missing = [k for k in REQUIRED if k not in params]
    if missing:
        sys.exit("run_ship_case: %s lacks 'variable NAME index VALUE' lines for: %s" % (script, " ".join(missing)))
    for k in REQUIRED:
        if k != "packing":
            case.number(params, k)
    if not post_only:
        _step(dem, "hull", [paths.PYTHON, os.path.join(paths.SCRIPTS, "make_hull.py"), "--out", "hull.stl",
                            "--json", "hull.json", "--resolution", params.get("hull_resolution", "1")], "log.hull")
        with open(os.path.join(dem, "hull.json")) as f:
            hull = json.load(f)["parameters"]
        L, W = case.number(params, "sheet_length"), case.number(params, "sheet_width")
        _step(dem, "ice sheet", [paths.PYTHON, os.path.join(paths.SCRIPTS, "make_level_ice.py"), "-o", "ice.data",
                                 "--packing", params["packing"], "--layers", params["layers"],
                                 "--diameter", params["diameter"], "--lx", str(L), "--ly", str(W),
                                 "--x0", "0", "--y0", str(-0.5 * W), "--np", str(np_), "--z-bottom", "hydrostatic",
                                 "--liggghts", paths.LIGGGHTS_ICE, "--box"]
              + ["%g" % b for b in case_box(params, hull)] + ["--json", "ice.json"]
              + (["--tile", "20"] if params["packing"] == "random" and min(L, W) > 30 else []), "log.ice")
        record = record_inputs(dem, params, overrides, np_)
        cmd = ["mpirun", "--allow-run-as-root", "-np", str(np_), paths.LIGGGHTS_ICE,
               "-in", "in.liggghts", "-log", "log.liggghts", "-var", "common", paths.COMMON_DEM,
               "-var", "ship_speed", repr(record["ship_speed_m_s"])]
        for name, value in overrides:
            cmd += ["-var", name, value]
        print("run_ship_case: DEM run (%s) ..." % " ".join(cmd[3:]), flush=True)
        start = time.time()
        p = subprocess.run(cmd, cwd=dem)
        if p.returncode != 0:
            sys.exit("run_ship_case: LIGGGHTS failed (exit %d); log: %s" % (p.returncode, os.path.join(dem, "log.liggghts")))
        print("run_ship_case: DEM run done (%.0f s wall on %d ranks)" % (time.time() - start, np_), flush=True)
    return ice_resistance.post_process(dem)
