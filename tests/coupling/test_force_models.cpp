// SPDX-License-Identifier: GPL-3.0-or-later
// Unit tests of the one-way fluid force models (coupling/, library ice_coupling).
// Each expectation compares a model with independent physics (exact geometry,
// a surface integral of the hydrostatic pressure, an analytic solution of the
// equation of motion) under a stated tolerance.
#include <cmath>
#include <random>
#include <stdexcept>

#include <gtest/gtest.h>

#include "ice_coupling/fluid_field.h"
#include "ice_coupling/force_models.h"

using namespace IceFoam::coupling;
using Eigen::Vector3d;

namespace {

const double r = 0.375;       // paper's ice particle, d = 0.75 m
const double rho_w = 1025.0;
const double rho_i = 900.0;
const double g = 9.81;

// Relative tolerance of exact closed forms: rounding only.
const double kExact = 1e-14;

double rel(double a, double b) { return std::abs(a - b) / std::max(std::abs(b), 1e-300); }

// Vertical force of the hydrostatic water pressure on the wetted surface of a
// sphere (centre at height h above the surface), F_z = -oint p n_z dA, by the
// midpoint rule in the polar angle: independent of the cap-volume formula.
double pressureIntegralFz(const StillWater &water, double radius, double h, int n)
{
  double fz = 0.0;
  const double dtheta = kPi / n;
  for (int k = 0; k < n; ++k) {
    const double theta = (k + 0.5) * dtheta;  // from the top pole
    const double z = water.level() + h + radius * std::cos(theta);
    const double p = water.pressure(Vector3d(0.0, 0.0, z));
    const double dA = 2.0 * kPi * radius * radius * std::sin(theta) * dtheta;
    fz -= p * std::cos(theta) * dA;  // n_z = cos(theta)
  }
  return fz;
}

}  // namespace

// ---------------------------------------------------------------- geometry

TEST(CapVolume, ExactAtCentreLevelsAndFullSphere)
{
  const double full = 4.0 / 3.0 * kPi * r * r * r;
  EXPECT_NEAR(submergedVolume(r, -r), full, kExact * full);             // touches from below
  EXPECT_NEAR(submergedVolume(r, 0.0), 0.5 * full, kExact * full);      // half
  EXPECT_EQ(submergedVolume(r, r), 0.0);                                // touches from above
  EXPECT_NEAR(submergedVolume(r, -3.0 * r), full, kExact * full);       // deep
  EXPECT_EQ(submergedVolume(r, 3.0 * r), 0.0);                          // in the air
  EXPECT_NEAR(sphereVolume(r), full, kExact * full);
  EXPECT_EQ(submergedFraction(r, -2.0 * r), 1.0);
  EXPECT_EQ(submergedFraction(r, 2.0 * r), 0.0);
  EXPECT_NEAR(submergedFraction(r, 0.0), 0.5, kExact);
  EXPECT_DOUBLE_EQ(submergedDepth(r, 0.1), r - 0.1);
  EXPECT_EQ(submergedDepth(r, 5.0), 0.0);
  EXPECT_EQ(submergedDepth(r, -5.0), 2.0 * r);
}

// The cap volume equals the integral of the section areas pi (r^2 - z^2) below
// the surface (Simpson's rule, 2000 panels: error ~1e-13 relative; tol 1e-10).
TEST(CapVolume, MatchesIntegralOfSections)
{
  for (double h : {-0.9 * r, -0.5 * r, -0.2114, 0.1 * r, 0.77 * r}) {
    const int n = 2000;
    const double a = -r, b = -h;  // sphere-frame z from the bottom up to the surface
    const double dz = (b - a) / n;
    double sum = 0.0;
    for (int k = 0; k <= n; ++k) {
      const double z = a + k * dz;
      const double w = (k == 0 || k == n) ? 1.0 : (k % 2 ? 4.0 : 2.0);
      sum += w * kPi * (r * r - z * z);
    }
    const double integral = sum * dz / 3.0;
    EXPECT_NEAR(submergedVolume(r, h), integral, 1e-10 * integral) << "h = " << h;
  }
}

// Monotonic (never grows as the sphere rises) and continuous: Lipschitz with
// constant pi r^2 (|dV/dh| = waterplane area <= pi r^2), checked on a 1e-5 r
// grid across both contact points; the derivative equals -waterplane area
// (central difference, tolerance 1e-6 of pi r^2).
TEST(CapVolume, MonotonicContinuousAndSlopeIsWaterplaneArea)
{
  const double dh = 1e-5 * r;
  const double lip = kPi * r * r;
  double prev = submergedVolume(r, -1.5 * r);
  for (double h = -1.5 * r + dh; h <= 1.5 * r; h += dh) {
    const double v = submergedVolume(r, h);
    ASSERT_LE(v, prev) << "not monotonic at h = " << h;
    ASSERT_LE(prev - v, lip * dh * (1.0 + 1e-9)) << "jump at h = " << h;
    prev = v;
  }
  for (double h : {-0.999 * r, -0.6 * r, -0.2114, 0.0, 0.3 * r, 0.999 * r}) {
    const double e = 1e-6;
    const double slope = (submergedVolume(r, h + e) - submergedVolume(r, h - e)) / (2.0 * e);
    EXPECT_NEAR(-slope, waterplaneArea(r, h), 1e-6 * lip) << "h = " << h;
  }
  // both contact points: volume and slope go to zero (C1 at the surface)
  EXPECT_NEAR(submergedVolume(r, r - 1e-6), 0.0, lip * 1e-6);
  EXPECT_NEAR(submergedVolume(r, -r + 1e-6), sphereVolume(r), lip * 1e-6);
  EXPECT_EQ(waterplaneArea(r, r), 0.0);
  EXPECT_EQ(waterplaneArea(r, -r), 0.0);
}

// ---------------------------------------------------------------- buoyancy

// Archimedes: F = rho_w g V_sub, compared with the surface integral of the
// hydrostatic pressure over the wetted sphere (20000 angle steps: quadrature
// error ~1e-8 relative; tolerance 1e-6).
TEST(Buoyancy, ArchimedesEqualsPressureIntegral)
{
  const StillWater water(0.3, rho_w, g);
  for (double h : {-2.0 * r, -r, -0.2114, 0.0, 0.5 * r, 0.95 * r}) {
    ParticleState p;
    p.radius = r;
    p.position = Vector3d(1.0, -2.0, water.level() + h);
    const FluidForces f = fluidForces(water.sample(p.position), p, ForceModelParameters());
    const double archimedes = rho_w * g * submergedVolume(r, h);
    EXPECT_NEAR(f.buoyancy.z(), archimedes, kExact * archimedes + 1e-300) << "h = " << h;
    EXPECT_EQ(f.buoyancy.x(), 0.0);
    EXPECT_EQ(f.buoyancy.y(), 0.0);
    const double integral = pressureIntegralFz(water, r, h, 20000);
    EXPECT_NEAR(f.force().z(), integral, 1e-6 * rho_w * g * sphereVolume(r)) << "h = " << h;
  }
}

// A floating sphere of density rho_i is in equilibrium where the submerged
// fraction is rho_i / rho_w; for the paper's particle that is at h = -0.21143 m
// (bisection on the closed form here; the LIGGGHTS test checks the dynamics).
TEST(Buoyancy, FloatingEquilibriumBalancesWeight)
{
  double lo = -r, hi = r;
  for (int k = 0; k < 200; ++k) {
    const double mid = 0.5 * (lo + hi);
    (submergedFraction(r, mid) > rho_i / rho_w ? lo : hi) = mid;
  }
  const double h_eq = 0.5 * (lo + hi);
  EXPECT_NEAR(h_eq, -0.211427, 1e-6);
  const double weight = rho_i * sphereVolume(r) * g;
  EXPECT_NEAR(buoyancyForce(rho_w, g, submergedVolume(r, h_eq)).z(), weight, 1e-12 * weight);
}

// ---------------------------------------------------------------- drag

TEST(Drag, SignAndMagnitude)
{
  const double cd = 0.5;
  const double area = kPi * r * r;
  // fully submerged sphere moving at 2 m/s along +x through still water
  const Vector3d u_rel(-2.0, 0.0, 0.0);
  const Vector3d f = dragForce(rho_w, cd, r, 1.0, u_rel);
  EXPECT_NEAR(f.x(), -0.5 * rho_w * cd * area * 4.0, kExact * rho_w * area * 4.0);
  EXPECT_EQ(f.y(), 0.0);
  EXPECT_EQ(f.z(), 0.0);
  // quadratic in speed, linear in C_d and in the submerged fraction
  EXPECT_NEAR(dragForce(rho_w, cd, r, 1.0, 2.0 * u_rel).norm(), 4.0 * f.norm(), kExact * 4.0 * f.norm());
  EXPECT_NEAR(dragForce(rho_w, 2.0 * cd, r, 1.0, u_rel).norm(), 2.0 * f.norm(), kExact * 2.0 * f.norm());
  EXPECT_NEAR(dragForce(rho_w, cd, r, 0.3, u_rel).norm(), 0.3 * f.norm(), kExact * f.norm());
  EXPECT_EQ(dragForce(rho_w, cd, r, 0.0, u_rel).norm(), 0.0);

  // along the relative velocity for any direction: F . u_rel = |F| |u_rel|,
  // so it always opposes the particle's motion through still water
  std::mt19937 rng(7);
  std::normal_distribution<double> n01;
  for (int k = 0; k < 100; ++k) {
    const Vector3d u(n01(rng), n01(rng), n01(rng));
    const Vector3d fd = dragForce(rho_w, cd, r, 0.7, u);
    EXPECT_NEAR(fd.dot(u), fd.norm() * u.norm(), 1e-12 * fd.norm() * u.norm());
    EXPECT_NEAR(fd.norm(), 0.5 * rho_w * cd * 0.7 * area * u.squaredNorm(), 1e-12 * fd.norm());
  }

  // through fluidForces: a current pushes a still particle downstream, a dry one not at all
  const StillWater water(0.0, rho_w, g);
  FluidSample current = water.sample(Vector3d::Zero());
  current.velocity = Vector3d(0.0, 1.5, 0.0);
  ParticleState p;
  p.radius = r;
  p.position = Vector3d(0.0, 0.0, -0.2114);
  const FluidForces ff = fluidForces(current, p, ForceModelParameters());
  const double phi = submergedFraction(r, -0.2114);
  EXPECT_NEAR(ff.drag.y(), 0.5 * rho_w * kDefaultDragCoefficient * phi * area * 2.25, 1e-12 * ff.drag.norm());
  p.position.z() = 2.0 * r;
  EXPECT_EQ(fluidForces(current, p, ForceModelParameters()).force().norm(), 0.0);
}

// m dv/dt = -c |v| v (c = 1/2 rho_w C_d A) has v(t) = v0 / (1 + k v0 t),
// k = c / m. Integrated with RK4 (dt = 1e-3 s, local error ~dt^5) using
// dragForce for the force: tolerance 1e-8 relative over 20 s.
TEST(Drag, RelaxationMatchesQuadraticDragSolution)
{
  const double cd = 0.5, phi = 1.0;
  const double m = rho_i * sphereVolume(r);
  const double k = 0.5 * rho_w * cd * phi * kPi * r * r / m;
  const Vector3d v0(1.2, -0.9, 0.0);  // |v0| = 1.5 m/s
  // -> Vector3d: an Eigen expression of the temporary force would dangle
  auto accel = [&](const Vector3d &v) -> Vector3d { return dragForce(rho_w, cd, r, phi, -v) / m; };
  Vector3d v = v0;
  const double dt = 1e-3;
  double max_err = 0.0;
  for (int step = 1; step <= 20000; ++step) {
    const Vector3d k1 = accel(v), k2 = accel(v + 0.5 * dt * k1), k3 = accel(v + 0.5 * dt * k2),
                   k4 = accel(v + dt * k3);
    v += dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    const double t = step * dt;
    const Vector3d exact = v0 / (1.0 + k * v0.norm() * t);
    max_err = std::max(max_err, (v - exact).norm() / exact.norm());
  }
  EXPECT_LT(max_err, 1e-8);
  EXPECT_LT(v.norm(), 0.1 * v0.norm());  // really decelerated: k v0 t = 17 at 20 s
}

// ---------------------------------------------------------------- rotation

TEST(RotationalDamping, OpposesSpinAndSpinsDownAnalytically)
{
  const Vector3d omega(0.0, 3.0, -4.0);  // |omega| = 5 rad/s
  const double c_r = 0.05, phi = 0.8;
  const Vector3d t = rotationalDampingTorque(rho_w, c_r, r, phi, omega);
  EXPECT_NEAR(t.dot(omega), -t.norm() * omega.norm(), 1e-12 * t.norm() * omega.norm());
  EXPECT_NEAR(t.norm(), c_r * rho_w * std::pow(r, 5) * phi * 25.0, 1e-12 * t.norm());
  EXPECT_EQ(rotationalDampingTorque(rho_w, 0.0, r, phi, omega).norm(), 0.0);

  // off by default; applied through fluidForces when c_r > 0
  const StillWater water(0.0, rho_w, g);
  ParticleState p;
  p.radius = r;
  p.angular_velocity = omega;
  EXPECT_EQ(fluidForces(water.sample(p.position), p, ForceModelParameters()).torque.norm(), 0.0);

  // I dw/dt = -c_r rho_w r^5 phi w^2  ->  w(t) = w0 / (1 + k w0 t), k = c_r rho_w r^5 phi / I
  ForceModelParameters par;
  par.rotational_damping = c_r;
  p.position.z() = -2.0 * r;  // submerged: phi = 1
  const double I = 0.4 * rho_i * sphereVolume(r) * r * r;
  const double k = c_r * rho_w * std::pow(r, 5) / I;
  const double dt = 1e-3;
  double max_err = 0.0;
  for (int step = 1; step <= 10000; ++step) {
    auto alpha = [&](const Vector3d &w) {
      ParticleState q = p;
      q.angular_velocity = w;
      return Vector3d(fluidForces(water.sample(q.position), q, par).torque / I);
    };
    const Vector3d w = p.angular_velocity;
    const Vector3d k1 = alpha(w), k2 = alpha(w + 0.5 * dt * k1), k3 = alpha(w + 0.5 * dt * k2),
                   k4 = alpha(w + dt * k3);
    p.angular_velocity = w + dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    const Vector3d exact = omega / (1.0 + k * omega.norm() * step * dt);
    max_err = std::max(max_err, (p.angular_velocity - exact).norm() / exact.norm());
  }
  EXPECT_LT(max_err, 1e-8);
}

// ---------------------------------------------------------------- fields

TEST(StillWater, SampleIsWaterAtRestWithFlatSurfaceAndHydrostaticPressure)
{
  const StillWater water(1.25, rho_w, g);
  for (const Vector3d &x : {Vector3d(0, 0, 0), Vector3d(-40, 17, 5), Vector3d(3, 3, -8)}) {
    const FluidSample s = water.sample(x);
    EXPECT_EQ(s.velocity.norm(), 0.0);
    EXPECT_EQ(s.surface_elevation, 1.25);
    EXPECT_EQ(s.density, rho_w);
    EXPECT_EQ(s.gravity, g);
    ASSERT_TRUE(s.has_pressure_gradient);
    EXPECT_EQ(s.pressure_gradient, Vector3d(0, 0, -rho_w * g));
    // hydrostatic: no pressure force beyond the buoyancy, exactly
    EXPECT_EQ(pressureGradientForce(rho_w, g, 0.2, s.pressure_gradient).norm(), 0.0);
  }
  // steady: a new fluid step changes nothing
  StillWater later = water;
  later.update(123.0);
  EXPECT_EQ(later.sample(Vector3d(1, 2, -0.3)).surface_elevation, water.sample(Vector3d(1, 2, -0.3)).surface_elevation);
  EXPECT_NEAR(water.pressure(Vector3d(0, 0, -8.75)), rho_w * g * 10.0, kExact * rho_w * g * 10.0);
  EXPECT_EQ(water.pressure(Vector3d(0, 0, 2.0)), 0.0);
  EXPECT_THROW(StillWater(0.0, -1.0, g), std::invalid_argument);
  EXPECT_THROW(StillWater(0.0, rho_w, 0.0), std::invalid_argument);
  EXPECT_THROW(StillWater(NAN, rho_w, g), std::invalid_argument);
}

// A non-hydrostatic pressure gradient (e.g. from a CFD field) adds
// F_p = -V (grad p + rho_w g e_z): for a submerged sphere the total pressure
// force is then -V grad p, the Froude-Krylov force (exact arithmetic check).
TEST(PressureForce, AddsOnlyTheNonHydrostaticPart)
{
  FluidSample s = StillWater(0.0, rho_w, g).sample(Vector3d::Zero());
  const Vector3d grad_p(120.0, -40.0, -rho_w * g + 300.0);
  s.pressure_gradient = grad_p;
  ParticleState p;
  p.radius = r;
  p.position = Vector3d(0, 0, -3.0);
  const FluidForces f = fluidForces(s, p, ForceModelParameters());
  const Vector3d expected = -sphereVolume(r) * grad_p;
  EXPECT_NEAR((f.buoyancy + f.pressure - expected).norm(), 0.0, 1e-12 * expected.norm());
  s.has_pressure_gradient = false;
  EXPECT_EQ(fluidForces(s, p, ForceModelParameters()).pressure.norm(), 0.0);
}
