// Derived from OpenFOAM v1912, applications/solvers/multiphase/interFoam/alphaSuSp.H,
// which carries no header of its own; OpenFOAM: (C) OpenFOAM Foundation and
// OpenCFD Ltd, GNU GPL version 3 or later (see LICENSE at the top of this
// repository). Modified 2026 by icefoam-dem contributors.
// SPDX-License-Identifier: GPL-3.0-or-later

// Explicit/implicit phase-fraction sources and dilatation used by VoF/alphaEqn.H:
// none for two incompressible immiscible phases.
zeroField Su;
zeroField Sp;
zeroField divU;
