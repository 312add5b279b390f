#!/usr/bin/python3
"""The 2-rank speedup of a ship case at paper resolution: from restart files of a
completed run (DEM/post/ship.N.restart), the same STEPS steps on 1 and on 2 ranks, in
turn, at several stages of the run (early: the sheet whole; late: broken ice along the
hull); LIGGGHTS's loop time and its split (Pair, Neigh, Comm, Other). Runs in a scratch
copy, so the case's results stay as they are. Nothing else should run meanwhile.
Prints a markdown table; with --out PAGE it replaces the script's section there.
Usage: bench_rank_speedup.py CASE_DIR [--steps 2000] [--stages 0.25 1] [--out docs/validation/dem_cost.md]"""
import argparse
import json
import os
import shutil
import subprocess
import tempfile

from icefoam import liggghts, paths, report, ship_run


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("case")
    parser.add_argument("--steps", type=int, default=2000)
    parser.add_argument("--stages", type=float, nargs="+", default=[0.25, 1.0],
                        help="fractions of the run: the restart nearest to each is the start")
    parser.add_argument("--out")
    a = parser.parse_args()
    dem = os.path.join(os.path.abspath(a.case), "DEM")
    with open(os.path.join(dem, "post", "run.json")) as f:
        record = json.load(f)
    params = record["parameters"]
    restarts = ship_run.whole_restarts(dem)
    last = restarts[-1]
    rows = ["| start (s) | steps | 1 rank (s) | 2 ranks (s) | speedup | 2 ranks: Pair / Other / Comm (s) |",
            "|---|---|---|---|---|---|"]
    for stage in a.stages:
        start = min((s for s in restarts if s < last or stage == 1.0), key=lambda s: abs(s - stage * last))
        if start == last:                      # the last restart: step back so that STEPS remain in the file's run
            start = restarts[-2] if len(restarts) > 1 else last
        work = tempfile.mkdtemp(prefix="bench_speedup_")
        for name in ("in.liggghts", "hull.stl", "ice.data") + (("flow_grid.dat",) if params.get("flow_grid") else ()):
            shutil.copy(os.path.join(dem, name), work)
        os.makedirs(os.path.join(work, "post"))
        shutil.copy(os.path.join(dem, "post", "ship.%d.restart" % start), os.path.join(work, "post"))
        dt = float(params["dt"])
        times = {}
        for np_ in (1, 2):
            run_params = dict(params, run_time=repr((start + a.steps) * dt * (1 + 1e-12)))
            cmd = ["mpirun", "--allow-run-as-root", "-np", str(np_), paths.LIGGGHTS_ICE, "-in", "in.liggghts", "-log",
                   "log.np%d" % np_, "-var", "common", paths.COMMON_DEM, "-var", "ship_speed",
                   repr(record["ship_speed_m_s"]), "-var", "resume_step", str(start)]
            for name, value in ship_run.sheet_and_hull_variables(dem, record).items():
                cmd += ["-var", name, repr(value)]
            for name, value in run_params.items():
                if name != "common":
                    cmd += ["-var", name, value]
            subprocess.run(cmd, cwd=work, env=dict(os.environ, **liggghts.MPI_ENV), check=True,
                           stdout=subprocess.DEVNULL, stderr=subprocess.STDOUT)
            times[np_] = liggghts.loop_time(os.path.join(work, "log.np%d" % np_))
        (t1, _), (t2, parts) = times[1], times[2]
        rows.append("| %.2f | %d | %.1f | %.1f | %.2f | %.1f / %.1f / %.1f |" % (
            start * dt, a.steps, t1, t2, t1 / t2, parts["Pair"], parts["Other"], parts["Comm"]))
        shutil.rmtree(work)
    text = ("Case `%s` (its run at commit %s), %s particles; each row: the same steps from one restart file "
            "on 1 and on 2 ranks, one after the other.\n\n" % (
                os.path.relpath(os.path.abspath(a.case), paths.ROOT), record["commit"],
                json.load(open(os.path.join(dem, "post", "summary.json")))["particles"]) + "\n".join(rows))
    print(text)
    if a.out:
        report.write_section(a.out, "bench_rank_speedup.py", text)


if __name__ == "__main__":
    main()
