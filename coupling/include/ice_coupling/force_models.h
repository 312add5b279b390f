// SPDX-License-Identifier: GPL-3.0-or-later
// Fluid force models on one spherical ice particle (one-way coupling: the
// fluid acts on the particle, nothing flows back). Pure functions of the
// particle state and a FluidSample, written once and used by every fidelity
// level. Notation: r radius, h = z_centre - eta height of the centre above the
// local free surface eta, s submerged depth, rho_w water density, g gravity
// (along -z). SI units or any consistent set.
//
//   submerged depth   s = clamp(r - h, 0, 2r)
//   submerged volume  V(h) = pi s^2 (3r - s) / 3        (spherical cap)
//   fraction          phi = V / (4/3 pi r^3)
//   buoyancy          F_b = rho_w g V e_z               (acts through the centre)
//   drag              F_d = 1/2 rho_w C_d (phi pi r^2) |u_rel| u_rel,  u_rel = u_f - v_p
//   pressure          F_p = -V (grad p + rho_w g e_z)  (non-hydrostatic Froude-Krylov
//                                                        part; zero in still water)
//   rot. damping      T   = -c_r rho_w r^5 phi |omega| omega
//
// The drag uses the submerged volume fraction phi as the weight of the frontal
// area pi r^2: it is 0 for a dry and 1 for a submerged sphere, continuous and
// monotonic in between, and independent of the flow direction (the exact wetted
// frontal area differs for horizontal and vertical flow; phi lies between them).
#ifndef ICE_COUPLING_FORCE_MODELS_H
#define ICE_COUPLING_FORCE_MODELS_H

#include <algorithm>
#include <cmath>

#include <Eigen/Core>

#include "ice_coupling/fluid_field.h"

namespace IceFoam {
namespace coupling {

constexpr double kPi = 3.14159265358979323846;

// Drag coefficient of a sphere in the subcritical range 1e3 < Re < 2e5,
// C_d ~ 0.4-0.5 (e.g. White, Fluid Mechanics, drag of a sphere; Hoerner,
// Fluid-Dynamic Drag, 1965). Full-scale ice particles (d = 0.75 m, 1 m/s) are
// at Re ~ 1e6, near the drag crisis, and sit in a sheet rather than in free
// stream, so treat C_d as a calibration parameter; 0.5 is the default.
constexpr double kDefaultDragCoefficient = 0.5;

inline double sphereVolume(double r) { return 4.0 / 3.0 * kPi * r * r * r; }

// s = clamp(r - h, 0, 2r).
inline double submergedDepth(double r, double h) { return std::min(std::max(r - h, 0.0), 2.0 * r); }

// Spherical-cap volume below the free surface, pi s^2 (3r - s) / 3.
inline double submergedVolume(double r, double h)
{
  const double s = submergedDepth(r, h);
  return kPi * s * s * (3.0 * r - s) / 3.0;
}

// V(h) / (4/3 pi r^3), in [0, 1]; exactly 0 and 1 outside the surface band, so a
// dry or submerged sphere carries no rounding error.
inline double submergedFraction(double r, double h)
{
  if (r <= 0.0 || h >= r) return 0.0;
  if (h <= -r) return 1.0;
  return submergedVolume(r, h) / sphereVolume(r);
}

// Area of the sphere's section by the free surface, pi (r^2 - h^2) for |h| < r,
// else 0; equals -dV/dh, the heave stiffness per rho_w g (linearised heave).
inline double waterplaneArea(double r, double h) { return std::abs(h) < r ? kPi * (r * r - h * h) : 0.0; }

// rho_w g V e_z.
inline Eigen::Vector3d buoyancyForce(double rho_w, double g, double submerged_volume)
{
  return Eigen::Vector3d(0.0, 0.0, rho_w * g * submerged_volume);
}

// 1/2 rho_w C_d (phi pi r^2) |u_rel| u_rel.
inline Eigen::Vector3d dragForce(double rho_w, double drag_coefficient, double r, double fraction,
                                 const Eigen::Vector3d &u_rel)
{
  const double area = fraction * kPi * r * r;
  return 0.5 * rho_w * drag_coefficient * area * u_rel.norm() * u_rel;
}

// -V (grad p + rho_w g e_z).
inline Eigen::Vector3d pressureGradientForce(double rho_w, double g, double submerged_volume,
                                             const Eigen::Vector3d &pressure_gradient)
{
  Eigen::Vector3d excess = pressure_gradient;
  excess.z() += rho_w * g;
  return -submerged_volume * excess;
}

// -c_r rho_w r^5 phi |omega| omega. Quadratic (high Reynolds number) rotational
// drag, the rotational analogue of F_d; c_r = C_M / 2 for a moment coefficient
// C_M = T / (1/2 rho_w omega^2 r^5). No standard value: off (0) by default.
inline Eigen::Vector3d rotationalDampingTorque(double rho_w, double c_r, double r, double fraction,
                                               const Eigen::Vector3d &omega)
{
  const double r2 = r * r;
  return -c_r * rho_w * r2 * r2 * r * fraction * omega.norm() * omega;
}

struct ParticleState {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();
  double radius = 0.0;
};

struct ForceModelParameters {
  double drag_coefficient = kDefaultDragCoefficient;
  double rotational_damping = 0.0;  // c_r; 0 = off
};

struct FluidForces {
  Eigen::Vector3d buoyancy = Eigen::Vector3d::Zero();
  Eigen::Vector3d drag = Eigen::Vector3d::Zero();
  Eigen::Vector3d pressure = Eigen::Vector3d::Zero();  // non-hydrostatic pressure force
  Eigen::Vector3d torque = Eigen::Vector3d::Zero();
  double submerged_volume = 0.0;
  double submerged_fraction = 0.0;

  Eigen::Vector3d force() const { return buoyancy + drag + pressure; }
};

// All fluid forces on one particle; F_p only where the sample has a pressure gradient.
// Inline, as all of the above: it runs for every particle at every step.
inline FluidForces fluidForces(const FluidSample &fluid, const ParticleState &particle,
                               const ForceModelParameters &parameters)
{
  FluidForces out;
  const double r = particle.radius;
  const double h = particle.position.z() - fluid.surface_elevation;
  out.submerged_fraction = submergedFraction(r, h);
  if (out.submerged_fraction == 0.0) return out;  // dry: no water force

  out.submerged_volume = out.submerged_fraction * sphereVolume(r);
  out.buoyancy = buoyancyForce(fluid.density, fluid.gravity, out.submerged_volume);
  out.drag = dragForce(fluid.density, parameters.drag_coefficient, r, out.submerged_fraction,
                       fluid.velocity - particle.velocity);
  if (fluid.has_pressure_gradient)
    out.pressure = pressureGradientForce(fluid.density, fluid.gravity, out.submerged_volume,
                                         fluid.pressure_gradient);
  if (parameters.rotational_damping != 0.0)
    out.torque = rotationalDampingTorque(fluid.density, parameters.rotational_damping, r,
                                         out.submerged_fraction, particle.angular_velocity);
  return out;
}

}  // namespace coupling
}  // namespace IceFoam

#endif
