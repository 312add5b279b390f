// Derived from OpenFOAM v1912, applications/solvers/multiphase/interFoam/UEqn.H,
// which carries no header of its own; OpenFOAM: (C) OpenFOAM Foundation and
// OpenCFD Ltd, GNU GPL version 3 or later (see LICENSE at the top of this
// repository). Modified 2026 by icefoam-dem contributors.
// SPDX-License-Identifier: GPL-3.0-or-later

// Momentum predictor: ddt(rho U) + div(rhoPhi U) + div(tau) = fvOptions,
// with surface tension, buoyancy (-gh grad rho) and -grad p_rgh as face fluxes.

fvVectorMatrix UEqn
(
    fvm::ddt(rho, U) + fvm::div(rhoPhi, U)
  + turbulence->divDevRhoReff(rho, U)
 ==
    fvOptions(rho, U)
);

UEqn.relax();
fvOptions.constrain(UEqn);

if (pimple.momentumPredictor())
{
    solve
    (
        UEqn
     ==
        reconstructFlux
        (
            (
                mixture.surfaceTensionForce()
              - ghf*fvc::snGrad(rho)
              - fvc::snGrad(p_rgh)
            )*mesh.magSf()
        )
    );

    fvOptions.correct(U);
}
