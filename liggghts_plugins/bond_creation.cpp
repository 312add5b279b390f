// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 icefoam-dem contributors
#include "bond_creation.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>
#include <vector>

#include "bond_lanes.h"

namespace IceBond {

void find_bond_pairs(const double *const *x, const double *radius, const int *tag, const int *mask, int groupbit,
                     int nlocal, int nall, double cell, double gap,
                     const std::function<void(int i, int j, double r)> &bond)
{
  if (nall == 0) return;
  double lo[3] = {x[0][0], x[0][1], x[0][2]};
  for (int i = 0; i < nall; ++i)
    for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], x[i][k]);

  typedef long long Key;
  auto cell_of = [&](const double *p, int k) { return static_cast<long long>(std::floor((p[k] - lo[k]) / cell)); };
  auto key_of = [](long long cx, long long cy, long long cz) -> Key {
    return (cx & 0x1FFFFF) | ((cy & 0x1FFFFF) << 21) | ((cz & 0x1FFFFF) << 42);
  };
  std::unordered_map<Key, std::vector<int> > bins;
  for (int i = 0; i < nall; ++i)
    if (mask[i] & groupbit) bins[key_of(cell_of(x[i], 0), cell_of(x[i], 1), cell_of(x[i], 2))].push_back(i);

  for (int i = 0; i < nlocal; ++i) {
    if (!(mask[i] & groupbit)) continue;
    const long long cx = cell_of(x[i], 0), cy = cell_of(x[i], 1), cz = cell_of(x[i], 2);
    for (long long dx = -1; dx <= 1; ++dx)
      for (long long dy = -1; dy <= 1; ++dy)
        for (long long dz = -1; dz <= 1; ++dz) {
          auto it = bins.find(key_of(cx + dx, cy + dy, cz + dz));
          if (it == bins.end()) continue;
          for (int j : it->second) {
            if (tag[j] == tag[i]) continue;
            // the distance from the lower-tag atom, as the bond kernel measures it
            const int a = tag[i] < tag[j] ? i : j, b = tag[i] < tag[j] ? j : i;
            const Vec3 d = load(x[b]) - load(x[a]);
            const double r = std::sqrt(dot(d, d));
            if (r <= radius[i] + radius[j] + gap) bond(i, j, r);
          }
        }
  }
}

}  // namespace IceBond
