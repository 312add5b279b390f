// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 icefoam-dem contributors
/* The parallel-bond kernel: Potyondy & Cundall (2004) parallel bonds in the incremental
   form of Ni et al. (2020) Eqs. 11-16. Stateless: given the two spheres' state and a
   bond's history it returns the loads on both spheres, the new history and whether the
   bond breaks. It knows nothing of LIGGGHTS; fix bond/parallel gathers its inputs and
   applies its results. Documentation: doc/fix_bond_parallel.txt

   Written once for the lane types of bond_lanes.h: with T = v2d or v4d every lane is
   one bond, and every lane performs the operations of the one-bond form (T = double)
   in the same order, so the results do not depend on the lane width, to the last bit.
   The terms are formed in an order that keeps few of them alive at a time. */

#ifndef ICE_BOND_KERNEL_H
#define ICE_BOND_KERNEL_H

#include <cmath>

#include "bond_lanes.h"

namespace IceBond {

const double PI = 3.14159265358979323846;

// One sphere at the end of a bond (mass only read with damping).
template <class T> struct Sphere {
  V3<T> x, v, omega;
  T radius, mass;
};

// A bond's history: normal force (> 0 in tension), shear force, twisting moment and
// bending moment, all acting on the sphere b (a gets the opposite).
template <class T> struct History {
  T Fn;
  V3<T> Fs;
  T Mt;
  V3<T> Mb;
};

// A bond: its constants and the history at the start of the step.
template <class T> struct Bond {
  T rest_length;  // L0
  T kn;           // normal stiffness per area, E / L0
  T strength;     // strength factor w: the bond's strengths are w sigma_t and w tau_s
  History<T> h;
};

// What the kernel reads besides the two spheres and the bond.
struct Params {
  double radius_factor;     // lambda
  double shear_per_normal;  // k_s / k_n
  double tensile_strength;  // sigma_t
  double shear_strength;    // tau_s
  double damping;           // fraction of critical damping of each bond mode (DAMPED only)
  double moment_rupture;    // 1: the moments count toward rupture (Potyondy & Cundall), 0: the forces only
  double dt;                // the history advances by dt (0: loads at the current state)
};

// The bond's cross-section: R = lambda min(r_a, r_b), A = pi R^2, I = A R^2 / 4, J = 2 I.
template <class T> struct Section {
  T R, A, I, J;
};
template <class T> ALWAYS_INLINE Section<T> section(double radius_factor, const T &ra, const T &rb)
{
  const T R = radius_factor * select(rb < ra, rb, ra);  // std::min(ra, rb)
  const T A = PI * R * R, I = 0.25 * A * R * R;
  return {R, A, I, 2.0 * I};
}

// The rotation about the bond axis by the mean spin of the two spheres over a step,
// theta = spin_dt, and its half, as cos and sin: the half turn in the Cayley form of
// theta/2 (angle 2 atan(theta/4), one division, no trigonometric call), the full turn
// its square. Both are exact rotations (their angles differ from theta/2 and theta by
// O(theta^3)): turning a vector by them keeps its length to round-off.
template <class T> struct Turn {
  T c, s;
};
template <class T> struct Turns {
  Turn<T> full, half;
};
template <class T> ALWAYS_INLINE Turns<T> turns_by(const T &spin_dt)
{
  const T t = 0.25 * spin_dt, t2 = t * t;
  const T inv = 1.0 / (1.0 + t2);
  const T c = (1.0 - t2) * inv, s = (2.0 * t) * inv;
  return {{c * c - s * s, 2.0 * (c * s)}, {c, s}};
}
// v, normal to n, turned about n
template <class T> ALWAYS_INLINE V3<T> turned(const V3<T> &v, const V3<T> &n, const Turn<T> &turn)
{
  return turn.c * v + turn.s * cross(n, v);
}

// Carries a vector that should lie in the plane normal to n into the current
// bond frame: drop its component along n, keep its length, then turn it about n
// by the mean spin of the two spheres over the step (Potyondy & Cundall 2004), an
// exact rotation (turns_by). A lane whose vector has no part normal to n keeps the
// projected vector.
template <class T> ALWAYS_INLINE V3<T> rotate_into_plane(const V3<T> &v_old, const V3<T> &n, const Turn<T> &turn)
{
  const T vn = dot(v_old, n);
  const V3<T> v = v_old - vn * n;
  const T new2 = dot(v, v);
  const auto zero = new2 == 0.0;
  // rescale by sqrt(|v_old|^2 / |v_new|^2) = sqrt(1 + q); the series is exact to
  // round-off (its first neglected term is 5 q^4 / 128) for the tiny q of one step
  const T q = vn * vn / select(zero, Lanes<T>::gather([](int) { return 1.0; }), new2);
  const auto small = q < 1e-4;
  T s = 1.0 + q * (0.5 + q * (-0.125 + 0.0625 * q));
  if (!all(mor(small, zero))) s = select(small, s, vsqrt(1.0 + q));
  const V3<T> t = turned(v, n, Turn<T>{s * turn.c, s * turn.s});
  return {select(zero, v.x, t.x), select(zero, v.y, t.y), select(zero, v.z, t.z)};
}

// Viscous coefficients of the four bond modes at damping ratio beta (fix bond/parallel's
// damping keyword), each 2 beta sqrt(m k) with the mode's stiffness k and the inertia m
// that the mode moves:
//   normal:  k_n A, the reduced mass m_a m_b / (m_a + m_b)
//   shear:   k_s A, the reduced mass of the bond's mid-plane point, which the spins move too
//            (1/m = 1/m_a + 1/m_b + l_a^2/I_a + l_b^2/I_b, lever arms l to the mid plane:
//            m/7 for equal spheres in contact, not m/2)
//   bending: k_n I, twisting: k_s J, the reduced moment of inertia I_a I_b / (I_a + I_b)
// so that each free mode of a pair of equal spheres decays at the ratio beta.
template <class T> struct Damping {
  T cn, cs, cb, ct;
};
template <class T>
ALWAYS_INLINE Damping<T> damping_coefficients(double beta, const T &ma, const T &mb, const T &ra, const T &rb,
                                              const T &la, const T &lb, const T &kn, const T &ks, const Section<T> &s)
{
  const T m_eff = ma * mb / (ma + mb);
  const T Ia = 0.4 * ma * ra * ra, Ib = 0.4 * mb * rb * rb, I_eff = Ia * Ib / (Ia + Ib);
  const T m_shear = 1.0 / ((1.0 + 2.5 * (la * la) / (ra * ra)) / ma + (1.0 + 2.5 * (lb * lb) / (rb * rb)) / mb);
  return {2.0 * beta * vsqrt(m_eff * kn * s.A), 2.0 * beta * vsqrt(m_shear * ks * s.A),
          2.0 * beta * vsqrt(I_eff * kn * s.I), 2.0 * beta * vsqrt(I_eff * ks * s.J)};
}

enum End { END_A, END_B };  // the sphere of lower tag (a) and the other (b)

// The loads of a bond between spheres a (lower tag) and b, and its history advanced by
// p.dt. The kernel reads its inputs from `in` and hands its results to `out` as they are
// formed (so that a fix gathering lanes from memory loads and stores few values ahead):
//   in.x(e), in.v(e), in.omega(e), in.radius(e), in.mass(e)  sphere e = END_A or END_B (mass: DAMPED only)
//   in.rest_length(), in.kn(), in.strength()                 the bond's constants
//   in.Fs(), in.Mt(), in.Mb()                                its history (F_n is in total form)
//   out.moments(Mt, Mb), out.forces(Fn, Fs)                  the new history
//   out.rupture(broken, finite)   the bond breaks in this step (its loads are not to be
//                                 applied); all loads are finite numbers
//   out.loads(f_b, torque_a, torque_b)   force on b (a gets -f_b), and the torques: the
//                                 bond moment plus the moment of the force about each centre
// Inputs<T> and Result<T> below are such an in and out, holding values.
template <class T, bool DAMPED, class In, class Out> ALWAYS_INLINE void bond_kernel(const In &in, Out &out, const Params &p)
{
  const double dt = p.dt;
  const T ra = in.radius(END_A), rb = in.radius(END_B);
  const V3<T> d = in.x(END_B) - in.x(END_A);
  const T r = vsqrt(dot(d, d));
  const V3<T> n = (1.0 / r) * d;  // unit vector from a to b

  const Section<T> s = section(p.radius_factor, ra, rb);
  const T kn = in.kn(), ks = kn * p.shear_per_normal;
  // lever arms from the centres to the bond's mid plane
  const T la = ra + 0.5 * (r - ra - rb), lb = r - la;

  const V3<T> wa = in.omega(END_A), wb = in.omega(END_B);
  // the histories turn with the spheres' mean spin about n; an increment, formed from
  // the mid-step velocities, turns by half of it (a symmetric splitting: turning the
  // increment by the whole step or not at all makes a spinning bond's vibration grow
  // at a rate of order (omega dt)^2 theta per step)
  const Turns<T> turn = turns_by<T>(0.5 * (dot(wa, n) + dot(wb, n)) * dt);
  const V3<T> w_rel = wb - wa;
  const T w_n = dot(w_rel, n);
  const V3<T> w_s = w_rel - w_n * n;
  const V3<T> wb_x_n = cross(wb, n), wa_x_n = cross(wa, n);

  // moments: dM_b = -k_n I w_rel,s dt (Eq. 16), dM_t = -k_s J (w_rel . n) dt (Eq. 15)
  const V3<T> Mb = rotate_into_plane(in.Mb(), n, turn.full) - turned((kn * s.I * dt) * w_s, n, turn.half);
  const T Mt = in.Mt() - ks * s.J * w_n * dt;
  const T Mb2 = dot(Mb, Mb);
  V3<T> moment_b = Mt * n + Mb;  // bond moment on b; a gets the opposite
  out.moments(Mt, Mb);

  // velocity of b's surface point relative to a's, at the mid plane
  const V3<T> vc = (in.v(END_B) - lb * wb_x_n) - (in.v(END_A) + la * wa_x_n);
  const T vn = dot(vc, n);
  const V3<T> vt = vc - vn * n;

  // forces, elastic parts: dF_s = -k_s A v_t dt (Eq. 13), F_n = k_n A (r - L0) (Eq. 12,
  // in total form, the sum of its increments)
  const V3<T> Fs = rotate_into_plane(in.Fs(), n, turn.full) - turned((ks * s.A * dt) * vt, n, turn.half);
  const T Fn = kn * s.A * (r - in.rest_length());
  const T Fs2 = dot(Fs, Fs);
  V3<T> f_b = Fs - Fn * n;
  out.forces(Fn, Fs);

  // Rupture, sigma = F_n/A + m |M_b| R/I > w sigma_t or tau = |F_s|/A + m |M_t| R/J > w tau_s
  // (m = p.moment_rupture, 1 or 0), multiplied through by A R (I = A R^2/4, J = A R^2/2) to
  // need no root or division: 4 m |M_b| > (w sigma_t A - F_n) R  or  |F_s| R > w tau_s A R - 2 m |M_t|.
  const T strength = in.strength();
  const T tension_margin = (p.tensile_strength * strength * s.A - Fn) * s.R;
  const T shear_margin = p.shear_strength * strength * s.A * s.R - (2.0 * p.moment_rupture) * vabs(Mt);
  out.rupture(mor(mor(tension_margin < 0.0, (16.0 * p.moment_rupture) * Mb2 > tension_margin * tension_margin),
                  mor(shear_margin < 0.0, Fs2 * s.R * s.R > shear_margin * shear_margin)),
              is_finite(Fn + Fs2 + Mb2 + Mt));

  if (DAMPED) {  // viscous loads of p.damping times the critical value of each mode
    const Damping<T> c = damping_coefficients(p.damping, in.mass(END_A), in.mass(END_B), ra, rb, la, lb, kn, ks, s);
    f_b = f_b - (c.cn * vn) * n - c.cs * vt;
    moment_b = moment_b - c.cb * w_s - (c.ct * w_n) * n;
  }
  // torque of f_b about b's centre (arm -lb n) and of -f_b about a's centre (arm la n)
  const V3<T> n_x_f = cross(n, f_b);
  out.loads(f_b, -1.0 * moment_b - la * n_x_f, moment_b - lb * n_x_f);
}

enum RuptureMode { TENSION = 1, SHEAR = 2 };

// How a bond of cross-section s that broke with the new history h broke: in tension when
// sigma is the larger fraction of its strength (ties included), else in shear.
inline RuptureMode rupture_mode(const History<double> &h, const Section<double> &s, const Params &p)
{
  const double sigma = h.Fn / s.A + p.moment_rupture * std::sqrt(dot(h.Mb, h.Mb)) * s.R / s.I;
  const double tau = std::sqrt(dot(h.Fs, h.Fs)) / s.A + p.moment_rupture * std::fabs(h.Mt) * s.R / s.J;
  return sigma / p.tensile_strength >= tau / p.shear_strength ? TENSION : SHEAR;
}

// The kernel's inputs held as values.
template <class T> struct Inputs {
  Sphere<T> a, b;
  Bond<T> bond;
  ALWAYS_INLINE const Sphere<T> &sphere(End e) const { return e == END_A ? a : b; }
  ALWAYS_INLINE V3<T> x(End e) const { return sphere(e).x; }
  ALWAYS_INLINE V3<T> v(End e) const { return sphere(e).v; }
  ALWAYS_INLINE V3<T> omega(End e) const { return sphere(e).omega; }
  ALWAYS_INLINE T radius(End e) const { return sphere(e).radius; }
  ALWAYS_INLINE T mass(End e) const { return sphere(e).mass; }
  ALWAYS_INLINE T rest_length() const { return bond.rest_length; }
  ALWAYS_INLINE T kn() const { return bond.kn; }
  ALWAYS_INLINE T strength() const { return bond.strength; }
  ALWAYS_INLINE V3<T> Fs() const { return bond.h.Fs; }
  ALWAYS_INLINE T Mt() const { return bond.h.Mt; }
  ALWAYS_INLINE V3<T> Mb() const { return bond.h.Mb; }
};

// The kernel's results held as values.
template <class T> struct Result {
  History<T> h;
  Mask<T> broken, finite;
  V3<T> f_b, torque_a, torque_b;
  ALWAYS_INLINE void moments(const T &Mt, const V3<T> &Mb) { h.Mt = Mt, h.Mb = Mb; }
  ALWAYS_INLINE void forces(const T &Fn, const V3<T> &Fs) { h.Fn = Fn, h.Fs = Fs; }
  ALWAYS_INLINE void rupture(const Mask<T> &b, const Mask<T> &f) { broken = b, finite = f; }
  ALWAYS_INLINE void loads(const V3<T> &f, const V3<T> &ta, const V3<T> &tb) { f_b = f, torque_a = ta, torque_b = tb; }
};

template <class T, bool DAMPED> ALWAYS_INLINE Result<T> bond_kernel(const Inputs<T> &in, const Params &p)
{
  Result<T> out;
  bond_kernel<T, DAMPED>(in, out, p);
  return out;
}

}  // namespace IceBond

#endif
