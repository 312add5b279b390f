/*---------------------------------------------------------------------------*\
  =========                 |
  \\      /  F ield         | OpenFOAM: The Open Source CFD Toolbox
   \\    /   O peration     |
    \\  /    A nd           | www.openfoam.com
     \\/     M anipulation  |
-------------------------------------------------------------------------------
    Copyright (C) 2011-2016 OpenFOAM Foundation
    Modified 2026 by icefoam-dem contributors (derived from
    OpenFOAM v1912 src/finiteVolume/finiteVolume/fvc/fvcReconstruct.C)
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

Description
    reconstructFlux: cell vector from a face flux field, as fvc::reconstruct:

        U_P = (sum_f n_f S_f^T)^-1 . sum_f n_f phi_f       (n_f = S_f/|S_f|)

    exact for a uniform field (phi_f = S_f . U gives U back in every cell).

    Why not fvc::reconstruct: in Debian's OpenFOAM v1912 build, the inner
    product of a tensor field with a temporary vector field that it reuses
    for the result (tensorField & tmp<vectorField>, the last step of
    fvc::reconstruct) overwrites the vector's components while it still reads
    them (the __restrict__ loop macros assume no aliasing). On skewed cells
    the y and z components come out wrong, by an amount that depends on the
    cell order: serial and decomposed runs, or the same mesh renumbered, then
    part next to the hull (docs/validation/hull_cfd_serial_vs_parallel.md).
    Here the product is formed into new storage. tests/cfd/reconstructCheck
    checks both against a uniform field.
\*---------------------------------------------------------------------------*/

#ifndef reconstructFlux_H
#define reconstructFlux_H

#include "fvCFD.H"
#include "extrapolatedCalculatedFvPatchFields.H"

namespace Foam
{

inline tmp<volVectorField> reconstructFlux(const surfaceScalarField& phi)
{
    const fvMesh& mesh = phi.mesh();
    const surfaceVectorField nf(mesh.Sf()/mesh.magSf());

    // sum_f n_f S_f^T; inv() handles 2-D meshes (an empty direction) itself
    const volTensorField nS(fvc::surfaceSum(nf*mesh.Sf()));
    const volVectorField nPhi(fvc::surfaceSum(nf*phi));

    // tmp<tensor> & vector: the result is new storage, never one of the operands
    tmp<volVectorField> tU
    (
        new volVectorField
        (
            IOobject("reconstructFlux(" + phi.name() + ')', phi.instance(), mesh),
            inv(nS) & nPhi,
            extrapolatedCalculatedFvPatchField<vector>::typeName
        )
    );
    tU.ref().correctBoundaryConditions();

    return tU;
}


inline tmp<volVectorField> reconstructFlux(const tmp<surfaceScalarField>& tphi)
{
    tmp<volVectorField> tU(reconstructFlux(tphi()));
    tphi.clear();
    return tU;
}

} // End namespace Foam

#endif
