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

#include <string>
#include <vector>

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

// A flow around the moving hull, given on a regular grid in the ship's frame and carried
// with the ship: the frozen-flow level (one steady grid, format version 1) and the live
// level (one snapshot per fluid step, version 2, loaded by load()). Formats, frame and
// sampling rules: docs/reference/flow_grid.md. The stem is at x_s(t) = stem0 + V t; a
// point X samples the grid at X - (x_s, 0, 0), mirrored in y = 0 for a half grid;
// outside the grid, and where no node around it holds water, the water is still.
class GridField : public FluidField {
 public:
  // Reads the file; throws std::runtime_error naming the file (and line) on any
  // malformed or inconsistent content, and when the file's ship speed is not
  // ship_speed (a field made for another speed).
  GridField(const std::string &path, double stem0, double ship_speed, double density, double gravity);

  // Replaces the field by another file (a live snapshot), with the same checks.
  void load(const std::string &path);

  void update(double time) override { stem_ = stem0_ + speed_ * time; }
  FluidSample sample(const Eigen::Vector3d &x) const override;

  // Largest |u| on the front and side faces (not the mirror plane), where undisturbed
  // ice enters: ~0 if the grid holds the hull's disturbance.
  double faceSpeed() const;
  // The grid box in the earth frame at the last update (y from -upper.y for a half grid).
  Eigen::Vector3d lower() const;
  Eigen::Vector3d upper() const;
  long nodes() const { return static_cast<long>(n_[0]) * n_[1] * n_[2]; }
  // The snapshot's time on the DEM's clock (version 2); NaN for a steady grid (version 1).
  double time() const { return time_; }

  // The time line of a version-2 snapshot, read from its header alone.
  static double snapshotTime(const std::string &path);

 private:
  double stem0_, speed_, stem_, density_, gravity_;
  double time_ = 0.0;
  bool mirror_y_ = false;
  Eigen::Vector3d origin_, spacing_;
  int n_[3] = {0, 0, 0};
  std::vector<double> values_;   // 6 per node: u (3), non-hydrostatic grad p (3); NaN: no water
  std::vector<unsigned char> air_;  // 1 where a node without water holds air (version 2), 0 else (the hull, outside)
  std::vector<double> surface_;  // free-surface elevation per column (i, j); NaN: none (the hull)

  size_t index(int i, int j, int k) const { return (static_cast<size_t>(k) * n_[1] + j) * n_[0] + i; }
  const double *node(int i, int j, int k) const { return &values_[6 * index(i, j, k)]; }
  double surfaceAt(const int *i0, const double *t) const;
};

// The live level's snapshots in a directory (docs/reference/flow_grid.md, "Live
// snapshots"): snapshot_000000.bin, ... written by the fluid run, `done` when it ended
// normally, `failed` when its launcher saw it die.
enum class SnapshotState { Ready, Pending, Done, Failed };
std::string snapshotPath(const std::string &directory, long k);
// Whether snapshot k exists, or else whether the fluid run has ended (normally or not;
// *marker gets the marker file's text). A snapshot is always renamed into place before
// a marker is written, so every reader that asks after the marker appeared gets the same answer.
SnapshotState snapshotState(const std::string &directory, long k, std::string *marker);

}  // namespace coupling
}  // namespace IceFoam

#endif
