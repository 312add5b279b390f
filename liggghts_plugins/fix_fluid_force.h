/* fix fluid/force: one-way fluid forces (buoyancy, drag, optional rotational
   damping, non-hydrostatic pressure force) on granular spheres, from the
   force models of the ice_coupling library. Documentation: doc/fix_fluid_force.txt */

#ifdef FIX_CLASS

FixStyle(fluid/force,FixFluidForce)

#else

#ifndef LMP_FIX_FLUID_FORCE_H
#define LMP_FIX_FLUID_FORCE_H

#include <memory>
#include <string>

#include "fix.h"

namespace IceFoam { namespace coupling { class FluidField; class GridField; enum class SnapshotState; } }

namespace LAMMPS_NS {

class FixFluidForce : public Fix {
 public:
  FixFluidForce(class LAMMPS *, int, char **);
  ~FixFluidForce();
  int setmask();
  void setup(int);
  void post_force(int);
  void post_run();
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
  IceFoam::coupling::GridField *grid;  // the field, when it is a frozen or live flow (owned by field)

  // live_flow: the fluid run's snapshot directory and where the run is in it
  std::string live_dir;      // empty: not live
  long live_k;               // the snapshot loaded
  double live_next;          // the time of snapshot live_k + 1, once it exists
  bool live_next_known;
  bool live_ended;           // the fluid run has ended normally after snapshot live_k
  double live_wait;          // s to wait for a snapshot before giving up
  long live_first;           // the first snapshot this run used
  double live_face_speed, live_face_time;  // largest face speed of the snapshots used, and when
  double live_waited, live_reading;        // s this run spent waiting for and reading snapshots (rank 0's)
  double live_run_start;                   // MPI_Wtime at this run's setup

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
  IceFoam::coupling::SnapshotState wait_for_snapshot(long k, std::string *marker);
  bool advance_live(bool starting);
};

}

#endif
#endif
