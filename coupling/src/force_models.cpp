#include "ice_coupling/force_models.h"

#include <algorithm>
#include <cmath>

namespace IceFoam {
namespace coupling {

double sphereVolume(double r) { return 4.0 / 3.0 * kPi * r * r * r; }

double submergedDepth(double r, double h) { return std::min(std::max(r - h, 0.0), 2.0 * r); }

double submergedVolume(double r, double h)
{
  const double s = submergedDepth(r, h);
  return kPi * s * s * (3.0 * r - s) / 3.0;
}

double submergedFraction(double r, double h)
{
  if (r <= 0.0) return 0.0;
  // exact 0 and 1 outside the surface band, so a dry or submerged sphere
  // carries no rounding error
  if (h >= r) return 0.0;
  if (h <= -r) return 1.0;
  return submergedVolume(r, h) / sphereVolume(r);
}

double waterplaneArea(double r, double h)
{
  return std::abs(h) < r ? kPi * (r * r - h * h) : 0.0;
}

Eigen::Vector3d buoyancyForce(double rho_w, double g, double submerged_volume)
{
  return Eigen::Vector3d(0.0, 0.0, rho_w * g * submerged_volume);
}

Eigen::Vector3d dragForce(double rho_w, double drag_coefficient, double r, double fraction,
                          const Eigen::Vector3d &u_rel)
{
  const double area = fraction * kPi * r * r;
  return 0.5 * rho_w * drag_coefficient * area * u_rel.norm() * u_rel;
}

Eigen::Vector3d pressureGradientForce(double rho_w, double g, double submerged_volume,
                                      const Eigen::Vector3d &pressure_gradient)
{
  Eigen::Vector3d excess = pressure_gradient;
  excess.z() += rho_w * g;
  return -submerged_volume * excess;
}

Eigen::Vector3d rotationalDampingTorque(double rho_w, double c_r, double r, double fraction,
                                        const Eigen::Vector3d &omega)
{
  const double r2 = r * r;
  return -c_r * rho_w * r2 * r2 * r * fraction * omega.norm() * omega;
}

FluidForces fluidForces(const FluidSample &fluid, const ParticleState &particle,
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
