// SPDX-License-Identifier: GPL-3.0-or-later
// Fluid field sources for the one-way fluid -> ice coupling.
//
// A FluidField answers one question: what does the water look like at a point?
// The answer, a FluidSample, is all the force models (force_models.h) need, so
// the same force code serves every fidelity level (still water, a frozen steady
// CFD field, a live CFD run); only the FluidField implementation changes.
// Gravity acts along -z in every field.
#ifndef ICE_COUPLING_FLUID_FIELD_H
#define ICE_COUPLING_FLUID_FIELD_H

#include <Eigen/Core>

namespace IceFoam {
namespace coupling {

// What a fluid field reports at one point (normally a particle centre).
struct FluidSample {
  // Water velocity at the point (m/s). Where the point lies above the free
  // surface, the velocity of the water just below it.
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  // Height z of the free surface above the point's (x, y) (m).
  double surface_elevation = 0.0;
  // Water density rho_w (kg/m^3).
  double density = 0.0;
  // Magnitude of gravity g (m/s^2); gravity points along -z.
  double gravity = 0.0;
  // Optional: gradient of the water pressure at the point (Pa/m), extrapolated
  // from the water side where the point is above the free surface. The force
  // models use only its departure from hydrostatics, grad p + rho_w g e_z,
  // because the buoyancy already accounts for the hydrostatic part.
  bool has_pressure_gradient = false;
  Eigen::Vector3d pressure_gradient = Eigen::Vector3d::Zero();
};

// Source of fluid data. Implementations must be safe to call from any MPI rank
// for any point the rank's particles occupy (each rank samples only its own
// particles; see coupling/README.md).
class FluidField {
 public:
  virtual ~FluidField() = default;

  // Called by the coupling driver once per fluid step, before it samples, with
  // the current time, on every DEM rank at the same step (may be collective).
  // Time-dependent fields (recorded or live CFD) bring in the snapshot for that
  // time; steady fields ignore it.
  virtual void update(double /*time*/) {}

  virtual FluidSample sample(const Eigen::Vector3d &x) const = 0;
};

// Water at rest below a flat free surface z = level: zero velocity,
// hydrostatic pressure p = rho_w g (level - z) (gauge), density rho_w, gravity g.
class StillWater : public FluidField {
 public:
  // Throws std::invalid_argument unless density > 0, gravity > 0 and level is finite.
  StillWater(double level, double density, double gravity);

  FluidSample sample(const Eigen::Vector3d &x) const override;

  // Hydrostatic gauge pressure at x: rho_w g (level - z) below the surface, 0 above.
  double pressure(const Eigen::Vector3d &x) const;

  double level() const { return level_; }
  double density() const { return density_; }
  double gravity() const { return gravity_; }

 private:
  double level_, density_, gravity_;
};

}  // namespace coupling
}  // namespace IceFoam

#endif
