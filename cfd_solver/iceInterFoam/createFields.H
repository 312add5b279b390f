// Derived from OpenFOAM v1912, applications/solvers/multiphase/interFoam/createFields.H,
// which carries no header of its own; OpenFOAM: (C) OpenFOAM Foundation and
// OpenCFD Ltd, GNU GPL version 3 or later (see LICENSE at the top of this
// repository). Modified 2026 by icefoam-dem contributors.
// SPDX-License-Identifier: GPL-3.0-or-later

// Fields, mixture and turbulence model of iceInterFoam.

#include "createRDeltaT.H"    // LTS switch and reciprocal local time step

Info<< "Reading field p_rgh\n" << endl;
volScalarField p_rgh
(
    IOobject("p_rgh", runTime.timeName(), mesh,
             IOobject::MUST_READ, IOobject::AUTO_WRITE),
    mesh
);

Info<< "Reading field U\n" << endl;
volVectorField U
(
    IOobject("U", runTime.timeName(), mesh,
             IOobject::MUST_READ, IOobject::AUTO_WRITE),
    mesh
);

#include "createPhi.H"

// Two-phase mixture: alpha1 (water), alpha2 = 1 - alpha1 (air), nu, sigma
Info<< "Reading transportProperties\n" << endl;
immiscibleIncompressibleTwoPhaseMixture mixture(U, phi);

volScalarField& alpha1(mixture.alpha1());
volScalarField& alpha2(mixture.alpha2());
const dimensionedScalar& rho1 = mixture.rho1();
const dimensionedScalar& rho2 = mixture.rho2();

// Mixture density (old time level kept for ddt(rho, U)) and mass flux
volScalarField rho
(
    IOobject("rho", runTime.timeName(), mesh, IOobject::READ_IF_PRESENT),
    alpha1*rho1 + alpha2*rho2
);
rho.oldTime();

surfaceScalarField rhoPhi
(
    IOobject("rhoPhi", runTime.timeName(), mesh),
    fvc::interpolate(rho)*phi
);

// Incompressible turbulence model of the mixture (laminar, RAS, LES)
autoPtr<incompressible::turbulenceModel> turbulence
(
    incompressible::turbulenceModel::New(U, phi, mixture)
);

// Gravity, reference height and g.h at cells and faces
#include "readGravitationalAcceleration.H"
#include "readhRef.H"
#include "gh.H"

volScalarField p
(
    IOobject("p", runTime.timeName(), mesh,
             IOobject::NO_READ, IOobject::AUTO_WRITE),
    p_rgh + rho*gh
);

// Pressure level for closed domains (no fixed-pressure boundary)
label pRefCell = 0;
scalar pRefValue = 0;
setRefCell(p, p_rgh, pimple.dict(), pRefCell, pRefValue);

if (p_rgh.needReference())
{
    p += dimensionedScalar
    (
        "p", p.dimensions(), pRefValue - getRefCellValue(p, pRefCell)
    );
    p_rgh = p - rho*gh;
}

mesh.setFluxRequired(p_rgh.name());
mesh.setFluxRequired(alpha1.name());

#include "createFvOptions.H"
