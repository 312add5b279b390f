#!/usr/bin/python3
"""The ice-resistance post-processing (icefoam.ice_resistance) on inputs whose answers are
known by hand:
 - the averaging window opens when the stem has travelled start_gap + bow_length +
   |z_bottom| / tan(stem angle) and closes one characteristic length l_c before the far
   edge, l_c = (E h^3 / (12 (1 - nu^2) rho_w g))^(1/4);
 - the mean, maximum, half-window means and the batch standard error of a resistance
   history made of five constant batches (exact values);
 - a run too short for a window reports the loads since first contact;
 - the stem position read from the run's samples, between and beyond them (constant speed).
Usage: test_ice_resistance.py"""
import math

import numpy as np

from icefoam import ice_resistance as ir
from icefoam import testing

mat = dict(flexural_modulus=5.4e9, flexural_poisson=0.3, rho_water=1025.0, gravity=9.81)
params = dict(start_gap="2", sheet_length="100")
hull = dict(bow_length=30.0, stem_angle=20.0)
ice = dict(thickness=1.5, z_bottom=-1.3)
speed = 2.5
t_contact, t_bow_in, t_far, l_c = ir.averaging_window(params, speed, hull, ice, mat)
l_c_hand = (5.4e9 * 1.5 ** 3 / (12 * (1 - 0.3 ** 2) * 1025 * 9.81)) ** 0.25
testing.check_close("characteristic length l_c", l_c, l_c_hand, 1e-14)
testing.check_close("first contact at start_gap / V", t_contact, 2 / 2.5, 1e-14)
testing.check_close("whole bow in at (gap + bow length + |z_b| / tan(phi)) / V", t_bow_in,
                    (2 + 30 + 1.3 / math.tan(math.radians(20))) / 2.5, 1e-14)
testing.check_close("window closes at (gap + length - l_c) / V", t_far, (2 + 100 - l_c_hand) / 2.5, 1e-14)

# five equal batches at 1, 2, 3, 4, 5 MN inside the window (1850 samples: 370 each), 9 MN outside:
# mean 3 MN, batch standard error std(1..5 MN) / sqrt(5) = sqrt(0.5) MN, first half (925
# samples: 370 at 1, 370 at 2, 185 at 3 MN) 1.8 MN
t = np.arange(0, 60, 0.01)
inside = (t >= t_bow_in) & (t <= t_far)
r = np.full(len(t), 9e6)
for k, batch in enumerate(np.array_split(np.flatnonzero(inside), 5)):
    r[batch] = (k + 1) * 1e6
stats, after = ir.resistance_statistics(t, r, t_contact, t_bow_in, t_far)
testing.check(np.array_equal(after, inside) and inside.sum() == 1850,
              "the window is the samples from t_bow_in to t_far_edge", "%d samples" % inside.sum())
testing.check_close("mean over the window", stats["mean_ice_resistance_N"], 3e6, 1e-14)
testing.check_close("maximum over the window (not the 9 MN outside)", stats["max_ice_resistance_N"], 5e6, 1e-14)
testing.check_close("standard error = std(batch means) / sqrt(5)", stats["mean_standard_error_N"],
                    math.sqrt(0.5) * 1e6, 1e-12)
testing.check_close("first half-window mean", stats["half_window_means_N"][0], 1.8e6, 1e-14)

short, _ = ir.resistance_statistics(t[t < 5], r[t < 5], t_contact, t_bow_in, t_far)
testing.check("half_window_means_N" not in short and short["mean_ice_resistance_N"] == 9e6,
              "a run that ends before the whole bow is in reports the loads since first contact")
testing.check("before the whole bow is in the ice" in ir.window_basis(False, 5.0, t_bow_in, t_far, l_c),
              "... and says why")

ts = np.array([0.01, 0.02, 0.03])
xs = -2 + 2.5 * ts
testing.check_close("stem at t = 0, before the first sample", ir.stem_at(0.0, ts, xs), -2.0, 1e-14)
testing.check_close("stem between samples", ir.stem_at(0.025, ts, xs), -2 + 2.5 * 0.025, 1e-14)
testing.check_close("stem after the last sample", ir.stem_at(1.0, ts, xs), 0.5, 1e-13)
testing.finish()
