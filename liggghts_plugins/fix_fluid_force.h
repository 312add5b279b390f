/* fix fluid/force: one-way fluid forces (buoyancy, drag, optional rotational
   damping, non-hydrostatic pressure force) on granular spheres, from the
   force models of the ice_coupling library. Documentation: doc/fix_fluid_force.txt */

#ifdef FIX_CLASS

FixStyle(fluid/force,FixFluidForce)

#else

#ifndef LMP_FIX_FLUID_FORCE_H
#define LMP_FIX_FLUID_FORCE_H

#include <memory>

#include "fix.h"

namespace IceFoam { namespace coupling { class FluidField; class GridField; } }

namespace LAMMPS_NS {

class FixFluidForce : public Fix {
 public:
  FixFluidForce(class LAMMPS *, int, char **);
  ~FixFluidForce();
  int setmask();
  void setup(int);
  void post_force(int);
  double compute_vector(int);
  double memory_usage();

  void grow_arrays(int);
  void copy_arrays(int, int, int);
  void set_arrays(int);
  int pack_exchange(int, double *);
  int unpack_exchange(int, double *);

  // per-atom storage: columns 0..NCOL-1 are the loads applied (the per-atom
  // output), the rest the fluid sample taken at the last update
  enum { FB = 0, FD = 1, FP = 4, TQ = 7, VSUB = 10, NCOL = 11,
         S_U = 11, S_ETA = 14, S_RHO = 15, S_G = 16, S_GP = 17, S_HAS_GP = 20, NSTORE = 21 };
  enum { HOLD_FORCES = 0, HOLD_FIELD = 1 };

 private:
  std::unique_ptr<IceFoam::coupling::FluidField> field;
  double level, density, gravity;
  double drag_coefficient;
  double rotational_damping;
  int update_every;
  int hold;                  // what stays constant between updates
  bool hold_checked;
  IceFoam::coupling::GridField *grid;  // the field, when it is a frozen flow (owned by field)

  double **store;            // per-atom loads and fluid samples
  int nmax_store;
  bigint vector_step;        // timestep of the cached global sums
  double vector_all[NCOL];

  void sample_field();
  void sample_atom(int i);
  void evaluate_and_apply();
  void apply();
  void check_gravity();
  void check_hold();
  void check_grid();
};

}

#endif
#endif
