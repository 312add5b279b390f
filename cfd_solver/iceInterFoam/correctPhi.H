// Derived from OpenFOAM v1912, applications/solvers/multiphase/interFoam/correctPhi.H,
// which carries no header of its own; OpenFOAM: (C) OpenFOAM Foundation and
// OpenCFD Ltd, GNU GPL version 3 or later (see LICENSE at the top of this
// repository). Modified 2026 by icefoam-dem contributors.
// SPDX-License-Identifier: GPL-3.0-or-later

// Make phi divergence-free after mesh motion (solves for a pressure correction).
CorrectPhi
(
    U, phi, p_rgh,
    surfaceScalarField("rAUf", fvc::interpolate(rAU())),
    geometricZeroField(),
    pimple
);

#include "continuityErrs.H"
