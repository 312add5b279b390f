// SPDX-License-Identifier: GPL-3.0-or-later
#include "ice_coupling/fluid_field.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace IceFoam {
namespace coupling {

StillWater::StillWater(double level, double density, double gravity) :
  level_(level), density_(density), gravity_(gravity)
{
  if (!std::isfinite(level))
    throw std::invalid_argument("StillWater: level must be a finite number");
  if (!(density > 0.0) || !std::isfinite(density))
    throw std::invalid_argument("StillWater: density must be > 0, got " + std::to_string(density));
  if (!(gravity > 0.0) || !std::isfinite(gravity))
    throw std::invalid_argument("StillWater: gravity must be > 0, got " + std::to_string(gravity));
}

FluidSample StillWater::sample(const Eigen::Vector3d &) const
{
  FluidSample s;
  s.velocity.setZero();
  s.surface_elevation = level_;
  s.density = density_;
  s.gravity = gravity_;
  // hydrostatic water pressure, extended above the surface from the water side
  s.has_pressure_gradient = true;
  s.pressure_gradient = Eigen::Vector3d(0.0, 0.0, -density_ * gravity_);
  return s;
}

double StillWater::pressure(const Eigen::Vector3d &x) const
{
  return x.z() < level_ ? density_ * gravity_ * (level_ - x.z()) : 0.0;
}

}  // namespace coupling
}  // namespace IceFoam
