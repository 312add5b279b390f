#!/usr/bin/python3
"""The smoke case's regression reference and its bands: the ship_smoke case run N times
with the stem's start moved by a few micrometres each (start_gap 2 + k 1e-6 m: far below
anything physical, enough for the contacts' chaos to spread the results as round-off
does), on 2 ranks. Writes tests/cases/reference/ship_smoke.json: the unperturbed run's mean
and maximum ice resistance, broken bonds and the final positions of a few particles, and
for each a band of BAND_SIGMAS standard deviations of the ensemble (at least a floor for
quantities the ensemble does not move), with the ensemble itself; ctest
cases.ship_smoke.run checks a run against it, so that a change in the physics shows.
Usage: bench_smoke_ensemble.py [--members 6] [--out tests/cases/reference/ship_smoke.json]"""
import argparse
import json
import os
import shutil
import subprocess
import tempfile

import numpy as np

from icefoam import paths, report, ship_run

BAND_SIGMAS = 4.0
PARTICLES = (1, 100, 250, 400, 512)        # ids whose final positions are kept
FLOORS = {"mean_ice_resistance_N": 1e3, "max_ice_resistance_N": 1e3, "bonds_broken": 1.0, "position_m": 1e-6}


def run_member(work, k):
    case = os.path.join(work, "m%d" % k)
    ship_run.copy_case("ship_smoke", case)
    gap = "%.7f" % (2.0 + 1e-6 * k)
    subprocess.run([paths.PYTHON, os.path.join(paths.SCRIPTS, "run_ship_case.py"), case, "--no-setup", "--np", "2"]
                   + (["--var", "start_gap", gap] if k else []), check=True, capture_output=True)
    return results(os.path.join(case, "DEM"))


def results(dem):
    """The regression quantities of a ship_smoke run."""
    with open(os.path.join(dem, "post", "summary.json")) as f:
        s = json.load(f)
    final = np.loadtxt(os.path.join(dem, "post", "final.txt"), skiprows=9, ndmin=2)
    by_id = {int(r[0]): r[1:4].tolist() for r in final}
    return {"mean_ice_resistance_N": s["mean_ice_resistance_N"], "max_ice_resistance_N": s["max_ice_resistance_N"],
            "bonds_broken": s["bonds_broken"], "positions_m": {str(i): by_id[i] for i in PARTICLES}}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--members", type=int, default=6)
    ap.add_argument("--out", default=os.path.join(paths.ROOT, "tests", "cases", "reference", "ship_smoke.json"))
    a = ap.parse_args()
    work = tempfile.mkdtemp(prefix="smoke_ensemble_")
    members = [run_member(work, k) for k in range(a.members)]
    ref = members[0]
    bands = {}
    for key in ("mean_ice_resistance_N", "max_ice_resistance_N", "bonds_broken"):
        values = [m[key] for m in members]
        bands[key] = max(BAND_SIGMAS * float(np.std(values, ddof=1)), FLOORS[key])
        print("%-24s %s: band +- %.4g" % (key, " ".join("%.6g" % v for v in values), bands[key]))
    spread = np.array([[m["positions_m"][i] for i in ref["positions_m"]] for m in members])
    bands["position_m"] = max(BAND_SIGMAS * float(spread.std(axis=0, ddof=1).max()), FLOORS["position_m"])
    print("positions: band +- %.3g m" % bands["position_m"])
    os.makedirs(os.path.dirname(a.out), exist_ok=True)
    with open(a.out, "w") as f:
        json.dump({"written_by": report.provenance(), "band_sigmas": BAND_SIGMAS, "reference": ref, "bands": bands,
                   "ensemble": members}, f, indent=1)
    shutil.rmtree(work, ignore_errors=True)
    print("wrote %s" % a.out)


if __name__ == "__main__":
    main()
