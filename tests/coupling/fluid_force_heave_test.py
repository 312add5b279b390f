#!/usr/bin/python3
"""LIGGGHTS checks of `fix fluid/force` (still water) against floating-body physics.

Writes LIGGGHTS inputs, runs build/bin/liggghts-ice under mpirun, parses the
`fix print` output. Pure Python (no numpy), so any python3 runs it.

Ice sphere d = 0.75 m, rho_i = 900 kg/m^3, water rho_w = 1025 kg/m^3, g = 9.81,
C_d = 0.5, dt = 1e-4 s. Spheres 5 m apart in x: they never touch, and with
`-np 2` the box (20 m long in x) is split in x so each rank owns two of them.

physics mode, two runs:
  settle: spheres released from rest with their bottom on the surface (h = +r)
     and fully submerged (centre 0.6 m below the surface), with update_every 1
     and update_every 10. Checks, over the last 6 linear periods:
       - submerged fraction at the mean position = rho_i/rho_w      (tol 1 %)
       - mean buoyancy = weight (momentum balance of a bounded motion) (tol 1 %)
       - the oscillation has decayed to < 10 % of the release offset
       - update_every 10 gives the same draft as update_every 1     (tol 1 %)
  heave: spheres released from rest 3 cm above the equilibrium, with C_d = 0.5
     and C_d = 0. Checks:
       - period vs the linearised heave model of the cap,
         T0 = 2 pi sqrt(m / (rho_w g A_wp(h_eq)))                     (tol 1 %)
         (amplitude correction of the cap's nonlinear stiffness at 3 cm is
         +0.3 %, reported; drag shifts the period by < 0.01 %)
       - the same period with the amplitude correction (Lindstedt, at the
         rms cycle amplitude)                                         (tol 0.2 %)
       - without drag the amplitude stays constant                   (tol 0.5 %)
       - with drag it decays as quadratic damping predicts:
         1/A_n = 1/A_0 + n (8/3) c/m, c = 1/2 rho_w C_d phi_eq pi r^2 (slope tol 5 %)
  hold: released 1 cm above equilibrium, no drag, update_every 200 (0.02 s):
       - `hold field` reproduces update_every 1 (the still-water sample is
         constant)                                                    (1e-12 m)
       - `hold forces` pumps the heave: the held buoyancy lags by Delta/2, so
         A grows by exp(pi omega0 Delta / 2) per cycle                (tol 5 %)
       - and the fix warns about it
     plus two floating spheres launched along +x at 2 m/s across x = 0 (the
     rank boundary with -np 2): travel vs the quadratic-drag solution
     x0 + ln(1 + k v0 t)/k (tol 1e-3 relative), and with hold forces over 200
     steps the same travel (tol 1 %) -- with -np 2 this sphere changes rank
     while holding its loads, which --compare-np checks bit for bit.
  --compare-np N: also run with N ranks and require identical trajectories (1e-9 m).

errors mode: bad `fix fluid/force` lines must stop LIGGGHTS with a message that
names the keyword or value and lists the valid ones; a gravity mismatch warns.
"""
import argparse
import math
import os
import subprocess
import time

from icefoam import liggghts
from icefoam import testing

R = 0.375
RHO_I = 900.0
RHO_W = 1025.0
G = 9.81
CD = 0.5
DT = 1e-4
HOLD_N = 200     # update_every of the hold run: a 0.02 s fluid step
X_SLIDE = -3.0   # start of the spheres launched along +x in the hold run
V_SLIDE = 2.0
V_SPHERE = 4.0 / 3.0 * math.pi * R ** 3
MASS = RHO_I * V_SPHERE
PHI_EQ = RHO_I / RHO_W

def cap_volume(h):
    s = min(max(R - h, 0.0), 2.0 * R)
    return math.pi * s * s * (3.0 * R - s) / 3.0


def waterplane_area(h):
    return math.pi * (R * R - h * h) if abs(h) < R else 0.0


def equilibrium_h():
    lo, hi = -R, R
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if cap_volume(mid) / V_SPHERE > PHI_EQ:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


H_EQ = equilibrium_h()            # the free surface is at z = 0
A_WP = waterplane_area(H_EQ)
T_LIN = 2.0 * math.pi * math.sqrt(MASS / (RHO_W * G * A_WP))


def period_with_amplitude(a):
    """Lindstedt-Poincare period of x'' + w0^2 x + alpha x^2 + beta x^3 = 0 at
    amplitude a, for the cap's restoring force rho_w g (V(s+x) - V(s)),
    x = downward offset, s = submerged depth: alpha/w0^2 = pi (r - s)/A_wp,
    beta/w0^2 = -pi/(3 A_wp); dw/w0 = (3 beta/(8 w0^2) - 5 alpha^2/(12 w0^4)) a^2."""
    s = R - H_EQ
    al = math.pi * (R - s) / A_WP
    be = -math.pi / (3.0 * A_WP)
    return T_LIN / (1.0 + (3.0 * be / 8.0 - 5.0 * al * al / 12.0) * a * a)


HEADER_BOX = """units si
atom_style granular
atom_modify map array
boundary f f f
newton off
communicate single vel yes
region box block -10 10 -2 2 -3 3 units box
create_box 1 box
neighbor 0.1 bin
neigh_modify delay 0
hard_particles yes
"""
HEADER = HEADER_BOX + liggghts.ice_contact()

SPHERE_X = (-7.5, -2.5, 2.5, 7.5)


def make_input(z0s, groups, fix_lines, vectors, steps, every, out, extra_atoms=(), extra_lines=()):
    """Spheres i = 1..4 at (SPHERE_X[i-1], 0, z0s[i-1]), then extra_atoms (x, y, z)."""
    lines = [HEADER]
    for x, y, z in [(x, 0.0, z) for x, z in zip(SPHERE_X, z0s)] + list(extra_atoms):
        lines.append("create_atoms 1 single %g %g %.12g units box" % (x, y, z))
    lines.append("set group all diameter %g density %g" % (2 * R, RHO_I))
    for name, ids in groups.items():
        lines.append("group %s id %s" % (name, " ".join(str(i) for i in ids)))
    lines.append("timestep %g" % DT)
    lines += list(extra_lines)
    lines += fix_lines
    lines.append("fix integ all nve/sphere")
    lines.append("fix grav all gravity %g vector 0 0 -1" % G)
    cols = ["${t}"]
    lines.append("variable t equal time")
    for i in range(1, len(z0s) + len(extra_atoms) + 1):
        lines.append("variable z%d equal z[%d]" % (i, i))
        cols.append("${z%d}" % i)
    for k, v in enumerate(vectors):
        lines.append("variable c%d equal %s" % (k, v))
        cols.append("${c%d}" % k)
    lines.append("thermo %d" % (steps // 10))
    lines.append('fix out all print %d "%s" file %s screen no' % (every, " ".join(cols), out))
    lines.append("run %d" % steps)
    return "\n".join(lines) + "\n"


def run_liggghts(args, np, workdir, name, text):
    os.makedirs(workdir, exist_ok=True)
    with open(os.path.join(workdir, "in." + name), "w") as f:
        f.write(text)
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
               OMPI_MCA_rmaps_base_oversubscribe="1")
    cmd = [args.binary, "-in", "in." + name, "-log", "log." + name]
    if np > 0:  # np = 0: singleton MPI, no launcher (fast for inputs that stop on an error)
        cmd = [args.mpiexec, "-np", str(np)] + cmd
    t0 = time.time()
    p = subprocess.run(cmd, cwd=workdir, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                       timeout=300)
    wall = time.time() - t0
    print("ran %s on %s in %.1f s" % (name, "%d rank(s)" % np if np else "1 rank, no mpirun", wall))
    # LIGGGHTS 3.8's Error::all sometimes appends a random "tip of the day"
    # printed from a destroyed string (bytes that are not UTF-8): replace them
    return p.returncode, p.stdout.decode("utf-8", errors="replace")


def read_table(path):
    rows = []
    with open(path) as f:
        for line in f:
            if line.startswith("#") or not line.strip():
                continue
            rows.append([float(v) for v in line.split()])
    return rows


def run_physics(args, np, tag):
    """Runs settle and heave on np ranks; returns {name: rows}."""
    out = {}
    wd = os.path.join(args.workdir, "np%d" % np)
    z_eq = H_EQ
    common = "still_water level 0 density %g gravity %g" % (RHO_W, G)

    # settle: from h = +r (dry, touching) and fully submerged; update_every 1 and 10
    text = make_input((R, -0.6, R, -0.6), {"g1": (1, 2), "g10": (3, 4)},
                      ["fix ff1 g1 fluid/force %s drag %g update_every 1" % (common, CD),
                       "fix ff10 g10 fluid/force %s drag %g update_every 10" % (common, CD)],
                      ["f_ff1[1]", "f_ff1[5]", "f_ff10[1]", "f_ff10[5]"], 800000, 100, "settle.txt")
    log = run_table(args, np, wd, "settle", text, tag, out)
    if log is None:
        return None

    # heave: small amplitude (3 cm above equilibrium), with and without drag
    z0 = z_eq + 0.03
    text = make_input((z0, z0, z0, z0), {"gd": (1, 3), "gn": (2, 4)},
                      ["fix ffd gd fluid/force %s drag %g" % (common, CD),
                       "fix ffn gn fluid/force %s drag 0" % common],
                      ["f_ffd[1]", "f_ffn[1]"], 400000, 10, "heave.txt")
    log = run_table(args, np, wd, "heave", text, tag, out)
    if log is None:
        return None

    # hold: fluid step of HOLD_N DEM steps, loads held (hold forces) or the
    # fluid sample held and the loads re-evaluated every step (hold field)
    # spheres 5 and 6 float at the draft and are launched along +x at V_SLIDE:
    # they decelerate by drag and cross x = 0 (the rank boundary with -np 2)
    z0 = z_eq + 0.01
    text = make_input((z0, z0, z0, z0), {"h1": (1,), "hforces": (2, 4), "hfield": (3,), "slide1": (5,),
                                         "slideN": (6,)},
                      ["fix ffa h1 fluid/force %s drag 0" % common,
                       "fix ffb hforces fluid/force %s drag 0 update_every %d hold forces" % (common, HOLD_N),
                       "fix ffc hfield fluid/force %s drag 0 update_every %d hold field" % (common, HOLD_N),
                       "fix ffd slide1 fluid/force %s drag %g" % (common, CD),
                       "fix ffe slideN fluid/force %s drag %g update_every %d hold forces" % (common, CD, HOLD_N)],
                      ["x[5]", "x[6]"], 300000, 10, "hold.txt",
                      extra_atoms=[(X_SLIDE, -1.0, z_eq), (X_SLIDE, 1.0, z_eq)],
                      extra_lines=["velocity slide1 set %g 0 0 units box" % V_SLIDE,
                                   "velocity slideN set %g 0 0 units box" % V_SLIDE])
    log = run_table(args, np, wd, "hold", text, tag, out)
    if log is None:
        return None
    out["hold_warned"] = "'hold forces' over %g s" % (HOLD_N * DT) in log
    return out


def run_table(args, np, wd, name, text, tag, out):
    """Runs the input; on success reads its table name.txt into out[name] and returns the log,
    else records a failed check and returns None."""
    rc, log = run_liggghts(args, np, wd, name, text)
    if rc != 0 or "ERROR" in log:
        print(log[-3000:])
        testing.check(False, "%s %s run" % (tag, name), "rc=%d" % rc)
        return None
    out[name] = read_table(os.path.join(wd, name + ".txt"))
    return log


def window(rows, t_from):
    return [r for r in rows if r[0] >= t_from]


def upward_crossings(rows, col, level):
    ts = []
    for a, b in zip(rows, rows[1:]):
        if a[col] < level <= b[col]:
            ts.append(a[0] + (level - a[col]) / (b[col] - a[col]) * (b[0] - a[0]))
    return ts


def analyse_settle(rows, tag):
    t_end = rows[-1][0]
    last = window(rows, t_end - 6 * T_LIN)
    first = window(rows, 0.0)[: len(last)]
    phis = {}
    for i, (label, z0) in enumerate((("from h=+r, N=1", R), ("from below, N=1", -0.6),
                                     ("from h=+r, N=10", R), ("from below, N=10", -0.6))):
        col = 1 + i
        zs = [r[col] for r in last]
        z_mean = sum(zs) / len(zs)
        phi = cap_volume(z_mean) / V_SPHERE
        phis[i] = phi
        testing.check(abs(phi / PHI_EQ - 1.0) < 0.01,
              "%s settle %s: draft phi(mean z) = rho_i/rho_w" % (tag, label),
              "phi = %.5f vs %.5f (%.3f %%), z_mean = %.5f vs z_eq = %.5f m"
              % (phi, PHI_EQ, 100 * (phi / PHI_EQ - 1.0), z_mean, H_EQ))
        amp_last = 0.5 * (max(zs) - min(zs))
        z_first = [r[col] for r in first]
        amp_first = 0.5 * (max(z_first) - min(z_first))
        offset = abs(z0 - H_EQ)
        testing.check(amp_last < 0.1 * offset and amp_last < amp_first,
              "%s settle %s: decayed below 10 %% of release offset" % (tag, label),
              "amplitude %.4f m over the first 6 T, %.4f m over the last 6 T (offset %.3f m)"
              % (amp_first, amp_last, offset))
    weight2 = 2.0 * MASS * G
    for k, (label, col) in enumerate((("N=1", 5), ("N=10", 7))):
        fb = sum(r[col] for r in last) / len(last)
        testing.check(abs(fb / weight2 - 1.0) < 0.01, "%s settle %s: mean buoyancy = weight" % (tag, label),
              "%.2f N vs %.2f N (%.3f %%)" % (fb, weight2, 100 * (fb / weight2 - 1.0)))
        vs = sum(r[col + 1] for r in last) / len(last)
        testing.check(abs(vs / (2 * V_SPHERE) / PHI_EQ - 1.0) < 0.01,
              "%s settle %s: mean submerged volume / total = rho_i/rho_w" % (tag, label),
              "%.5f vs %.5f" % (vs / (2 * V_SPHERE), PHI_EQ))
    for a, b in ((0, 2), (1, 3)):
        testing.check(abs(phis[b] / phis[a] - 1.0) < 0.01,
              "%s settle update_every 10 vs 1 (sphere %d vs %d)" % (tag, b + 1, a + 1), "phi %.5f vs %.5f" % (phis[b], phis[a]))


def cycle_amplitudes(rows, col, crossings):
    amps = []
    j = 0
    for t0, t1 in zip(crossings, crossings[1:]):
        zs = []
        while j < len(rows) and rows[j][0] < t0:
            j += 1
        k = j
        while k < len(rows) and rows[k][0] <= t1:
            zs.append(rows[k][col])
            k += 1
        amps.append(0.5 * (max(zs) - min(zs)))
    return amps


def analyse_heave(rows, tag):
    c_over_m = 0.5 * RHO_W * CD * PHI_EQ * math.pi * R * R / MASS
    slope_expected = 8.0 / 3.0 * c_over_m
    for label, col, drag in (("C_d=0.5 (rank 0)", 1, True), ("C_d=0 (rank 0)", 2, False),
                             ("C_d=0.5 (rank 1 when np=2)", 3, True), ("C_d=0 (rank 1 when np=2)", 4, False)):
        tc = upward_crossings(rows, col, H_EQ)
        n = len(tc) - 1
        if n < 10:
            testing.check(False, "%s heave %s: oscillates" % (tag, label), "%d cycles" % n)
            continue
        period = (tc[-1] - tc[0]) / n
        amps = cycle_amplitudes(rows, col, tc)
        a_rms = math.sqrt(sum(a * a for a in amps) / len(amps))  # the correction goes with A^2
        t_nl = period_with_amplitude(a_rms)
        testing.check(abs(period / T_LIN - 1.0) < 0.01,
              "%s heave %s: period vs linearised cap model" % (tag, label),
              "T = %.5f s vs T0 = %.5f s (%+.3f %%), %d cycles" % (period, T_LIN, 100 * (period / T_LIN - 1), n))
        testing.check(abs(period / t_nl - 1.0) < 0.002,
              "%s heave %s: period with amplitude correction" % (tag, label),
              "T = %.5f s vs T(A_rms = %.4f m) = %.5f s (%+.3f %%)"
              % (period, a_rms, t_nl, 100 * (period / t_nl - 1)))
        if not drag:
            spread = max(abs(a / amps[0] - 1.0) for a in amps)
            testing.check(spread < 0.005, "%s heave %s: amplitude conserved without drag" % (tag, label),
                  "A = %.5f .. %.5f m (max change %.3f %%)" % (min(amps), max(amps), 100 * spread))
        else:
            inv = [1.0 / a for a in amps]
            xs = list(range(len(inv)))
            xm = sum(xs) / len(xs)
            ym = sum(inv) / len(inv)
            slope = sum((x - xm) * (y - ym) for x, y in zip(xs, inv)) / sum((x - xm) ** 2 for x in xs)
            testing.check(abs(slope / slope_expected - 1.0) < 0.05 and amps[-1] < 0.8 * amps[0],
                  "%s heave %s: quadratic-drag decay 1/A_n slope" % (tag, label),
                  "%.4f vs (8/3) c/m = %.4f 1/(m cycle) (%+.2f %%); A %.4f -> %.4f m"
                  % (slope, slope_expected, 100 * (slope / slope_expected - 1), amps[0], amps[-1]))


def analyse_hold(rows, warned, tag):
    ref = [r[1] for r in rows]
    diff = max(abs(r[3] - z) for r, z in zip(rows, ref))
    testing.check(diff < 1e-12, "%s hold field, update_every %d = update_every 1 in still water" % (tag, HOLD_N),
          "max |dz| = %.2e m" % diff)
    # zero-order hold of the buoyancy: delay Delta/2, negative damping
    # zeta = omega Delta / 4, amplitude x exp(pi omega Delta / 2) per cycle
    w0 = 2.0 * math.pi / T_LIN
    delta = HOLD_N * DT
    expected = math.pi * w0 * delta / 2.0
    for label, col in (("sphere 2", 2), ("sphere 4", 4)):
        tc = upward_crossings(rows, col, H_EQ)
        amps = cycle_amplitudes(rows, col, tc)
        logs = [math.log(a) for a in amps]
        xs = list(range(len(logs)))
        xm = sum(xs) / len(xs)
        ym = sum(logs) / len(logs)
        slope = sum((x - xm) * (y - ym) for x, y in zip(xs, logs)) / sum((x - xm) ** 2 for x in xs)
        testing.check(abs(slope / expected - 1.0) < 0.05,
              "%s hold forces (%s): heave grows by exp(pi w0 Delta / 2) per cycle" % (tag, label),
              "ln growth %.4f vs %.4f per cycle (%+.1f %%); A %.4f -> %.4f m over %d cycles"
              % (slope, expected, 100 * (slope / expected - 1), amps[0], amps[-1], len(amps)))
    testing.check(warned, "%s hold forces: the fix warns about the held buoyancy" % tag, "warning %s" % (
        "printed" if warned else "absent"))
    # horizontal drag at the floating draft: x(t) = x0 + ln(1 + k v0 t) / k,
    # k = c / m = 1/2 rho_w C_d phi_eq pi r^2 / m (from v = v0 / (1 + k v0 t));
    # the force uses the half-step velocity of velocity Verlet: O(k v dt) ~ 1e-4 relative
    k = 0.5 * RHO_W * CD * PHI_EQ * math.pi * R * R / MASS
    err = 0.0  # columns: t, z1..z6, x5, x6
    for r in rows:
        x = X_SLIDE + math.log(1.0 + k * V_SLIDE * r[0]) / k
        err = max(err, abs(r[7] - x) / (x - X_SLIDE) if r[0] > 0.1 else 0.0)
    testing.check(err < 1e-3, "%s slide: floating sphere decelerates as v0 / (1 + k v0 t)" % tag,
          "max relative error of the travel %.2e; x %.3f -> %.3f m" % (err, X_SLIDE, rows[-1][7]))
    travel1 = rows[-1][7] - X_SLIDE
    travelN = rows[-1][8] - X_SLIDE
    testing.check(abs(travelN / travel1 - 1.0) < 0.01 and rows[-1][8] > 0.5 and X_SLIDE < -0.5,
          "%s slide: hold forces over %d steps travels as far (tol 1 %%)" % (tag, HOLD_N),
          "%.4f vs %.4f m, crossing x = 0 (the rank boundary with -np 2)" % (travelN, travel1))


def compare_runs(a, b, tag):
    for name in ("settle", "heave", "hold"):
        ra, rb = a[name], b[name]
        same_len = len(ra) == len(rb)
        diff = max(abs(x - y) for p, q in zip(ra, rb) for x, y in zip(p[1:], q[1:])) if same_len else float("inf")
        testing.check(same_len and diff < 1e-9, "%s %s: trajectories identical to 1 rank" % (tag, name),
              "max |dx|, |dz| = %.2e m over %d samples" % (diff, len(ra)))


ERROR_CASES = [
    ("unknown keyword", "drag 0.5 dreg 1",
     ["unknown keyword 'dreg'", "valid: level density gravity drag rotational_damping update_every hold"]),
    ("non-numeric value", "drag abc", ["keyword 'drag' needs a number, got 'abc'"]),
    ("missing value", "drag", ["keyword 'drag' needs a value"]),
    ("bad update_every", "update_every 2.5", ["keyword 'update_every' needs an integer, got '2.5'"]),
    ("update_every < 1", "update_every 0", ["update_every must be >= 1"]),
    ("negative drag", "drag -1", ["drag must be >= 0"]),
    ("bad hold", "hold fluid", ["keyword 'hold' needs 'forces' or 'field', got 'fluid'"]),
]


def run_errors(args):
    wd = os.path.join(args.workdir, "errors")
    base = "fix ff all fluid/force still_water level 0 density %g gravity %g " % (RHO_W, G)
    tail = ["create_atoms 1 single 0 0 0 units box", "set group all diameter 0.75 density 900",
            "timestep 1e-4", "fix integ all nve/sphere"]
    cases = [(label, base + extra, expect) for label, extra, expect in ERROR_CASES]
    cases += [
        ("unknown field style", "fix ff all fluid/force calm_water level 0",
         ["unknown fluid field style 'calm_water'", "valid: still_water"]),
        ("missing level", "fix ff all fluid/force still_water density 1025 gravity 9.81", ["needs 'level z0'"]),
        ("missing density", "fix ff all fluid/force still_water level 0 gravity 9.81", ["needs 'density rho_w'"]),
    ]
    for k, (label, line, expect) in enumerate(cases):
        text = HEADER + "\n".join(tail + [line, "fix grav all gravity 9.81 vector 0 0 -1", "run 0"]) + "\n"
        rc, log = run_liggghts(args, 0, wd, "err%d" % k, text)
        ok = "ERROR" in log and all(e in log for e in expect)
        msg = [l for l in log.splitlines() if "ERROR" in l]
        testing.check(ok, "error: %s" % label, msg[0].strip() if msg else "no ERROR line (rc=%d)" % rc)
    # a good line runs; a gravity that disagrees with fix gravity warns
    for label, g, want_warning in (("valid line runs", G, False), ("gravity mismatch warns", 9.8, True)):
        text = HEADER + "\n".join(tail + [base + "drag 0.5 rotational_damping 0.1 update_every 5",
                                          "fix grav all gravity %g vector 0 0 -1" % g, "run 10"]) + "\n"
        rc, log = run_liggghts(args, 0, wd, "ok_%g" % g, text)
        warned = "WARNING: Fix fluid/force: fix grav accelerates by" in log
        testing.check(rc == 0 and "ERROR" not in log and warned == want_warning, label,
              "rc=%d, warning %s" % (rc, "printed" if warned else "absent"))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--binary", required=True, help="liggghts-ice")
    ap.add_argument("--source-dir", help="project source dir (unused; for symmetry with other tests)")
    ap.add_argument("--workdir", required=True)
    ap.add_argument("--mpiexec", default="mpirun")
    ap.add_argument("--np", type=int, default=1)
    ap.add_argument("--compare-np", type=int, default=0)
    ap.add_argument("--mode", choices=("physics", "errors"), default="physics")
    args = ap.parse_args()
    args.binary = os.path.abspath(args.binary)
    t0 = time.time()

    if args.mode == "errors":
        run_errors(args)
    else:
        print("model: m = %.3f kg, h_eq = %.5f m, A_wp = %.5f m^2, T0 = %.5f s, phi_eq = %.5f"
              % (MASS, H_EQ, A_WP, T_LIN, PHI_EQ))
        tag = "np%d" % args.np
        res = run_physics(args, args.np, tag)
        if res:
            analyse_settle(res["settle"], tag)
            analyse_heave(res["heave"], tag)
            analyse_hold(res["hold"], res["hold_warned"], tag)
            if args.compare_np:
                ref = run_physics(args, args.compare_np, "np%d" % args.compare_np)
                if ref:
                    compare_runs(res, ref, "np%d vs np%d" % (args.np, args.compare_np))
    print("total %.1f s" % (time.time() - t0))
    testing.finish()


if __name__ == "__main__":
    main()
