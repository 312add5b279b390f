// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 icefoam-dem contributors
/* Forming the bonds of fix bond/parallel: the pairs of spheres whose surfaces are at
   most a gap apart, found by spatial hashing. Documentation: doc/fix_bond_parallel.txt */

#ifndef ICE_BOND_CREATION_H
#define ICE_BOND_CREATION_H

#include <functional>

namespace IceBond {

// Calls bond(i, j, r) for each local atom i < nlocal in the group (in index order) and
// each other atom j < nall in the group, local or ghost, whose surface is at most gap
// from i's; r is the distance of their centres. Atoms are binned on a uniform grid of
// cells of size cell (at least 2 r_max + gap); the candidates j of an atom i come cell
// by cell, each cell's atoms in index order, so the calls do not depend on hashing.
// A pair of local atoms is offered twice (as (i, j) and as (j, i)); a ghost that is an
// image of an atom already offered to i (same tag) is offered again.
void find_bond_pairs(const double *const *x, const double *radius, const int *tag, const int *mask, int groupbit,
                     int nlocal, int nall, double cell, double gap,
                     const std::function<void(int i, int j, double r)> &bond);

}  // namespace IceBond

#endif
