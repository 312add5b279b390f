// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 icefoam-dem contributors
#include "bond_record.h"

#include <algorithm>
#include <cmath>
#include <tuple>

#include "bond_kernel.h"

namespace IceBond {

BrokenBondRecord::BrokenBondRecord(MPI_Comm world_, const char *path) : world(world_), fp(NULL)
{
  MPI_Comm_rank(world, &me);
  if (me != 0) return;
  fp = std::fopen(path, "w");
  if (fp) std::fprintf(fp, "# step tag_lo tag_hi x y z mode\n");
}

BrokenBondRecord::~BrokenBondRecord()
{
  if (fp) std::fclose(fp);
}

void BrokenBondRecord::add(long long step, int tag_lo, int tag_hi, const double midpoint[3], int mode)
{
  const double r[NFIELD] = {double(step), double(tag_lo), double(tag_hi), midpoint[0], midpoint[1], midpoint[2],
                            double(mode)};
  pending.insert(pending.end(), r, r + NFIELD);
}

// Six decimals; round-off around zero is printed as 0, not -0.000000, so that runs on
// different numbers of ranks print the same.
static double printable(double v)
{
  return std::fabs(v) < 5e-7 ? 0.0 : v;
}

void BrokenBondRecord::flush()
{
  int nprocs;
  MPI_Comm_size(world, &nprocs);
  const int n = static_cast<int>(pending.size());
  std::vector<int> counts(me == 0 ? nprocs : 0), offsets(me == 0 ? nprocs : 0);
  MPI_Gather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, world);
  std::vector<double> all;
  if (me == 0) {
    for (int p = 0, sum = 0; p < nprocs; sum += counts[p++]) offsets[p] = sum;
    all.resize(offsets[nprocs - 1] + counts[nprocs - 1]);
  }
  MPI_Gatherv(pending.data(), n, MPI_DOUBLE, all.data(), counts.data(), offsets.data(), MPI_DOUBLE, 0, world);
  pending.clear();
  if (me != 0 || !fp) return;

  std::vector<const double *> rows;
  for (std::size_t q = 0; q < all.size(); q += NFIELD) rows.push_back(&all[q]);
  std::sort(rows.begin(), rows.end(), [](const double *p, const double *q) {
    return std::tie(p[STEP], p[TAG_LO], p[TAG_HI]) < std::tie(q[STEP], q[TAG_LO], q[TAG_HI]);
  });
  for (const double *r : rows)
    std::fprintf(fp, "%lld %d %d %.6f %.6f %.6f %s\n", static_cast<long long>(r[STEP]), static_cast<int>(r[TAG_LO]),
                 static_cast<int>(r[TAG_HI]), printable(r[X]), printable(r[Y]), printable(r[Z]),
                 static_cast<int>(r[MODE]) == TENSION ? "tension" : "shear");
  std::fflush(fp);
}

}  // namespace IceBond
