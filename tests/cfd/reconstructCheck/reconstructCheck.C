/*---------------------------------------------------------------------------*\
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
