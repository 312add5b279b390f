/*---------------------------------------------------------------------------*\
  =========                 |
  \\      /  F ield         | OpenFOAM: The Open Source CFD Toolbox
   \\    /   O peration     |
    \\  /    A nd           | www.openfoam.com
     \\/     M anipulation  |
-------------------------------------------------------------------------------
    Copyright (C) 2012 OpenFOAM Foundation
    Modified 2026 by icefoam-dem contributors (derived from
    OpenFOAM v1912 applications/test/reconstruct/Test-reconstruct.C)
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
    reconstructCheck

Description
    Reconstructs the flux phi_f = S_f . U0 of a uniform velocity U0 on the
    case's mesh with iceInterFoam's reconstructFlux and with fvc::reconstruct,
    and prints the largest relative error |U_P - U0| / |U0| of each. Exact
    arithmetic gives U0 in every cell (sum_f n_f S_f^T U0 = sum_f n_f phi_f),
    so both should be at round-off; in Debian's v1912 build fvc::reconstruct
    is not (cfd_solver/iceInterFoam/reconstructFlux.H). Used by
    tests/cfd/test_reconstruct.py.
\*---------------------------------------------------------------------------*/

#include "fvCFD.H"
#include "reconstructFlux.H"

using namespace Foam;

int main(int argc, char *argv[])
{
    argList::addNote("Relative error of reconstructFlux and fvc::reconstruct for a uniform field");
    #include "setRootCase.H"
    #include "createTime.H"
    #include "createMesh.H"

    // A uniform velocity with no component along an empty (2-D) direction
    vector U0(1.3, -0.7, 2.1);
    const Vector<label>& solutionD = mesh.solutionD();
    for (direction d = 0; d < vector::nComponents; ++d)
    {
        if (solutionD[d] < 0) U0[d] = 0;
    }

    const surfaceScalarField phi
    (
        IOobject("phi", runTime.timeName(), mesh),
        mesh.Sf() & dimensionedVector("U0", dimVelocity, U0)
    );

    const volVectorField own(reconstructFlux(phi));
    const volVectorField lib(fvc::reconstruct(phi));

    Info<< "cells " << mesh.globalData().nTotalCells() << nl
        << "reconstructFlux max relative error "
        << gMax(mag(own.primitiveField() - U0))/mag(U0) << nl
        << "fvc::reconstruct max relative error "
        << gMax(mag(lib.primitiveField() - U0))/mag(U0) << endl;

    return 0;
}
