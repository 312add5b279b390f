#!/usr/bin/python3
"""Flexural strength of a bonded ice beam against the bond strength (issue 3).

For each packing (random, hcp) and layer count N, a bar is cut from level ice
with scripts/make_level_ice.py (default 12 m long, 2 m wide, N layers of 0.75 m
spheres, free side faces), bonded with fix bond/parallel (by default the paper's
bond: E = 1 GPa, k_n/k_s = 2.5, sigma_t = tau_s = 3 MPa, radius min(r), moments in
the rupture criterion, gap 0.01 d; the --diameter and --bond-* options change them)
and broken in three-point bending, no gravity, no water:

  supports  two frictionless rigid rollers under the bar (wall/gran primitive
            ycylinder, radius 0.2 m, axis along y) at x = inset and L - inset
            (inset 0.75 m random; hcp: the inset within 0.375 m of 0.75 m at
            which a roller touches the most bottom spheres, i.e. midway between
            the staggered rows), placed so the lowest sphere just touches; they
            push only and carry no moment: a simply supported span S.
  load      the top spheres within 0.53 d of x = L/2 (0.4 m) are moved rigidly down at a
            constant slow speed (fix move linear, default 0.01 m/s); the load F
            is the z force the rest of the bar exerts on them, fcm(middle,z),
            printed as its mean over each print interval.

The run stops once the load has fallen below 30 % of its peak after bonds broke
(or at --max-deflection of travel). Beam theory for a rectangular section gives

  sigma = 3 F S / (2 b h^2)

with h the sheet thickness from make_level_ice's json (N d random,
d (1 + (N - 1) sqrt(2/3)) hcp) and b the width over the sphere surfaces
(max(y + r) - min(y - r); the period for a strip).

  sigma_f   first failure: F_max = the load just before the first bond breaks
            (in these beams the first break is also the first load drop)
  peak      the largest load before the collapse (running median over --smooth
            samples, so the ringing after breaks does not count); above F_max
            where the bar carries more load after the first cracks; this part
            depends on the bond damping, sigma_f does not
  E_eff     apparent Euler-Bernoulli modulus k S^3 / (48 I), I = b h^3 / 12,
            from the slope k = dF/d(delta) between 10 % and 50 % of F_max
            (delta = load point travel minus the support spheres'; shear
            deflection is not separated)
  T1        first bending period of the simply supported beam with E_eff,
            2 pi / ((pi/S)^2 sqrt(E_eff I / mu)), mu the mass per length: the
            time to failure / T1 shows how quasi-static the loading is

--geometry strip runs the same test on a strip periodic in y (no side faces,
b = the period, default 3 m; hcp rounds it to 2.598 m): the plate's value,
without the edge spheres' missing bonds.

Prints markdown tables (and puts them into --out, between the markers if the
file has them). Results of one run: docs/validation/flexural_strength.md."""
import argparse
import json
import math
import os
import subprocess
import sys
import tempfile
import time

import numpy as np

from icefoam import ice_sheet, materials, paths, report
from icefoam import liggghts as lr

ROOT = paths.ROOT

D = 0.75    # sphere diameter (m); --diameter sets it
RHO = materials.DEFAULT["rho_ice"]
E_BOND = 1e9
SIGMA_BOND = 3e6
R_ROLLER = 0.2
BONDS = ("fix bonds all bond/parallel youngs_modulus {E:g} stiffness_ratio {ratio:g} tensile_strength {s:g} "
         "shear_strength {s:g} gap {gap:g} radius_factor {radius:g} rupture_moments {moments}")

INPUT = """units si
atom_style granular
atom_modify map array
boundary m {ybc} m
newton off
communicate single vel yes
processors 1 1 1
read_data beam.data
neighbor 0.1 bin
neigh_modify delay 0
hard_particles yes
# type 1 ice, type 2 the rollers (frictionless against ice)
fix m1 all property/global youngsModulus peratomtype 1e9 1e9
fix m2 all property/global poissonsRatio peratomtype 0.3 0.3
fix m3 all property/global coefficientRestitution peratomtypepair 2 0.5 0.5 0.5 0.5
fix m4 all property/global coefficientFriction peratomtypepair 2 0.15 0.0 0.0 0.0
pair_style gran model hertz tangential history
pair_coeff * *
timestep {dt}
{bonds}{damping}
group middle id {middle}
group supL id {supl}
group supR id {supr}
group free subtract all middle
fix integ free nve/sphere
fix load middle move linear 0 0 {vz}
variable t equal time
variable F equal fcm(middle,z)
{support_fixes}
variable zm equal xcm(middle,z)
variable zs equal 0.5*(xcm(supL,z)+xcm(supR,z))
variable nb equal f_bonds[1]
variable nbr equal f_bonds[2]
variable nt equal f_bonds[3]
variable ns equal f_bonds[4]
variable en equal f_bonds[5]
thermo_style custom step time v_F f_bonds[1] f_bonds[2]
thermo {thermo}
# the load printed as its mean over the print interval (the bonds ring at kHz after a break)
fix Fev all ave/time 1 {every} {every} v_F
variable Fe equal f_Fev
fix out all print {every} "${{t}} ${{Fe}} ${{zm}} ${{zs}} ${{nb}} ${{nbr}} ${{nt}} ${{ns}} ${{en}} ${{F}}" file load.txt screen no
# the load averaged over each chunk: the stop test must not trip on the ringing after a break
fix Fav all ave/time 1 {chunk} {chunk} v_F
variable Fa equal f_Fav
dump d0 all custom 1 initial.dump id x y z f_bonds
run 0
undump d0
variable Fpk equal 0.0
variable stop equal "(v_nbr > 0) && (v_Fa < 0.3*v_Fpk)"
variable i loop {chunks}
label loop
run {chunk} pre no post no
if "${{Fa}} > ${{Fpk}}" then "variable Fpk equal ${{Fa}}"
if "${{stop}} > 0.5" then "jump SELF done"
next i
jump SELF loop
label done
# a little more after the stop, so the record shows the collapse
run {post} pre no post no
dump d1 all custom 1 final.dump id x y z f_bonds
run 0
"""


def sh(cmd):
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit("failed: %s\n%s%s" % (" ".join(cmd), p.stdout[-2000:], p.stderr[-2000:]))
    return p.stdout


def build_sheet(args, packing, layers, geom, workdir, seed):
    ly = args.width if geom == "bar" else args.strip_width
    cmd = [os.path.join(paths.SCRIPTS, "make_level_ice.py"), "-o", os.path.join(workdir, "sheet.data"),
           "--packing", packing, "--layers", str(layers), "--diameter", str(D), "--lx", str(args.length),
           "--ly", str(ly), "--x0", "0", "--y0", "0", "--z-bottom", "0", "--seed", str(seed),
           "--json", os.path.join(workdir, "sheet.json"), "--liggghts", args.binary, "-q"]
    if geom == "strip":
        cmd += ["--sides", "periodic"]
    t0 = time.time()
    sh(cmd)
    with open(os.path.join(workdir, "sheet.json")) as f:
        info = json.load(f)
    info["pack_seconds"] = time.time() - t0
    return info, ice_sheet.read_data(os.path.join(workdir, "sheet.data"))


def roller(x, r, xs, tol=None):
    """Axis height of a roller at x = xs that just touches the lowest sphere, and the
    spheres within tol (default 0.02 d) of touching it (the support spheres)."""
    tol = 0.02 * D if tol is None else tol
    reach = r + R_ROLLER
    near = np.abs(x[:, 0] - xs) < reach
    zc = np.min(x[near, 2] - np.sqrt(reach**2 - (x[near, 0] - xs)**2))
    gap = np.hypot(x[:, 0] - xs, x[:, 2] - zc) - reach
    return zc, np.nonzero(gap < tol)[0]


def best_inset(x, r, L):
    """The inset within d/2 of d at which both rollers (at inset and L - inset) touch
    the most bottom spheres at once; ties go to the inset closest to d."""
    best = None
    for inset in D + np.linspace(-0.5 * D, 0.5 * D, 41):
        n = min(len(roller(x, r, xs, tol=1e-3 * D)[1]) for xs in (inset, L - inset))
        key = (n, -abs(inset - D))
        if best is None or key > best[0]:
            best = (key, inset)
    return best[1]


def run_case(args, packing, layers, geom, seed):
    workdir = tempfile.mkdtemp(prefix="flex_%s%d_" % (packing, layers))
    info, data = build_sheet(args, packing, layers, geom, workdir, seed)
    x, ids = data["x"], data["id"]
    r = 0.5 * D
    L = args.length
    h = info["thickness"]
    top = x[:, 2].max() + r
    if geom == "bar":
        b = (x[:, 1].max() + r) - (x[:, 1].min() - r)
        ybc, ybox = "f", (x[:, 1].min() - D, x[:, 1].max() + D)
    else:
        b = info["ly"]
        ybc, ybox = "p", (0.0, info["ly"])
    # the rollers' positions: --inset from the ends; for hcp (default) the inset within
    # d/2 of d where the rollers touch the most bottom spheres at once
    # (the rows of a layer are staggered by d/2 in x: a roller under one sphere touches
    # one row only, one midway between two touches both)
    if args.inset is not None:
        inset = args.inset
    else:
        inset = D if packing == "random" else best_inset(x, r, L)
    xl, xr = inset, L - inset
    zl, supl = roller(x, r, xl)
    zr, supr = roller(x, r, xr)
    S = xr - xl
    # ycylinder arguments: radius, z of the axis, x of the axis
    support_fixes = "\n".join(
        "fix roll%s all wall/gran model hertz tangential history primitive type 2 ycylinder %g %.12g %.12g"
        % (side, R_ROLLER, zc, xc) for side, zc, xc in (("L", zl, xl), ("R", zr, xr)))
    middle = np.nonzero((np.abs(x[:, 0] - 0.5 * L) <= 0.4 / 0.75 * D + 1e-9) & (x[:, 2] + r >= top - 0.1 * D))[0]
    if len(middle) == 0:
        sys.exit("%s %d: no top sphere within 0.53 d of mid-span" % (packing, layers))
    # beam data file with two atom types (type 2 for the rollers)
    box = (x[:, 0].min() - D, x[:, 0].max() + D, ybox[0], ybox[1], min(zl, zr) - R_ROLLER - D, top + D)
    ice_sheet.write_data(os.path.join(workdir, "beam.data"), x, D, RHO, box, "flexural beam", data["type"])
    with open(os.path.join(workdir, "beam.data")) as f:
        text = f.read()
    with open(os.path.join(workdir, "beam.data"), "w") as f:
        f.write(text.replace("\n1 atom types\n", "\n2 atom types\n", 1))
    steps_total = int(round(args.max_deflection / args.speed / args.dt))
    chunk = args.every * 5
    script = INPUT.format(
        ybc=ybc, dt=args.dt, bonds=BONDS.format(E=args.bond_modulus, s=args.bond_strength, ratio=args.bond_stiffness_ratio,
                                          gap=args.bond_gap * D, radius=args.bond_radius_factor, moments=args.bond_rupture_moments),
        damping=" damping %g" % args.bond_damping if args.bond_damping > 0 else "",
        middle=" ".join(str(ids[k]) for k in middle), supl=" ".join(str(ids[k]) for k in supl),
        supr=" ".join(str(ids[k]) for k in supr), support_fixes=support_fixes,
        vz=-args.speed, every=args.every, thermo=chunk * 20, chunk=chunk,
        chunks=max(1, steps_total // chunk), post=chunk * 4)
    t0 = time.time()
    wd, out = lr.run(args.binary, script, nprocs=1, workdir=workdir, timeout=args.timeout)
    seconds = time.time() - t0
    tab = lr.read_table(os.path.join(wd, "load.txt"))
    res = analyse(tab, args, b=b, h=h, S=S, mu=len(x) * RHO * math.pi * D**3 / 6.0 / L)
    # where the bonds broke: the atoms that lost bonds
    f0 = lr.read_dump(os.path.join(wd, "initial.dump"))[-1][1]
    f1 = lr.read_dump(os.path.join(wd, "final.dump"))[-1][1]
    xlost = f0["x"][f0["f_bonds"] - f1["f_bonds"] > 0]
    res.update(
        packing=packing, layers=layers, geometry=geom, seed=seed if packing == "random" else None,
        particles=len(x), thickness=h, width=b, span=S, roller_x=(xl, xr), loaded=len(middle),
        support_spheres=(len(supl), len(supr)),
        coordination=info["mean_coordination"], unbonded=info["unbonded"], speed=args.speed,
        bond_strength=args.bond_strength, bond_damping=args.bond_damping, diameter=D, bond_modulus=args.bond_modulus,
        bond_stiffness_ratio=args.bond_stiffness_ratio, bond_radius_factor=args.bond_radius_factor,
        bond_rupture_moments=args.bond_rupture_moments,
        bonds_per_particle=res["bonds"] / len(x),
        crack_x=(float(xlost.min()), float(xlost.max())) if len(xlost) else None,
        run_seconds=seconds, pack_seconds=info["pack_seconds"], workdir=wd)
    return res


def analyse(tab, args, b, h, S, mu):
    """First failure, peak load and elastic slope from the load record."""
    t, F, zm, zs, nb, nbr, nt, ns = (tab[:, k] for k in range(8))
    delta = (zs - zs[0]) - (zm - zm[0])  # load point down, relative to the support spheres
    n0 = nb[nb > 0][0]                   # the first row is the setup, before the bonds exist
    sig = 3.0 * S / (2.0 * b * h**2)     # sigma per unit load
    broke = np.nonzero(nbr > 0)[0]
    i1 = broke[0] if len(broke) else len(F)
    # first failure: the load just before the first bond breaks (the printed load is the
    # mean over the print interval, so this is a quasi-static value)
    ipk = max(i1 - 1, 0)
    F1 = F[ipk]
    # peak load: running median over --smooth samples (robust to the ringing after
    # breaks), its largest value before the collapse (median below 30 % of its running max)
    w = args.smooth
    pad = np.concatenate([np.full(w // 2, F[0]), F, np.full(w // 2, F[-1])])
    Fm = np.array([np.median(pad[i:i + w]) for i in range(len(F))])
    Fm[:i1] = F[:i1]
    run_max = np.maximum.accumulate(Fm)
    collapse = np.nonzero((np.arange(len(F)) >= i1) & (Fm < 0.3 * run_max))[0]
    end = collapse[0] if len(collapse) else len(F)
    iu = int(np.argmax(Fm[:end]))
    Fu = max(Fm[iu], F1)
    # elastic slope between 10 and 50 % of the first-failure load
    sel = (np.arange(len(F)) < i1) & (F > 0.1 * F1) & (F < 0.5 * F1)
    k = np.polyfit(delta[sel], F[sel], 1)[0] if sel.sum() >= 5 else float("nan")
    I = b * h**3 / 12.0
    E_eff = k * S**3 / (48.0 * I)
    T1 = 2.0 * math.pi / ((math.pi / S)**2 * math.sqrt(E_eff * I / mu)) if k > 0 else float("nan")
    return dict(
        bonds=int(n0), F_max=F1, sigma_f=F1 * sig, ratio=F1 * sig / args.bond_strength,
        t_first_break=t[ipk], delta_first_break=delta[ipk], broken_first=int(nbr[i1]) if i1 < len(F) else 0,
        F_peak=Fu, sigma_peak=Fu * sig, t_peak=t[iu], delta_peak=delta[iu], collapsed=bool(len(collapse)),
        k=k, E_eff=E_eff, T1=T1, t_fail_over_T1=t[ipk] / T1 if T1 > 0 else float("nan"),
        broken=int(nbr[-1]), tension=int(nt[-1]), shear=int(ns[-1]), steps=int(round(t[-1] / args.dt)))


def table(results):
    head = ("| packing | N | geometry | seed | particles | h (m) | b (m) | S (m) | bonds/particle | unbonded | "
            "F_max (kN) | sigma_f (MPa) | sigma_f / sigma_bond | peak load / F_max | E_eff (GPa) | "
            "t_fail / T1 | broken bonds at end: tension / shear | crack x (m) | pack + run (s) |")
    lines = [head, "|" + "---|" * (head.count("|") - 1)]
    for r in results:
        cx = "%.1f-%.1f" % tuple(r["crack_x"]) if r["crack_x"] else "-"
        lines.append(
            "| %s | %d | %s | %s | %d | %.3f | %.3f | %.3f | %.2f | %d | %.0f | %.3f | %.3f | %.2f%s | %.3f | %.0f | "
            "%d / %d | %s | %.0f + %.0f |" % (
                r["packing"], r["layers"], r["geometry"], r["seed"] if r["seed"] is not None else "-",
                r["particles"], r["thickness"], r["width"], r["span"], r["bonds_per_particle"], r["unbonded"],
                r["F_max"] / 1e3, r["sigma_f"] / 1e6, r["ratio"], r["F_peak"] / r["F_max"],
                "" if r["collapsed"] else " (no collapse)", r["E_eff"] / 1e9, r["t_fail_over_T1"],
                r["tension"], r["shear"], cx, r["pack_seconds"], r["run_seconds"]))
    return "\n".join(lines)


def summary(results):
    """Mean (min - max over seeds) per geometry, packing and N."""
    lines = ["| geometry | packing | N | bars | bonds/particle | sigma_f (MPa) | sigma_f / sigma_bond | "
             "peak / sigma_bond | E_eff (GPa) |", "|---|---|---|---|---|---|---|---|---|"]
    keys = []
    for r in results:
        key = (r["geometry"], r["packing"], r["layers"])
        if key not in keys:
            keys.append(key)

    def fmt(rs, name, scale=1.0):
        v = np.array([r[name] for r in rs]) / scale
        return "%.2f" % v[0] if len(v) == 1 else "%.2f (%.2f-%.2f)" % (v.mean(), v.min(), v.max())
    for key in keys:
        rs = [r for r in results if (r["geometry"], r["packing"], r["layers"]) == key]
        for r in rs:
            r["peak_ratio"] = r["sigma_peak"] / r["bond_strength"]
        lines.append("| %s | %s | %d | %d | %s | %s | %s | %s | %s |" % (
            key + (len(rs), fmt(rs, "bonds_per_particle"), fmt(rs, "sigma_f", 1e6), fmt(rs, "ratio"),
                   fmt(rs, "peak_ratio"), fmt(rs, "E_eff", 1e9))))
    return "\n".join(lines)




def main():
    global D
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--binary", default=os.path.join(ROOT, "build", "bin", "liggghts-ice"))
    ap.add_argument("--layers", type=int, nargs="+", default=[1, 2, 3])
    ap.add_argument("--packing", nargs="+", choices=["random", "hcp"], default=["random", "hcp"])
    ap.add_argument("--geometry", nargs="+", choices=["bar", "strip"], default=["bar"],
                    help="bar: free side faces (default); strip: periodic in y")
    ap.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3],
                    help="random packing seeds, one bar each (default 1 2 3)")
    ap.add_argument("--length", type=float, default=12.0, help="bar length L (m), default 12")
    ap.add_argument("--width", type=float, default=2.0, help="bar: sheet width given to make_level_ice (m)")
    ap.add_argument("--strip-width", type=float, default=3.0,
                    help="strip: period in y (m), default 3 (hcp rounds it to 4 rows, 2.598 m; a random "
                    "packing with a period commensurate with the hexagonal lattice, e.g. 2.6 m, can crystallise)")
    ap.add_argument("--inset", type=float, default=None,
                    help="roller distance from the bar ends (m); default: 0.75 random, hcp: searched within "
                    "0.375 m of 0.75 for the most spheres touching")
    ap.add_argument("--diameter", type=float, default=D, help="sphere diameter (m), default 0.75 (the paper's)")
    ap.add_argument("--bond-modulus", type=float, default=E_BOND, help="bond Young's modulus (Pa), default 1e9")
    ap.add_argument("--bond-stiffness-ratio", type=float, default=2.5, help="bond k_n/k_s, default 2.5")
    ap.add_argument("--bond-radius-factor", type=float, default=1.0, help="bond radius / min(r), default 1")
    ap.add_argument("--bond-gap", type=float, default=materials.DEFAULT["bond_gap"],
                    help="bonding gap as a fraction of d (default: materials.in's, 0.01)")
    ap.add_argument("--bond-rupture-moments", choices=["yes", "no"], default="yes",
                    help="whether the moments count toward rupture (default yes)")
    ap.add_argument("--bond-strength", type=float, default=SIGMA_BOND,
                    help="tensile = shear bond strength (Pa), default 3e6 (the paper's)")
    ap.add_argument("--bond-damping", type=float, default=0.1,
                    help="fix bond/parallel damping (fraction of critical), default 0.1: damps the ringing "
                    "after a break; sigma_f (first break) is the same with 0, the ship case's value")
    ap.add_argument("--speed", type=float, default=0.01, help="load point speed (m/s), default 0.01")
    ap.add_argument("--max-deflection", type=float, default=0.3, help="stop at this load point travel (m)")
    ap.add_argument("--dt", type=float, default=5e-5)
    ap.add_argument("--every", type=int, default=100, help="load output interval (steps)")
    ap.add_argument("--smooth", type=int, default=21,
                    help="running-median window of the load for the peak after the first break (samples)")
    ap.add_argument("--timeout", type=float, default=600, help="per LIGGGHTS run (s)")
    ap.add_argument("--json", help="also write all results as JSON here")
    ap.add_argument("--out", help="markdown page for the tables (e.g. docs/validation/flexural_strength.md): "
                    "replaces its section of the script's results (icefoam.report)")
    args = ap.parse_args()
    D = args.diameter
    results = []
    for geom in args.geometry:
        for packing in args.packing:
            for layers in args.layers:
                for seed in (args.seeds if packing == "random" else [0]):
                    r = run_case(args, packing, layers, geom, seed)
                    results.append(r)
                    print("%s %s N=%d seed %s: F_max %.4g N, sigma_f %.4g Pa (ratio %.3f), peak %.4g N, "
                          "E_eff %.3g Pa, t_fail/T1 %.1f, %.1f s (%s)" % (
                              geom, packing, layers, r["seed"], r["F_max"], r["sigma_f"], r["ratio"], r["F_peak"],
                              r["E_eff"], r["t_fail_over_T1"], r["run_seconds"], r["workdir"]), file=sys.stderr)
    text = "%s\n\n%s\n\n%s\n" % (summary(results), "Per bar:", table(results))
    print(text)
    if args.out:
        report.write_section(args.out, "bench_flexural_strength.py", text)
    if args.json:
        with open(args.json, "w") as f:
            json.dump(results, f, indent=1)


if __name__ == "__main__":
    main()
