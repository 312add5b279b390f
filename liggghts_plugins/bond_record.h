// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 icefoam-dem contributors
/* The broken_bonds file of fix bond/parallel: one line per broken bond,
     step tag_lo tag_hi x y z mode
   (x y z the midpoint of the two centres at breakage, mode tension or shear), after a
   '#' header line naming the columns. Each rank keeps the bonds it saw break (each bond
   once: the caller records it on one rank only); flush() gathers them to rank 0, which
   appends them sorted by (step, tag_lo, tag_hi), so the file does not depend on the
   number of ranks. Documentation: doc/fix_bond_parallel.txt */

#ifndef ICE_BOND_RECORD_H
#define ICE_BOND_RECORD_H

#include <mpi.h>

#include <cstdio>
#include <vector>

namespace IceBond {

class BrokenBondRecord {
 public:
  // rank 0 of world creates the file at path and writes the header; false if it cannot
  BrokenBondRecord(MPI_Comm world, const char *path);
  ~BrokenBondRecord();
  bool is_open() const { return fp != NULL; }

  // mode: RuptureMode (bond_kernel.h)
  void add(long long step, int tag_lo, int tag_hi, const double midpoint[3], int mode);
  // collective over world: writes the bonds added on all ranks since the last flush
  void flush();

 private:
  enum { STEP, TAG_LO, TAG_HI, X, Y, Z, MODE, NFIELD };  // one record: NFIELD doubles
  MPI_Comm world;
  int me;
  FILE *fp;                    // rank 0 only
  std::vector<double> pending; // this rank's records since the last flush
};

}  // namespace IceBond

#endif
