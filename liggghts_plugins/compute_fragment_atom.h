/* compute fragment/atom: per-atom fragment ID (smallest atom tag of the
   connected component over the intact bonds of a fix bond/parallel), plus
   global fragment statistics. Documentation: doc/compute_fragment_atom.txt */

#ifdef COMPUTE_CLASS

ComputeStyle(fragment/atom,ComputeFragmentAtom)

#else

#ifndef LMP_COMPUTE_FRAGMENT_ATOM_H
#define LMP_COMPUTE_FRAGMENT_ATOM_H

#include <vector>

#include "compute.h"

namespace LAMMPS_NS {

class ComputeFragmentAtom : public Compute {
 public:
  ComputeFragmentAtom(class LAMMPS *, int &iarg, int, char **);
  ~ComputeFragmentAtom();
  void init();
  void compute_peratom();
  void compute_vector();
  void compute_array();
  int pack_comm(int, int *, double *, int, int *);
  void unpack_comm(int, int, double *);
  double memory_usage();

  // number of label exchanges the last labelling needed (diagnostics)
  int last_iterations() const { return iterations; }

 private:
  char *bond_fix_id;
  class FixBondParallel *bond_fix;
  int nbins;             // rows of the size histogram
  int nmax;              // allocated length of fragment
  double *fragment;      // per-atom label (local + ghost), 0 outside the group
  double stats[4];       // count, largest, mean, label of the largest
  bigint stats_step;     // timestep the global statistics belong to
  int iterations;
  std::vector<int> parent;   // union-find over local + ghost indices
  std::vector<double> best;  // smallest label seen per union-find root

  int find_root(int i);
  void label_fragments();
  void gather_statistics();
};

}

#endif
#endif
