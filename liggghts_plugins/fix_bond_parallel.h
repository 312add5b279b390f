/* fix bond/parallel: Potyondy-Cundall parallel bonds between granular spheres,
   with tensile and shear rupture. Documentation: doc/fix_bond_parallel.txt */

#ifdef FIX_CLASS

FixStyle(bond/parallel,FixBondParallel)

#else

#ifndef LMP_FIX_BOND_PARALLEL_H
#define LMP_FIX_BOND_PARALLEL_H

#include "fix.h"

namespace LAMMPS_NS {

class FixBondParallel : public Fix {
 public:
  FixBondParallel(class LAMMPS *, int, char **);
  ~FixBondParallel();
  int setmask();
  void init();
  void setup(int);
  void post_force(int);
  double compute_vector(int);
  double extend_cut_ghost();
  double memory_usage();

  void grow_arrays(int);
  void copy_arrays(int, int, int);
  int pack_exchange(int, double *);
  int unpack_exchange(int, double *);
  int pack_restart(int, double *);
  void unpack_restart(int, int);
  int size_restart(int);
  int maxsize_restart();
  void write_restart(FILE *);
  void restart(char *);

  // read access for computes (fragment/atom): intact bonds of local atom i
  int bond_count(int i) const { return static_cast<int>(nbond[i]); }
  int bond_partner(int i, int k) const { return partner[i][k]; }

  // per-bond history: rest length, normal stiffness per area E/L0, normal force,
  // shear force (3), twisting moment, bending moment (3); forces and moments act
  // on the higher-tag atom
  enum { L0 = 0, KN = 1, FN = 2, FS = 3, MT = 6, MB = 7, NHIST = 10 };

 private:
  double youngs_modulus;     // bond Young's modulus E
  double stiffness_ratio;    // k_n / k_s
  double shear_per_normal;   // k_s / k_n
  double radius_factor;      // lambda: bond radius = lambda * min(r_a, r_b)
  double tensile_strength;   // sigma_t
  double shear_strength;     // tau_s
  double damping;            // fraction of critical damping of each bond mode
  double gap_tolerance;      // bond when |x_b - x_a| <= r_a + r_b + gap
  double dt_safety;          // warn above dt_safety * dt_bond
  bigint create_step;        // timestep at which bonds form (-1: first setup)
  int max_bonds;

  bool bonds_created;
  double max_rest_length;
  double *nbond;             // intact bonds per atom (double: dumpable)
  int **partner;             // partner atom tags
  double **history;          // max_bonds * NHIST values per atom

  // bonds broken so far, counted once per bond (by the owner of the lower tag)
  double broken_tension, broken_shear;
  double vector[5];

  void create_bonds();
  void check_timestep();
  int find_slot(int i, int tag_partner) const;
  void remove_bond(int i, int k);
  int pack_atom(int i, double *buf) const;
  int unpack_atom(int i, const double *buf);
  void apply_bonds(double dt);
  int evaluate(int a, int b, double dt, double *hist, double *twin);
  double bond_energy() const;
};

}

#endif
#endif
