// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 icefoam-dem contributors
/* Per-bond strength factors of fix bond/parallel (keyword weibull_modulus): a bond's
   tensile and shear strengths are w times the fix's. Documentation: doc/fix_bond_parallel.txt */

#ifndef ICE_BOND_STRENGTH_H
#define ICE_BOND_STRENGTH_H

#include <cmath>
#include <cstdint>

namespace IceBond {

// splitmix64 (Steele, Lea & Flood 2014): a 64-bit mixing function
inline uint64_t splitmix64(uint64_t z)
{
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

// Strength factor of the bond between the atoms tagged tag_a < tag_b: 1, or with
// weibull_modulus m > 0 a Weibull variate of mean 1, w = (-ln(1 - u))^(1/m) / Gamma(1 + 1/m),
// u uniform in (0, 1) from a hash (splitmix64) of the seed and the two tags, so that it
// does not depend on the ranks, the order of creation or a restart.
inline double strength_factor(double weibull_modulus, int seed, int tag_a, int tag_b)
{
  if (weibull_modulus == 0.0) return 1.0;
  const uint64_t z = splitmix64(splitmix64(splitmix64(seed) ^ tag_a) ^ tag_b);
  const double u = (static_cast<double>(z >> 11) + 0.5) * (1.0 / 9007199254740992.0);  // (0, 1)
  return std::pow(-std::log1p(-u), 1.0 / weibull_modulus) / std::tgamma(1.0 + 1.0 / weibull_modulus);
}

}  // namespace IceBond

#endif
