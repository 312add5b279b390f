/*---------------------------------------------------------------------------*\
  =========                 |
  \\      /  F ield         | OpenFOAM: The Open Source CFD Toolbox
   \\    /   O peration     |
    \\  /    A nd           | www.openfoam.com
     \\/     M anipulation  |
-------------------------------------------------------------------------------
    Copyright (C) 2011-2017 OpenFOAM Foundation
    Modified 2026 by icefoam-dem contributors (derived from
    OpenFOAM v1912 applications/solvers/multiphase/interFoam/interFoam.C)
-------------------------------------------------------------------------------
License
    This file is part of OpenFOAM.

    OpenFOAM is free software: you can redistribute it and/or modify it
    under the terms of the GNU General Public License as published by
    the Free Software Foundation, either version 3 of the License, or
    (at your option) any later version.

    OpenFOAM is distributed in the hope that it will be useful, but WITHOUT
    ANY WARRANTY; without even the implied warranty of MERCHANTABILITY or
    FITNESS FOR A PARTICULAR PURPOSE.  See the GNU General Public License
    for more details.

    You should have received a copy of the GNU General Public License
    along with OpenFOAM.  If not, see <http://www.gnu.org/licenses/>.

Application
    iceInterFoam

Description
    VOF solver for two incompressible, isothermal, immiscible fluids (water
    and air) for the icefoam-dem project: ship resistance in breakable level
    ice, ice = bonded DEM particles (LIGGGHTS), one-way coupled.

    - interface capturing with MULES (VoF include files of OpenFOAM v1912)
    - PIMPLE pressure-velocity coupling on p_rgh
    - optional mesh motion (dynamicFvMesh, e.g. solid-body hull motion)
    - incompressible turbulence models on the two-phase mixture (laminar,
      kEpsilon, kOmegaSST, ...) read from constant/turbulenceProperties
    - fvOptions sources, optional local time stepping (localEuler)
    - cell velocities from face fluxes by reconstructFlux.H, not
      fvc::reconstruct (wrong on skewed cells in Debian's build)
    - with system/couplingGrid: a snapshot of U, grad(p_rgh) and alpha.water
      on a grid carried with the ship after every time step, for the DEM
      (couplingGridWriter; docs/reference/flow_grid.md)

    Built with wmake against Debian's OpenFOAM v1912 (see cfd_solver/README.md).
\*---------------------------------------------------------------------------*/

#include "fvCFD.H"
#include "dynamicFvMesh.H"
#include "CMULES.H"
#include "EulerDdtScheme.H"
#include "localEulerDdtScheme.H"
#include "CrankNicolsonDdtScheme.H"
#include "subCycle.H"
#include "immiscibleIncompressibleTwoPhaseMixture.H"
#include "turbulentTransportModel.H"
#include "pimpleControl.H"
#include "fvOptions.H"
#include "CorrectPhi.H"
#include "fvcSmooth.H"
#include "reconstructFlux.H"
#include "couplingGridWriter.H"

// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

int main(int argc, char *argv[])
{
    argList::addNote
    (
        "VOF solver (two incompressible immiscible phases) with optional"
        " mesh motion, turbulence and fvOptions; icefoam-dem project."
    );

    #include "postProcess.H"

    #include "addCheckCaseOptions.H"
    #include "setRootCaseLists.H"
    #include "createTime.H"
    #include "createDynamicFvMesh.H"
    #include "initContinuityErrs.H"
    #include "createDyMControls.H"
    #include "createFields.H"
    #include "createAlphaFluxes.H"
    #include "initCorrectPhi.H"
    #include "createUfIfPresent.H"

    turbulence->validate();

    // Live coupling grid for the DEM: inactive without system/couplingGrid
    couplingGridWriter couplingGrid(mesh, U, p_rgh, alpha1);

    if (!LTS)
    {
        #include "CourantNo.H"
        #include "setInitialDeltaT.H"
    }

    Info<< "\nStarting time loop\n" << endl;

    while (runTime.run())
    {
        #include "readDyMControls.H"

        if (LTS)
        {
            #include "setRDeltaT.H"
        }
        else
        {
            #include "CourantNo.H"
            #include "alphaCourantNo.H"
            #include "setDeltaT.H"
        }

        ++runTime;

        Info<< "Time = " << runTime.timeName() << nl << endl;

        while (pimple.loop())
        {
            // Move the mesh (hull), then refresh geometry-dependent fields
            if (pimple.firstIter() || moveMeshOuterCorrectors)
            {
                mesh.update();

                if (mesh.changing())
                {
                    // Old compression flux is invalid after a topology change
                    if (mesh.topoChanging())
                    {
                        talphaPhi1Corr0.clear();
                    }

                    gh = (g & mesh.C()) - ghRef;
                    ghf = (g & mesh.Cf()) - ghRef;

                    if (correctPhi)
                    {
                        // Absolute flux from the mapped face velocity,
                        // made divergence-free, then relative to the mesh
                        phi = mesh.Sf() & Uf();
                        #include "correctPhi.H"
                        fvc::makeRelative(phi, U);
                        mixture.correct();
                    }

                    if (checkMeshCourantNo)
                    {
                        #include "meshCourantNo.H"
                    }
                }
            }

            // Phase fraction (MULES), then mixture properties
            #include "alphaControls.H"
            #include "alphaEqnSubCycle.H"
            mixture.correct();

            if (pimple.frozenFlow())
            {
                continue;
            }

            #include "UEqn.H"

            while (pimple.correct())
            {
                #include "pEqn.H"
            }

            if (pimple.turbCorr())
            {
                turbulence->correct();
            }
        }

        runTime.write();
        couplingGrid.write();
        runTime.printExecutionTime(Info);
    }

    couplingGrid.end();

    Info<< "End\n" << endl;

    return 0;
}

// ************************************************************************* //
