// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 icefoam-dem contributors
// Unit tests of the parallel-bond kernel (bond_kernel.h) on two spheres: each load
// against the beam formulas of doc/fix_bond_parallel.txt (Potyondy & Cundall 2004;
// Ni et al. 2020 Eqs. 12-16), rupture at the strengths, and one, two and four bonds
// at a time (lane types double, v2d, v4d) bit for bit the same.
#include <cmath>
#include <cstring>
#include <random>

#include <gtest/gtest.h>

#include "bond_kernel.h"

using namespace IceBond;

namespace {

// the paper's ice: d = 0.75 m spheres in contact, E = 1 GPa, k_n/k_s = 2.5, 3 MPa strengths
const double r0 = 0.375, L0 = 0.75, E = 1e9, RATIO = 2.5, SIGMA_T = 3e6, TAU_S = 3e6;
const double R = r0;  // radius_factor 1
const double A = PI * R * R, I = PI * R * R * R * R / 4, J = 2 * I;
const double KN = E / L0, KS = KN / RATIO;
const double LA = L0 / 2, LB = L0 / 2;  // lever arms to the mid plane
const double DT = 1e-5;
const double kRound = 1e-12;   // relative tolerance of closed forms: rounding only
const double kEdge = 1e-9;     // how far below or above a strength the rupture tests load

const Params params = {1.0, 1.0 / RATIO, SIGMA_T, TAU_S, 0.0, 1.0, DT};
const V3<double> zero = {0, 0, 0};

Sphere<double> sphere(V3<double> x, V3<double> v = zero, V3<double> omega = zero)
{
  return {x, v, omega, r0, 900.0 * 4.0 / 3.0 * PI * r0 * r0 * r0};
}

// a at the origin, b on the x axis at L0 + dx, no history unless given
Result<double> pair(double dx, V3<double> vb, V3<double> wb, History<double> h = {0, zero, 0, zero},
                    const Params &p = params)
{
  const Bond<double> bond = {L0, KN, 1.0, h};
  return bond_kernel<double, false>(Inputs<double>{sphere(zero), sphere({L0 + dx, 0, 0}, vb, wb), bond}, p);
}

RuptureMode mode(const Result<double> &r)
{
  return rupture_mode(r.h, section(1.0, r0, r0), params);
}

void expect_near_rel(double measured, double expected, const char *what)
{
  EXPECT_NEAR(measured, expected, kRound * std::fabs(expected)) << what;
}

void expect_zero(const V3<double> &v, const char *what)
{
  EXPECT_EQ(v.x, 0.0) << what;
  EXPECT_EQ(v.y, 0.0) << what;
  EXPECT_EQ(v.z, 0.0) << what;
}

}  // namespace

// F_n = k_n A (|x_b - x_a| - L0), acting as -F_n n on b; no moment
TEST(BondKernel, AxialStretchIsKnADx)
{
  const double dx = 1e-4;
  const Result<double> r = pair(dx, zero, zero);
  expect_near_rel(r.h.Fn, E / L0 * PI * R * R * dx, "F_n");
  expect_near_rel(r.f_b.x, -KN * A * dx, "force on b");
  EXPECT_EQ(r.f_b.y, 0.0);
  EXPECT_EQ(r.f_b.z, 0.0);
  expect_zero(r.torque_a, "torque on a");
  expect_zero(r.torque_b, "torque on b");
  EXPECT_FALSE(r.broken);
  EXPECT_TRUE(r.finite);
}

// dF_s = -k_s A v_t dt (Eq. 13); the force on b at the mid plane (arm -L_b n) turns b,
// its reaction on a (arm L_a n) turns a the same way
TEST(BondKernel, ShearIncrementIsKsAVtDt)
{
  const double v = 0.5;
  const Result<double> r = pair(0.0, {0, v, 0}, zero);
  const double Fs = -KS * A * v * DT;
  expect_near_rel(r.h.Fs.y, Fs, "F_s");
  EXPECT_EQ(r.h.Fs.x, 0.0);
  EXPECT_EQ(r.h.Fs.z, 0.0);
  EXPECT_EQ(r.h.Fn, 0.0);
  expect_near_rel(r.f_b.y, Fs, "force on b");
  expect_near_rel(r.torque_b.z, -LB * Fs, "torque on b");
  expect_near_rel(r.torque_a.z, -LA * Fs, "torque on a");

  // the increment adds to a shear force carried over in the bond plane
  const double Fs_old = 1e3;
  const Result<double> r2 = pair(0.0, {0, v, 0}, zero, {0, {0, Fs_old, 0}, 0, zero});
  expect_near_rel(r2.h.Fs.y, Fs_old + Fs, "F_s with history");
}

// dM_t = -k_s J (w_rel . n) dt (Eq. 15), J = pi R^4 / 2
TEST(BondKernel, TwistIncrementIsKsJWnDt)
{
  const double w = 0.5;
  const Result<double> r = pair(0.0, zero, {w, 0, 0});
  const double Mt = -KS * PI * R * R * R * R / 2 * w * DT;
  expect_near_rel(r.h.Mt, Mt, "M_t");
  expect_near_rel(r.torque_b.x, Mt, "torque on b");
  expect_near_rel(r.torque_a.x, -Mt, "torque on a");
  expect_zero(r.f_b, "force on b");
  expect_zero(r.h.Mb, "M_b");
}

// dM_b = -k_n I w_rel,s dt (Eq. 16), I = pi R^4 / 4; b's spin also moves its surface
// point at the mid plane by -L_b w x n, which shears the bond: F_s = k_s A L_b w dt
TEST(BondKernel, BendingIncrementIsKnIWsDt)
{
  const double w = 0.5;
  const Result<double> r = pair(0.0, zero, {0, 0, w});
  const double Mb = -KN * PI * R * R * R * R / 4 * w * DT, Fs = KS * A * LB * w * DT;
  expect_near_rel(r.h.Mb.z, Mb, "M_b");
  EXPECT_EQ(r.h.Mb.x, 0.0);
  EXPECT_EQ(r.h.Mb.y, 0.0);
  EXPECT_EQ(r.h.Mt, 0.0);
  expect_near_rel(r.h.Fs.y, Fs, "F_s");
  expect_near_rel(r.torque_b.z, Mb - LB * Fs, "torque on b");
  expect_near_rel(r.torque_a.z, -Mb - LA * Fs, "torque on a");
  // the bending stiffness of test_bond_pair.py: k_n I - k_s A L_a L_b on a, per radian
  expect_near_rel(r.torque_a.z / (w * DT), KN * I - KS * A * LA * LB, "bending stiffness");
}

// sigma = F_n/A + |M_b| R/I reaches sigma_t: F_n alone, M_b alone
TEST(BondKernel, TensileRuptureAtTheStrength)
{
  for (double f : {1 - kEdge, 1 + kEdge}) {
    const bool above = f > 1;
    const Result<double> stretch = pair(SIGMA_T / KN * f, zero, zero);
    EXPECT_EQ(stretch.broken, above) << "stretched to " << f << " sigma_t";
    const Result<double> bent = pair(0.0, zero, zero, {0, zero, 0, {0, 0, SIGMA_T * I / R * f}});
    EXPECT_EQ(bent.broken, above) << "bent to " << f << " sigma_t";
    if (above) {
      EXPECT_EQ(mode(stretch), TENSION);
      EXPECT_EQ(mode(bent), TENSION);
    }
  }
  // compression lowers sigma: far beyond -sigma_t A the bond holds
  EXPECT_FALSE(pair(-3 * SIGMA_T / KN, zero, zero).broken);
}

// tau = |F_s|/A + |M_t| R/J reaches tau_s: F_s alone, M_t alone
TEST(BondKernel, ShearRuptureAtTheStrength)
{
  for (double f : {1 - kEdge, 1 + kEdge}) {
    const bool above = f > 1;
    const Result<double> sheared = pair(0.0, zero, zero, {0, {0, 0, TAU_S * A * f}, 0, zero});
    EXPECT_EQ(sheared.broken, above) << "sheared to " << f << " tau_s";
    const Result<double> twisted = pair(0.0, zero, zero, {0, zero, -TAU_S * J / R * f, zero});
    EXPECT_EQ(twisted.broken, above) << "twisted to " << f << " tau_s";
    if (above) {
      EXPECT_EQ(mode(sheared), SHEAR);
      EXPECT_EQ(mode(twisted), SHEAR);
    }
  }
}

// rupture_moments no: a bending or twisting moment ten times the one that breaks the bond
// leaves it whole, and the forces still break it at their strengths, moments or not
TEST(BondKernel, ForcesOnlyRuptureIgnoresTheMoments)
{
  Params p = params;
  p.moment_rupture = 0.0;
  EXPECT_FALSE(pair(0.0, zero, zero, {0, zero, 0, {0, 0, 10 * SIGMA_T * I / R}}, p).broken);
  EXPECT_FALSE(pair(0.0, zero, zero, {0, zero, -10 * TAU_S * J / R, zero}, p).broken);
  for (double f : {1 - kEdge, 1 + kEdge}) {
    const History<double> moments = {0, zero, 10 * TAU_S * J / R, {0, 10 * SIGMA_T * I / R, 0}};
    const Result<double> stretched = pair(SIGMA_T / KN * f, zero, zero, moments, p);
    EXPECT_EQ(stretched.broken, f > 1) << "stretched to " << f << " sigma_t";
    const History<double> sheared = {0, {0, 0, TAU_S * A * f}, 10 * TAU_S * J / R, {0, 10 * SIGMA_T * I / R, 0}};
    EXPECT_EQ(pair(0.0, zero, zero, sheared, p).broken, f > 1) << "sheared to " << f << " tau_s";
  }
  const Result<double> r = pair(1.1 * SIGMA_T / KN, zero, zero, {0, {0, 0.5 * TAU_S * A, 0}, 0, {0, 0, 10 * SIGMA_T * I / R}}, p);
  ASSERT_TRUE(r.broken);
  EXPECT_EQ(rupture_mode(r.h, section(1.0, r0, r0), p), TENSION);
}

// both criteria exceeded: the larger ratio to its strength names the mode
TEST(BondKernel, RuptureModeIsTheLargerRatio)
{
  const Result<double> more_tension = pair(1.2 * SIGMA_T / KN, zero, zero, {0, {0, 1.1 * TAU_S * A, 0}, 0, zero});
  ASSERT_TRUE(more_tension.broken);
  EXPECT_EQ(mode(more_tension), TENSION);
  const Result<double> more_shear = pair(1.1 * SIGMA_T / KN, zero, zero, {0, {0, 1.2 * TAU_S * A, 0}, 0, zero});
  ASSERT_TRUE(more_shear.broken);
  EXPECT_EQ(mode(more_shear), SHEAR);
}

// a bond's strength factor w scales both strengths
TEST(BondKernel, StrengthFactorScalesTheStrengths)
{
  const double w = 0.8;
  for (double f : {1 - kEdge, 1 + kEdge}) {
    const Bond<double> bond = {L0, KN, w, {0, zero, 0, zero}};
    const Inputs<double> in = {sphere(zero), sphere({L0 + w * SIGMA_T / KN * f, 0, 0}), bond};
    const Result<double> r = bond_kernel<double, false>(in, params);
    EXPECT_EQ(r.broken, f > 1);
  }
}

// Both spheres spin steadily about the bond axis, nothing else moves: the kernel only
// turns the histories (no increments), by theta = 4e-3 a step. Over 10^5 steps their
// lengths stay the same to round-off, 1e-16 a step (a first-order turn v + theta n x v lengthens
// them by sqrt(1 + theta^2) a step: a factor 2.2 here) and they turn by the spin's
// angle, 2 atan(theta/4) twice a step, within theta^3/12 a step.
TEST(BondKernel, SteadySpinKeepsHistoryLengths)
{
  const double spin = 40.0, dt = 1e-4;  // theta = 4e-3
  const V3<double> w = {spin, 0, 0};
  const Bond<double> start = {L0, KN, 1.0, {0, {0, 3e4, 4e4}, 0, {0, -2e3, 1e3}}};
  History<double> h = start.h;
  Params p = params;
  p.dt = dt;
  const int steps = 100000;
  for (int step = 0; step < steps; ++step) {
    const Result<double> r =
        bond_kernel<double, false>(Inputs<double>{sphere(zero, zero, w), sphere({L0, 0, 0}, zero, w), {L0, KN, 1.0, h}}, p);
    h = r.h;
  }
  const double Fs0 = std::sqrt(dot(start.h.Fs, start.h.Fs)), Mb0 = std::sqrt(dot(start.h.Mb, start.h.Mb));
  EXPECT_NEAR(std::sqrt(dot(h.Fs, h.Fs)) / Fs0, 1.0, 1e-10) << "|F_s| after " << steps << " steps";
  EXPECT_NEAR(std::sqrt(dot(h.Mb, h.Mb)) / Mb0, 1.0, 1e-10) << "|M_b| after " << steps << " steps";
  EXPECT_EQ(h.Fs.x, 0.0);
  EXPECT_EQ(h.Mt, 0.0);
  // the turn: angle of F_s about x against the spin's
  const double turned = std::atan2(h.Fs.z, h.Fs.y) - std::atan2(start.h.Fs.z, start.h.Fs.y);
  const double expected = std::remainder(steps * 4.0 * std::atan(0.25 * spin * dt), 2 * PI);
  EXPECT_NEAR(std::remainder(turned - expected, 2 * PI), 0.0, 1e-6);
  EXPECT_NEAR(std::remainder(expected - steps * spin * dt, 2 * PI), 0.0, steps * std::pow(spin * dt, 3) / 12);
}

namespace {

// Random bonds: tilted, stretched or compressed a little, moving and spinning, with
// histories that need rotating into the bond plane.
struct Case {
  Sphere<double> a, b;
  Bond<double> bond;
};

Case random_case(std::mt19937_64 &rng)
{
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  auto vec = [&](double scale) { return V3<double>{scale * u(rng), scale * u(rng), scale * u(rng)}; };
  Case c;
  const double ra = 0.3 + 0.05 * u(rng), rb = 0.3 + 0.05 * u(rng);
  V3<double> dir = vec(1.0);
  dir = (1.0 / std::sqrt(dot(dir, dir))) * dir;
  const double rest = ra + rb;
  c.a = {vec(5.0), vec(0.5), vec(0.5), ra, 500.0 + 100.0 * u(rng)};
  c.b = {c.a.x + (rest * (1.0 + 2e-3 * u(rng))) * dir, vec(0.5), vec(0.5), rb, 500.0 + 100.0 * u(rng)};
  c.bond = {rest, E / rest, 1.0 + 0.2 * u(rng), {1e5 * u(rng), vec(1e5), 1e4 * u(rng), vec(1e4)}};
  return c;
}

// the lanes of T from cases c[0..L)
template <class T> ALWAYS_INLINE Sphere<T> gather_sphere(const Case *c, Sphere<double> Case::*s)
{
  auto g = [&](double Sphere<double>::*m) { return Lanes<T>::gather([&](int l) { return (c[l].*s).*m; }); };
  auto g3 = [&](V3<double> Sphere<double>::*m) {
    return gather3<T>([&](int l) { return &((c[l].*s).*m).x; });
  };
  return {g3(&Sphere<double>::x), g3(&Sphere<double>::v), g3(&Sphere<double>::omega), g(&Sphere<double>::radius),
          g(&Sphere<double>::mass)};
}

template <class T> ALWAYS_INLINE Bond<T> gather_bond(const Case *c)
{
  auto g = [&](double History<double>::*m) { return Lanes<T>::gather([&](int l) { return c[l].bond.h.*m; }); };
  auto g3 = [&](V3<double> History<double>::*m) { return gather3<T>([&](int l) { return &(c[l].bond.h.*m).x; }); };
  return {Lanes<T>::gather([&](int l) { return c[l].bond.rest_length; }),
          Lanes<T>::gather([&](int l) { return c[l].bond.kn; }),
          Lanes<T>::gather([&](int l) { return c[l].bond.strength; }),
          {g(&History<double>::Fn), g3(&History<double>::Fs), g(&History<double>::Mt), g3(&History<double>::Mb)}};
}

// every output of lane l, as the doubles of a scalar result (flags as 0 or 1)
template <class T> std::vector<double> lane_values(const Result<T> &r, int l)
{
  auto v3 = [&](const V3<T> &v) { return std::vector<double>{lane(v.x, l), lane(v.y, l), lane(v.z, l)}; };
  std::vector<double> out;
  for (const V3<T> *v : {&r.f_b, &r.torque_a, &r.torque_b, &r.h.Fs, &r.h.Mb}) {
    const std::vector<double> c = v3(*v);
    out.insert(out.end(), c.begin(), c.end());
  }
  for (const T *v : {&r.h.Fn, &r.h.Mt}) out.push_back(lane(*v, l));
  out.push_back(lane_true(r.broken, l));
  out.push_back(lane_true(r.finite, l));
  return out;
}

template <class T, bool DAMPED> std::vector<std::vector<double> > run_lanes(const Case *c, const Params &p)
{
  const Inputs<T> in = {gather_sphere<T>(c, &Case::a), gather_sphere<T>(c, &Case::b), gather_bond<T>(c)};
  const Result<T> r = bond_kernel<T, DAMPED>(in, p);
  std::vector<std::vector<double> > out;
  for (int l = 0; l < Lanes<T>::L; ++l) out.push_back(lane_values(r, l));
  return out;
}

#ifdef __x86_64__
// as fix bond/parallel runs four lanes where the CPU has AVX2
template <bool DAMPED>
__attribute__((target("avx2"))) std::vector<std::vector<double> > run_avx2(const Case *c, const Params &p)
{
  return run_lanes<v4d, DAMPED>(c, p);
}
#endif

bool same_bits(const std::vector<double> &p, const std::vector<double> &q)
{
  return p.size() == q.size() && std::memcmp(p.data(), q.data(), p.size() * sizeof(double)) == 0;
}

template <bool DAMPED> void expect_lanes_identical(double damping)
{
  std::mt19937_64 rng(12345);
  Params p = params;
  p.damping = damping;
  for (int group = 0; group < 200; ++group) {
    Case c[4];
    for (Case &k : c) k = random_case(rng);
    std::vector<std::vector<double> > scalar;
    for (int l = 0; l < 4; ++l) scalar.push_back(run_lanes<double, DAMPED>(c + l, p)[0]);
    const std::vector<std::vector<double> > v2lo = run_lanes<v2d, DAMPED>(c, p), v2hi = run_lanes<v2d, DAMPED>(c + 2, p);
    const std::vector<std::vector<double> > v4 = run_lanes<v4d, DAMPED>(c, p);
    for (int l = 0; l < 4; ++l) {
      EXPECT_TRUE(same_bits(scalar[l], (l < 2 ? v2lo : v2hi)[l % 2])) << "v2d, group " << group << " lane " << l;
      EXPECT_TRUE(same_bits(scalar[l], v4[l])) << "v4d, group " << group << " lane " << l;
    }
#ifdef __x86_64__
    if (__builtin_cpu_supports("avx2")) {
      const std::vector<std::vector<double> > v4avx = run_avx2<DAMPED>(c, p);
      for (int l = 0; l < 4; ++l)
        EXPECT_TRUE(same_bits(scalar[l], v4avx[l])) << "v4d (AVX2), group " << group << " lane " << l;
    }
#endif
  }
}

}  // namespace

TEST(BondKernel, LanesBitIdentical)
{
  expect_lanes_identical<false>(0.0);
}

TEST(BondKernel, LanesBitIdenticalDamped)
{
  expect_lanes_identical<true>(0.3);
}
