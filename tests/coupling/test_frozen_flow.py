#!/usr/bin/python3
"""`fix fluid/force frozen_flow` in LIGGGHTS against analytic solutions, on a flow grid
carried with the ship (stem at -5 m at t = 0, 2 m/s) and mirrored in y = 0
(icefoam.flow_grid writes it; format docs/reference/flow_grid.md). Floating spheres of
d = 0.75 m at their Archimedes draft, rho_i 900, rho_w 1025 kg/m^3, C_d 0.5, dt 1e-4 s:

  current   uniform water velocity U = 1 m/s along +x on every node; a sphere released at
            rest on the mirrored half (y < 0) relaxes to it by quadratic drag:
            x(t) = x0 + U t - (m/k) ln(1 + k U t / m), k = 1/2 rho_w C_d phi pi r^2,
            phi = rho_i/rho_w (tol 1e-4 of the travel; update_every 10, hold field).
  pressure  a linear non-hydrostatic pressure gradient g = (a + b x_s, c y_s, 0) in ship
            coordinates x_s = x - stem(t), y_s = |y|; the fix's pressure force on a sphere
            at y < 0 must be -V_sub (g_x, -g_y) at its ship-frame position at every printed
            step while the grid moves past it (relative tol 1e-9).
  ranks     the same run on 2 ranks (box split at x = 0, the current sphere crosses it):
            identical trajectories (1e-9 m).
  errors    a grid made for another speed, a missing file, a grid that misses the ice,
            keywords of the other field style: clear messages.

Usage: test_frozen_flow.py BINARY WORKDIR"""
import math
import os
import sys

import numpy as np

from icefoam import flow_grid, liggghts, testing

R, RHO_I, RHO_W, G, CD, DT = 0.375, 900.0, 1025.0, 9.81, 0.5, 1e-4
STEM0, V = -5.0, 2.0
U = 1.0
A_GX, B_GX, C_GY = 30.0, -2.0, 5.0
MASS = RHO_I * 4.0 / 3.0 * math.pi * R ** 3
PHI = RHO_I / RHO_W
K_DRAG = 0.5 * RHO_W * CD * PHI * math.pi * R ** 2
ORIGIN, SPACING, COUNTS = (-20.0, 0.0, -4.01), (1.0, 1.0, 0.5), (31, 11, 9)   # top layer z = -0.01


def cap_volume(h):
    s = min(max(R - h, 0.0), 2.0 * R)
    return math.pi * s * s * (3.0 * R - s) / 3.0


def equilibrium_z():
    lo, hi = -R, R
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if cap_volume(mid) > PHI * 4.0 / 3.0 * math.pi * R ** 3 else (lo, mid)
    return 0.5 * (lo + hi)


def write_grid(path, field, speed=V):
    x, y, z = (ORIGIN[a] + SPACING[a] * np.arange(COUNTS[a]) for a in range(3))
    Z, Y, X = np.meshgrid(z, y, x, indexing="ij")
    flow_grid.write(path, ORIGIN, SPACING, field(X, Y, Z), speed, "0" * 64, mirror_y=True,
                    comment="test_frozen_flow.py")


def current(X, Y, Z):
    v = np.zeros(X.shape + (6,))
    v[..., 0] = U
    return v


def pressure(X, Y, Z):
    v = np.zeros(X.shape + (6,))
    v[..., 3] = A_GX + B_GX * X
    v[..., 4] = C_GY * Y
    return v


Z_EQ = equilibrium_z()
SCRIPT = liggghts.PREAMBLE.format(box="-30 30 -10 10 -3 3", procs="{procs}") + liggghts.ice_contact() + """
create_atoms 1 single -1 -3 {z} units box
create_atoms 1 single 3 -2 {z} units box
set group all diameter {d} density {rho_i}
group current id 1
group pressure id 2
timestep {dt}
fix cur current fluid/force frozen_flow current.grid stem {stem0} velocity {v} density {rho_w} gravity {g} drag {cd} update_every 10 hold field
fix prs pressure fluid/force frozen_flow pressure.grid stem {stem0} velocity {v} density {rho_w} gravity {g} drag 0
fix integ all nve/sphere
fix grav all gravity {g} vector 0 0 -1
variable t equal step*dt
fix out all print 1000 "${{t}} $(x[1]) $(x[2]) $(y[2]) $(f_prs[9]) $(f_prs[10]) $(f_prs[5]) $(z[1])" file track.txt screen no
run 100000
"""


def script(procs):
    return SCRIPT.format(procs=procs, z=repr(Z_EQ), d=2 * R, rho_i=RHO_I, dt=DT, stem0=STEM0, v=V, rho_w=RHO_W,
                         g=G, cd=CD)


def run(nprocs, workdir):
    os.makedirs(workdir, exist_ok=True)
    write_grid(os.path.join(workdir, "current.grid"), current)
    write_grid(os.path.join(workdir, "pressure.grid"), pressure)
    liggghts.run(BINARY, script("2 1 1" if nprocs == 2 else "1 1 1"), nprocs=nprocs, workdir=workdir)
    return np.loadtxt(os.path.join(workdir, "track.txt"))


BINARY, WORK = sys.argv[1], sys.argv[2]
track = run(1, os.path.join(WORK, "np1"))
t, x1, x2, y2, fpx, fpy, vsub, z1 = track.T

exact = -1.0 + U * t - MASS / K_DRAG * np.log1p(K_DRAG * U * t / MASS)
err = np.max(np.abs(x1 - exact)) / (exact[-1] + 1.0)
testing.check(err < 1e-4, "a sphere released into a uniform 1 m/s current follows the quadratic-drag solution",
              "largest error %.2e of its %.2f m travel over %.0f s (drag time m/(kU) = %.2f s)"
              % (err, exact[-1] + 1.0, t[-1], MASS / K_DRAG / U))
testing.check(np.max(np.abs(z1 - Z_EQ)) < 1e-6, "it keeps its draft (no vertical flow)",
              "largest heave %.1e m" % np.max(np.abs(z1 - Z_EQ)))

xs = x2 - (STEM0 + V * t)       # ship-frame x of the pressure sphere
want_x = -vsub * (A_GX + B_GX * xs)
want_y = -vsub * (-C_GY * np.abs(y2))   # mirrored half: g_y changes sign
scale = np.max(np.abs(want_x))
testing.check(np.max(np.abs(fpx - want_x)) < 1e-9 * scale and np.max(np.abs(fpy - want_y)) < 1e-9 * scale,
              "pressure force -V grad p at the sphere's ship-frame position on the moving, mirrored grid",
              "x_s from %.1f to %.1f m, F_x from %.0f to %.0f N, largest error %.1e N"
              % (xs[0], xs[-1], want_x[0], want_x[-1], max(np.max(np.abs(fpx - want_x)), np.max(np.abs(fpy - want_y)))))

track2 = run(2, os.path.join(WORK, "np2"))
testing.check(track2.shape == track.shape and np.max(np.abs(track2[:, 1:4] - track[:, 1:4])) < 1e-9,
              "2 ranks give the same trajectories (the current sphere crosses the rank boundary x = 0)",
              "largest difference %.1e m" % np.max(np.abs(track2[:, 1:4] - track[:, 1:4])))

# errors
err_dir = os.path.join(WORK, "errors")
os.makedirs(err_dir, exist_ok=True)
write_grid(os.path.join(err_dir, "current.grid"), current)
write_grid(os.path.join(err_dir, "pressure.grid"), pressure)
write_grid(os.path.join(err_dir, "slow.grid"), current, speed=1.0)
base = script("1 1 1").replace("run 100000", "run 10")
cases = [
    ("a grid made at another speed", base.replace("frozen_flow pressure.grid", "frozen_flow slow.grid"),
     "slow.grid:3: the flow was computed at a ship speed of 1 m/s; this run's ship moves at 2 m/s"),
    ("a missing grid file", base.replace("frozen_flow pressure.grid", "frozen_flow nowhere.grid"),
     "nowhere.grid: cannot open the flow grid file"),
    ("a grid that misses the ice", base.replace("pressure.grid stem %r" % STEM0, "pressure.grid stem -500"),
     "the flow grid misses the ice: none of the 1 particles"),
    ("level with frozen_flow", base.replace("pressure.grid stem", "pressure.grid level 0 stem"),
     "unknown keyword 'level' for frozen_flow; valid: stem velocity"),
    ("frozen_flow without stem", base.replace("pressure.grid stem %r velocity %r" % (STEM0, V), "pressure.grid"),
     "frozen_flow needs 'stem X0'"),
]
for what, text, message in cases:
    try:
        out = liggghts.run(BINARY, text, nprocs=1, workdir=err_dir, expect_fail=True)[1]
    except liggghts.RunError as e:
        out = str(e)
    testing.check(message in out, "refused with a clear message: " + what, message)
testing.finish()
