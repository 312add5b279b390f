// Derived from OpenFOAM v1912, applications/solvers/multiphase/interFoam/rhofs.H,
// which carries no header of its own; OpenFOAM: (C) OpenFOAM Foundation and
// OpenCFD Ltd, GNU GPL version 3 or later (see LICENSE at the top of this
// repository). Modified 2026 by icefoam-dem contributors.
// SPDX-License-Identifier: GPL-3.0-or-later

// Phase densities on faces used by VoF/alphaEqn.H (constant here).
const dimensionedScalar& rho1f(rho1);
const dimensionedScalar& rho2f(rho2);
