// SPDX-License-Identifier: GPL-3.0-or-later
// Prints the coupling library's submerged volume V(r, h) of a sphere (radius r, centre h
// above the free surface) for each "r h" pair read from stdin, one value a line, so that
// test_cap_volume_python.py can hold the Python side's copy (icefoam.ice_sheet) to it.
#include <iostream>

#include "ice_coupling/force_models.h"

int main()
{
  double r, h;
  std::cout.precision(17);
  while (std::cin >> r >> h) std::cout << IceFoam::coupling::submergedVolume(r, h) << "\n";
  return 0;
}
