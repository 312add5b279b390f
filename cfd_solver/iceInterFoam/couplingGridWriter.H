/*---------------------------------------------------------------------------*\
    icefoam-dem: iceInterFoam's writer of the live coupling grid
    Copyright (C) 2026 icefoam-dem contributors
    SPDX-License-Identifier: GPL-3.0-or-later (built with and linked against
    OpenFOAM v1912, GPL-3.0-or-later)

Class
    Foam::couplingGridWriter

Description
    When system/couplingGrid exists, writes one snapshot of the water on a
    regular grid carried with the ship after every fluid time step from the
    dictionary's writeFrom on: the water's U and grad(p_rgh), cellPoint
    interpolated as OpenFOAM's own `sets` sampling but weighted by alpha
    (cellPoint(alpha U)/cellPoint(alpha), so that the air's velocity stays out
    of the water's nodes), and alpha.water as the mean of its cell values
    along the vertical segment of one spacing centred on the node (so that
    the column integral of alpha is the column's water), in the binary
    format version 2 of docs/reference/flow_grid.md ("Live snapshots").

    The node at ship-frame X lies at X + d(t) in the mesh, d the displacement
    of the rigid surge (a mesh point now minus its position in
    constant/polyMesh/points). The mesh moves rigidly, so each node's cell, tet
    and barycentric weights are found once, at the start, and kept; every step
    checks that the motion is still a rigid translation. In parallel each
    processor interpolates the nodes in its cells (a node found on several
    takes the lowest rank), the master gathers them, writes
    <directory>/snapshot_%06d.bin.tmp and renames it. On a normal end the
    master writes <directory>/done. Without system/couplingGrid the writer is
    inactive and costs nothing.

SourceFiles
    couplingGridWriter.C

\*---------------------------------------------------------------------------*/

#ifndef couplingGridWriter_H
#define couplingGridWriter_H

#include "fvMesh.H"
#include "volFields.H"
#include "cellPointWeight.H"
#include "FixedList.H"

#include <chrono>
#include <vector>

namespace Foam
{

class couplingGridWriter
{
    // Fields
    const fvMesh& mesh_;
    const volVectorField& U_;
    const volScalarField& p_rgh_;
    const volScalarField& alpha_;

    bool active_;

    // The dictionary (system/couplingGrid)
    fileName dictPath_;
    vector origin_;
    vector spacing_;
    FixedList<label, 3> counts_;
    bool mirrorY_;
    scalar speed_;
    string hullSha256_;
    scalar timeOffset_;
    scalar writeFrom_;
    fileName dir_;
    List<string> comment_;
    bool writeFields_;      // for checks: the interpolated fields at write times

    //- Mesh points at the start of the motion (constant/polyMesh/points)
    pointField points0_;

    // Nodes held by this processor: global node index, cellPoint weights
    labelList nodes_;
    std::vector<cellPointWeight> weights_;

    //- Master: the node indices of every processor
    labelListList procNodes_;

    // alpha: nodes with points of their vertical segment on this processor,
    // the cells of those points (segCells_[segStart_[i] .. segStart_[i+1]))
    labelList segNodes_;
    labelList segStart_;
    labelList segCells_;

    //- Master: every processor's segNodes_, the points found per node, and
    //  the points in no fluid cell (the hull) below the calm waterline z = 0
    labelListList procSegNodes_;
    labelList segCount_;
    labelList segHullBelow_;

    label nNodes_;
    label nFound_;

    // Buffers kept from step to step: the master's snapshot (7 floats a
    // node) and alpha sums; a processor's values and sums for the master;
    // the master's receive blocks
    std::vector<float> data_;
    std::vector<double> alphaSum_;
    std::vector<float> sendVals_;
    std::vector<double> sendSums_;
    std::vector<std::vector<float>> recvVals_;
    std::vector<std::vector<double>> recvSums_;

    // Output
    label nWritten_;
    scalar lastTime_;

    // Cost (wall seconds, summed over the snapshots)
    scalar tInterp_, tGather_, tFile_;
    scalar tSteps_;         // wall between successive write() calls
    scalar tLast_;          // the last snapshot's writer
    label nSteps_;
    std::chrono::steady_clock::time_point lastCall_;
    bool haveLastCall_;


    // Private Member Functions

        void readDict(const dictionary& dict);

        //- Displacement of the mesh from constant/polyMesh/points (this
        //  processor's) and the largest departure from a rigid translation
        vector displacement(scalar& departure) const;

        //- Finds the nodes' cells and weights, decides their owners
        void findNodes(const vector& d);

        void clearDirectory() const;

        void writeFile
        (
            const fileName& name,
            const std::string& header,
            const std::vector<float>& data
        ) const;


public:

    //- Reads system/couplingGrid if present (inactive otherwise)
    couplingGridWriter
    (
        const fvMesh& mesh,
        const volVectorField& U,
        const volScalarField& p_rgh,
        const volScalarField& alpha
    );

    //- Whether system/couplingGrid was found
    bool active() const
    {
        return active_;
    }

    //- After a time step: a snapshot if the fluid time has reached writeFrom
    void write();

    //- At the normal end of the run: <directory>/done and the cost summary
    void end();
};


} // End namespace Foam

#endif
