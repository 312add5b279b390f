// Derived from OpenFOAM v1912, applications/solvers/multiphase/interFoam/pEqn.H,
// which carries no header of its own; OpenFOAM: (C) OpenFOAM Foundation and
// OpenCFD Ltd, GNU GPL version 3 or later (see LICENSE at the top of this
// repository). Modified 2026 by icefoam-dem contributors.
// SPDX-License-Identifier: GPL-3.0-or-later

// Pressure corrector on p_rgh = p - rho*gh; updates phi, U and p.
{
    // rAU is kept between steps when correctPhi needs it (see initCorrectPhi.H)
    if (correctPhi)
    {
        rAU.ref() = 1.0/UEqn.A();
    }
    else
    {
        rAU = 1.0/UEqn.A();
    }

    surfaceScalarField rAUf("rAUf", fvc::interpolate(rAU()));
    volVectorField HbyA(constrainHbyA(rAU()*UEqn.H(), U, p_rgh));
    surfaceScalarField phiHbyA
    (
        "phiHbyA",
        fvc::flux(HbyA)
      + fvc::interpolate(rho*rAU())*fvc::ddtCorr(U, phi, Uf)
    );

    // Closed domain: make the boundary fluxes globally consistent
    if (p_rgh.needReference())
    {
        fvc::makeRelative(phiHbyA, U);
        adjustPhi(phiHbyA, U, p_rgh);
        fvc::makeAbsolute(phiHbyA, U);
    }

    // Surface tension and buoyancy as face fluxes
    surfaceScalarField phig
    (
        (mixture.surfaceTensionForce() - ghf*fvc::snGrad(rho))
       *rAUf*mesh.magSf()
    );
    phiHbyA += phig;

    // Pressure boundary conditions consistent with the flux
    constrainPressure(p_rgh, U, phiHbyA, rAUf);

    while (pimple.correctNonOrthogonal())
    {
        fvScalarMatrix p_rghEqn
        (
            fvm::laplacian(rAUf, p_rgh) == fvc::div(phiHbyA)
        );

        p_rghEqn.setReference(pRefCell, getRefCellValue(p_rgh, pRefCell));
        p_rghEqn.solve(mesh.solver(p_rgh.select(pimple.finalInnerIter())));

        if (pimple.finalNonOrthogonalIter())
        {
            phi = phiHbyA - p_rghEqn.flux();
            p_rgh.relax();

            U = HbyA + rAU()*reconstructFlux((phig - p_rghEqn.flux())/rAUf);
            U.correctBoundaryConditions();
            fvOptions.correct(U);
        }
    }

    #include "continuityErrs.H"

    // Moving mesh: face velocity, then flux relative to the mesh motion
    fvc::correctUf(Uf, U, phi);
    fvc::makeRelative(phi, U);

    p == p_rgh + rho*gh;

    if (p_rgh.needReference())
    {
        p += dimensionedScalar
        (
            "p", p.dimensions(), pRefValue - getRefCellValue(p, pRefCell)
        );
        p_rgh = p - rho*gh;
    }

    if (!correctPhi)
    {
        rAU.clear();
    }
}
