/*---------------------------------------------------------------------------*\
    icefoam-dem: iceInterFoam's writer of the live coupling grid
    Copyright (C) 2026 icefoam-dem contributors
    SPDX-License-Identifier: GPL-3.0-or-later (built with and linked against
    OpenFOAM v1912, GPL-3.0-or-later)

    Format and meaning: docs/reference/flow_grid.md, "Live snapshots
    (format version 2)".
\*---------------------------------------------------------------------------*/

#include "couplingGridWriter.H"
#include "fvcGrad.H"
#include "interpolationCellPoint.H"
#include "meshSearch.H"
#include "treeDataCell.H"
#include "indexedOctree.H"
#include "pointIOField.H"
#include "IFstream.H"
#include "OSspecific.H"
#include "Switch.H"
#include "calculatedFvPatchFields.H"

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <algorithm>
#include <limits>
#include <sstream>

// * * * * * * * * * * * * * * * Local Functions * * * * * * * * * * * * * * //

namespace
{

using namespace Foam;

typedef std::chrono::steady_clock wallClock;

// A node on the symmetry plane y = 0 (mirrorY) is looked up this far toward +y
// (as icefoam.hull_cfd.sample's version 1), so that round-off cannot put it
// outside the mesh; a node found nowhere is retried this far along +-x, +-y,
// +-z (a node on a face between two processors that neither claims)
const scalar nudge = 1e-6;                  // m

// alpha at a node: the mean of alpha.water over this many points along the
// vertical segment of one spacing centred on the node
const label nAlpha = 8;

// Below this cellPoint alpha a node sees no water: its U and grad(p_rgh) are
// the plain cellPoint ones (the air's)
const scalar waterMin = 1e-3;

// Largest departure of a mesh point from the rigid translation of
// constant/polyMesh/points before the writer stops the run
const scalar rigidTol = 1e-6;               // m

scalar seconds(wallClock::time_point a, wallClock::time_point b)
{
    return std::chrono::duration<double>(b - a).count();
}


// The shortest decimal that reads back as the same double
std::string num(double v)
{
    if (std::isnan(v))
    {
        return "nan";
    }
    char buf[40];
    for (int prec = 15; prec <= 17; ++prec)
    {
        std::snprintf(buf, sizeof(buf), "%.*g", prec, v);
        if (std::strtod(buf, nullptr) == v)
        {
            break;
        }
    }
    return buf;
}


std::string num3(const vector& v)
{
    return num(v.x()) + " " + num(v.y()) + " " + num(v.z());
}


void badEntry(const dictionary& dict, const word& key, const std::string& what)
{
    FatalIOErrorInFunction(dict)
        << "Entry '" << key << "' in " << dict.name() << ": " << what.c_str()
        << exit(FatalIOError);
}


// One token of the entry key: missing key -> FatalIOError naming dict and key
token oneToken(const dictionary& dict, const word& key, const std::string& want)
{
    ITstream& is = dict.lookup(key, keyType::LITERAL);
    token t;
    if (is.nRemainingTokens() != 1 || !(is.read(t), t.good()))
    {
        badEntry(dict, key, "needs " + want + " (one value)");
    }
    return t;
}


scalar readNumber(const dictionary& dict, const word& key)
{
    const token t = oneToken(dict, key, "a number");
    if (!t.isNumber())
    {
        badEntry(dict, key, "needs a number");
    }
    return t.number();
}


std::string readText(const dictionary& dict, const word& key)
{
    const token t = oneToken(dict, key, "a word or a quoted string");
    if (t.isWord())
    {
        return t.wordToken();
    }
    if (t.isString())
    {
        return t.stringToken();
    }
    badEntry(dict, key, "needs a word or a quoted string");
    return std::string();
}


// "(a b c)": three numbers, or three integers when integers
FixedList<scalar, 3> readTriple
(
    const dictionary& dict,
    const word& key,
    const bool integers
)
{
    ITstream& is = dict.lookup(key, keyType::LITERAL);
    const std::string want =
        integers ? "three positive integers, e.g. (204 56 13)"
                 : "three numbers, e.g. (1 1 1)";
    FixedList<scalar, 3> v;
    token t;
    bool ok =
        is.nRemainingTokens() == 5 && (is.read(t), t.good())
     && t.isPunctuation() && t.pToken() == token::BEGIN_LIST;
    for (label i = 0; ok && i < 3; ++i)
    {
        ok = (is.read(t), t.good()) && (integers ? t.isLabel() : t.isNumber());
        if (ok)
        {
            v[i] = integers ? scalar(t.labelToken()) : t.number();
            ok = !integers || t.labelToken() > 0;
        }
    }
    ok = ok && (is.read(t), t.good())
      && t.isPunctuation() && t.pToken() == token::END_LIST;
    if (!ok)
    {
        badEntry(dict, key, "needs " + want);
    }
    return v;
}


bool readSwitch(const dictionary& dict, const word& key)
{
    const token t = oneToken(dict, key, "yes or no");
    if (t.isWord())
    {
        const Switch sw(t.wordToken(), true);
        if (sw.valid())
        {
            return bool(sw);
        }
    }
    else if (t.isLabel() && (t.labelToken() == 0 || t.labelToken() == 1))
    {
        return t.labelToken() == 1;
    }
    badEntry(dict, key, "needs yes or no");
    return false;
}


// A copy of f named name with calculated patches (constraint patches keep
// their type) holding f's boundary values, constraint patches evaluated from
// the cells: the field as OpenFOAM reads it back when written
volVectorField calculated(const word& name, const tmp<volVectorField>& tf)
{
    const volVectorField& f = tf();
    volVectorField out
    (
        IOobject
        (
            name,
            f.time().timeName(),
            f.mesh(),
            IOobject::NO_READ,
            IOobject::NO_WRITE,
            false
        ),
        f.mesh(),
        dimensioned<vector>(f.dimensions(), Zero),
        calculatedFvPatchField<vector>::typeName
    );
    out.primitiveFieldRef() = f.primitiveField();
    forAll(out.boundaryField(), patchi)
    {
        out.boundaryFieldRef()[patchi] == f.boundaryField()[patchi];
    }
    out.correctBoundaryConditions();
    tf.clear();
    return out;
}


bool littleEndian()
{
    const std::uint16_t one = 1;
    return *reinterpret_cast<const unsigned char*>(&one) == 1;
}

} // End anonymous namespace


// * * * * * * * * * * * * * * Private Functions * * * * * * * * * * * * * * //

void Foam::couplingGridWriter::readDict(const dictionary& dict)
{
    const FixedList<scalar, 3> o = readTriple(dict, "origin", false);
    origin_ = vector(o[0], o[1], o[2]);

    const FixedList<scalar, 3> s = readTriple(dict, "spacing", false);
    spacing_ = vector(s[0], s[1], s[2]);
    if (!(cmptMin(spacing_) > 0))
    {
        badEntry
        (
            dict, "spacing",
            "(" + num3(spacing_) + "): every spacing must be > 0"
        );
    }

    const FixedList<scalar, 3> c = readTriple(dict, "counts", true);
    scalar total = 1;
    for (label i = 0; i < 3; ++i)
    {
        counts_[i] = label(c[i]);
        total *= c[i];
    }
    if (total > scalar(labelMax/8))
    {
        badEntry(dict, "counts", "too many nodes");
    }

    mirrorY_ = readSwitch(dict, "mirrorY");
    speed_ = readNumber(dict, "speed");

    hullSha256_ = readText(dict, "hullSha256");
    bool hex = hullSha256_.size() == 64;
    for (const char ch : hullSha256_)
    {
        hex = hex && std::isxdigit(static_cast<unsigned char>(ch));
    }
    if (!hex)
    {
        badEntry
        (
            dict, "hullSha256",
            "'" + hullSha256_ + "' is not a sha256: needs 64 hex digits"
            " (quoted)"
        );
    }

    timeOffset_ = readNumber(dict, "timeOffset");
    writeFrom_ = readNumber(dict, "writeFrom");

    dir_ = readText(dict, "directory");
    dir_.expand();
    if (dir_.empty())
    {
        badEntry(dict, "directory", "needs a folder name");
    }
    if (!dir_.isAbsolute())
    {
        dir_ = mesh_.time().globalPath()/dir_;
    }
    dir_.clean();

    writeFields_ = false;
    if (dict.found("writeFields", keyType::LITERAL))
    {
        writeFields_ = readSwitch(dict, "writeFields");
    }

    comment_.clear();
    if (dict.found("comment", keyType::LITERAL))
    {
        ITstream& is = dict.lookup("comment", keyType::LITERAL);
        token t;
        is.read(t);
        if (t.isString() || t.isWord())
        {
            comment_.append(t.isString() ? t.stringToken() : t.wordToken());
        }
        else if (t.isPunctuation() && t.pToken() == token::BEGIN_LIST)
        {
            is.putBack(t);
            is >> comment_;
        }
        else
        {
            badEntry
            (
                dict, "comment", "needs a string or a list of strings"
            );
        }
    }
}


Foam::vector Foam::couplingGridWriter::displacement(scalar& departure) const
{
    const pointField& pts = mesh_.points();
    departure = 0;
    if (pts.empty())
    {
        return Zero;
    }
    const vector d = pts[0] - points0_[0];
    forAll(pts, i)
    {
        departure = max(departure, mag(pts[i] - points0_[i] - d));
    }
    return d;
}


void Foam::couplingGridWriter::findNodes(const vector& d)
{
    const label nx = counts_[0], ny = counts_[1];
    const label myProc = Pstream::myProcNo();
    const label nProcs = Pstream::nProcs();

    auto position = [&](const label n) -> point
    {
        const label i = n % nx, j = (n/nx) % ny, k = n/(nx*ny);
        point p = origin_ + cmptMultiply(spacing_, vector(i, j, k)) + d;
        if (mirrorY_ && j == 0 && origin_.y() == 0)
        {
            p.y() += nudge;
        }
        return p;
    };

    // findCell of meshSearch (the sampler's), but a cell must also hold the
    // point in its bounding box: on the snapped hull a badly decomposed cell
    // (OpenFOAM's "No base point ... produces a valid tet decomposition")
    // otherwise claims points metres outside it, e.g. water at z = +2 m
    meshSearch search(mesh_);
    const indexedOctree<treeDataCell>& tree = search.cellTree();
    List<boundBox> cellBb(mesh_.nCells());
    forAll(cellBb, celli)
    {
        cellBb[celli] = boundBox(mesh_.points(), mesh_.cellPoints()[celli], false);
        cellBb[celli].min() -= vector::uniform(nudge);
        cellBb[celli].max() += vector::uniform(nudge);
    }
    auto holds = [&](const label celli, const point& p) -> bool
    {
        return
            cellBb[celli].contains(p)
         && mesh_.pointInCell(p, celli, polyMesh::CELL_TETS);
    };
    auto findCell = [&](const point& p, bool& claimed) -> label
    {
        claimed = false;
        if (tree.nodes().empty())
        {
            return -1;
        }
        for (const label index : tree.findIndices(p))
        {
            const label celli = tree.shapes().cellLabels()[index];
            if (holds(celli, p))
            {
                return celli;
            }
            claimed = claimed || mesh_.pointInCell(p, celli, polyMesh::CELL_TETS);
        }
        return -1;
    };

    const wallClock::time_point tStart = wallClock::now();

    // Pass 1: the node itself. owner: the lowest rank that holds it
    labelList cellOf(nNodes_, -1);
    labelList code(nNodes_, labelMax);
    labelList claimedAt(nNodes_, 0);    // a cell claims it outside its box
    for (label n = 0; n < nNodes_; ++n)
    {
        bool claimed;
        cellOf[n] = findCell(position(n), claimed);
        claimedAt[n] = claimed;
        if (cellOf[n] >= 0)
        {
            code[n] = myProc;
        }
    }
    Pstream::listCombineGather(code, minEqOp<label>());
    Pstream::listCombineScatter(code);

    // Pass 2, nodes no processor holds: nudged along +-x, +-y, +-z;
    // the first direction any processor finds, then the lowest rank
    const vector dirs[6] =
    {
        vector(1, 0, 0), vector(-1, 0, 0), vector(0, 1, 0),
        vector(0, -1, 0), vector(0, 0, 1), vector(0, 0, -1)
    };
    labelList nudged(nNodes_, -1);
    labelList code2(nNodes_, labelMax);
    for (label n = 0; n < nNodes_; ++n)
    {
        if (code[n] != labelMax)
        {
            continue;
        }
        for (label k = 0; k < 6; ++k)
        {
            bool claimed;
            const label celli =
                findCell(position(n) + nudge*dirs[k], claimed);
            claimedAt[n] = claimedAt[n] || claimed;
            if (celli >= 0)
            {
                cellOf[n] = celli;
                nudged[n] = k;
                code2[n] = k*nProcs + myProc;
                break;
            }
        }
    }
    Pstream::listCombineGather(code2, minEqOp<label>());
    Pstream::listCombineScatter(code2);
    Pstream::listCombineGather(claimedAt, maxEqOp<label>());

    nodes_.setSize(nNodes_);
    label nLocal = 0;
    label nNudged = 0;
    label nClaimed = 0;
    weights_.clear();
    for (label n = 0; n < nNodes_; ++n)
    {
        label owner = code[n];
        if (owner == labelMax && code2[n] != labelMax)
        {
            owner = code2[n] % nProcs;
            ++nNudged;
        }
        if (owner != labelMax)
        {
            ++nFound_;
        }
        else if (Pstream::master() && claimedAt[n])
        {
            ++nClaimed;     // left out: OpenFOAM's own sampling takes it
        }
        if (owner != myProc)
        {
            continue;
        }
        const point p =
            code[n] == myProc
          ? position(n)
          : position(n) + nudge*dirs[nudged[n]];
        nodes_[nLocal++] = n;
        weights_.push_back(cellPointWeight(mesh_, p, cellOf[n]));
    }
    nodes_.setSize(nLocal);

    // The master keeps every processor's node list (they never change)
    procNodes_.setSize(nProcs);
    procNodes_[myProc] = nodes_;
    Pstream::gatherList(procNodes_);

    // alpha: the cells of nAlpha points evenly spaced along the vertical
    // segment of one spacing centred on each node, set off the node's
    // vertical by `nudge` in x and y (so that a column on a vertical face
    // takes one side, the same in serial and parallel); each point counted
    // once, by the lowest rank that holds it
    const label M = nAlpha;
    const label nSub = nNodes_*M;
    labelList subCell(nSub, -1);
    labelList subCode(nSub, labelMax);
    const wallClock::time_point tNodes = wallClock::now();
    treeBoundBox localBb(mesh_.points());
    localBb.min() -= vector::uniform(nudge);
    localBb.max() += vector::uniform(nudge);
    for (label n = 0; n < nNodes_; ++n)
    {
        const point p0 = position(n) + vector(nudge, nudge, 0);
        label seed = cellOf[n];
        for (label m = 0; m < M; ++m)
        {
            const point p =
                p0 + vector(0, 0, ((m + 0.5)/M - 0.5)*spacing_.z());
            label celli = -1;
            if (seed >= 0 && holds(seed, p))
            {
                celli = seed;
            }
            else if (localBb.contains(p))
            {
                bool claimed;
                celli = findCell(p, claimed);
            }
            if (celli >= 0)
            {
                seed = celli;
                subCell[n*M + m] = celli;
                subCode[n*M + m] = myProc;
            }
        }
    }
    Pstream::listCombineGather(subCode, minEqOp<label>());
    Pstream::listCombineScatter(subCode);

    DynamicList<label> segNodes, segStart, segCells;
    segStart.append(0);
    for (label n = 0; n < nNodes_; ++n)
    {
        const label before = segCells.size();
        for (label m = 0; m < M; ++m)
        {
            if (subCode[n*M + m] == myProc)
            {
                segCells.append(subCell[n*M + m]);
            }
        }
        if (segCells.size() > before)
        {
            segNodes.append(n);
            segStart.append(segCells.size());
        }
    }
    segNodes_.transfer(segNodes);
    segStart_.transfer(segStart);
    segCells_.transfer(segCells);

    procSegNodes_.setSize(nProcs);
    procSegNodes_[myProc] = segNodes_;
    Pstream::gatherList(procSegNodes_);
    if (Pstream::master())
    {
        segCount_.setSize(nNodes_, 0);
        segHullBelow_.setSize(nNodes_, 0);
        for (label q = 0; q < nSub; ++q)
        {
            if (subCode[q] != labelMax)
            {
                ++segCount_[q/M];
            }
            else if
            (
                position(q/M).z() + ((q%M + 0.5)/M - 0.5)*spacing_.z() < 0
            )
            {
                ++segHullBelow_[q/M];
            }
        }
    }

    // Log: nodes, nodes found, the grid's box in the mesh now
    const point lo = origin_ + d;
    const point hi =
        origin_ + d
      + cmptMultiply
        (
            spacing_,
            vector(counts_[0] - 1, counts_[1] - 1, counts_[2] - 1)
        );
    boundBox meshBox(mesh_.points(), true);     // reduced over processors
    Info<< "couplingGrid: " << dictPath_.c_str() << ": " << nNodes_ << " nodes ("
        << counts_[0] << " x " << counts_[1] << " x " << counts_[2]
        << ", spacing " << num3(spacing_).c_str() << " m), "
        << nFound_ << " found in the fluid mesh";
    if (nNudged)
    {
        Info<< " (" << nNudged << " of them " << nudge
            << " m off, on a face)";
    }
    if (nClaimed)
    {
        Info<< " (" << nClaimed << " nodes that a badly decomposed cell"
            << " claims outside its bounding box left out)";
    }
    if (Pstream::parRun())
    {
        Info<< ", per processor";
        forAll(procNodes_, proci)
        {
            Info<< ' ' << procNodes_[proci].size();
        }
    }
    Info<< nl
        << "couplingGrid: search " << seconds(tStart, tNodes)
        << " s for the nodes, " << seconds(tNodes, wallClock::now())
        << " s for the " << nAlpha << " alpha points of each" << nl
        << "couplingGrid: grid box in the mesh (" << num3(lo).c_str()
        << ") .. (" << num3(hi).c_str() << ") m at fluid time "
        << mesh_.time().timeName() << " (ship frame + mesh displacement ("
        << num3(d).c_str() << ")); mesh bounds " << meshBox << nl
        << "couplingGrid: snapshots to " << dir_.c_str() << " after every step from "
        << "fluid time " << num(writeFrom_).c_str()
        << " on, time = fluid time - " << num(timeOffset_).c_str()
        << ", mirrorY " << Switch(mirrorY_) << nl << endl;
    if (nFound_ == 0)
    {
        WarningInFunction
            << "couplingGrid: no node of the grid lies in the fluid mesh"
            << " (check origin, spacing and counts in " << dictPath_ << ")"
            << endl;
    }
}


void Foam::couplingGridWriter::clearDirectory() const
{
    if (!Pstream::master())
    {
        return;
    }
    if (!isDir(dir_) && !mkDir(dir_))
    {
        FatalErrorInFunction
            << "couplingGrid: cannot make the folder " << dir_
            << exit(FatalError);
    }
    // A run starts a fresh series: earlier snapshots, done and failed go
    label removed = 0;
    for (const fileName& f : readDir(dir_, fileName::FILE, false))
    {
        const std::string& s = f;
        const bool snap =
            s.compare(0, 9, "snapshot_") == 0
         && (
                (s.size() > 4 && s.compare(s.size() - 4, 4, ".bin") == 0)
             || (s.size() > 8 && s.compare(s.size() - 8, 8, ".bin.tmp") == 0)
            );
        if (snap || s == "done" || s == "done.tmp" || s == "failed")
        {
            rm(dir_/f);
            ++removed;
        }
    }
    if (removed)
    {
        Info<< "couplingGrid: removed " << removed
            << " files of an earlier run from " << dir_.c_str() << endl;
    }
}


void Foam::couplingGridWriter::writeFile
(
    const fileName& name,
    const std::string& header,
    const std::vector<float>& data
) const
{
    const fileName path = dir_/name;
    const std::string tmp = path + ".tmp";
    {
        std::ofstream f(tmp.c_str(), std::ios::binary | std::ios::trunc);
        f.write(header.data(), header.size());
        if (!data.empty())
        {
            if (littleEndian())
            {
                f.write
                (
                    reinterpret_cast<const char*>(data.data()),
                    data.size()*sizeof(float)
                );
            }
            else
            {
                std::vector<float> swapped(data);
                for (float& v : swapped)
                {
                    char* b = reinterpret_cast<char*>(&v);
                    std::swap(b[0], b[3]);
                    std::swap(b[1], b[2]);
                }
                f.write
                (
                    reinterpret_cast<const char*>(swapped.data()),
                    swapped.size()*sizeof(float)
                );
            }
        }
        f.close();
        if (!f)
        {
            FatalErrorInFunction
                << "couplingGrid: cannot write " << tmp.c_str()
                << exit(FatalError);
        }
    }
    if (std::rename(tmp.c_str(), path.c_str()) != 0)
    {
        FatalErrorInFunction
            << "couplingGrid: cannot rename " << tmp.c_str() << " to " << path
            << ": " << std::strerror(errno) << exit(FatalError);
    }
}


// * * * * * * * * * * * * * * * * Constructor * * * * * * * * * * * * * * * //

Foam::couplingGridWriter::couplingGridWriter
(
    const fvMesh& mesh,
    const volVectorField& U,
    const volScalarField& p_rgh,
    const volScalarField& alpha
)
:
    mesh_(mesh),
    U_(U),
    p_rgh_(p_rgh),
    alpha_(alpha),
    active_(false),
    dictPath_(mesh.time().globalPath()/"system"/"couplingGrid"),
    origin_(Zero),
    spacing_(Zero),
    counts_(0),
    mirrorY_(false),
    writeFields_(false),
    speed_(0),
    timeOffset_(0),
    writeFrom_(0),
    nNodes_(0),
    nFound_(0),
    nWritten_(0),
    lastTime_(std::numeric_limits<scalar>::quiet_NaN()),
    tInterp_(0),
    tGather_(0),
    tFile_(0),
    tSteps_(0),
    tLast_(0),
    nSteps_(0),
    haveLastCall_(false)
{
    bool present = isFile(dictPath_);
    Pstream::scatter(present);      // the master's view, on every processor
    if (!present)
    {
        return;
    }
    active_ = true;
    const wallClock::time_point t0 = wallClock::now();

    {
        IFstream is(dictPath_);
        if (!is.good())
        {
            FatalErrorInFunction
                << "couplingGrid: cannot read " << dictPath_
                << exit(FatalError);
        }
        dictionary dict(is);
        dict.name() = dictPath_;
        readDict(dict);
    }
    nNodes_ = counts_[0]*counts_[1]*counts_[2];

    // The mesh at the start of its motion (this processor's)
    pointIOField points0
    (
        IOobject
        (
            "points",
            mesh.time().constant(),
            polyMesh::meshSubDir,
            mesh,
            IOobject::MUST_READ,
            IOobject::NO_WRITE,
            false
        )
    );
    points0_.transfer(points0);
    if (points0_.size() != mesh.nPoints())
    {
        FatalErrorInFunction
            << "couplingGrid: constant/polyMesh/points has "
            << points0_.size() << " points, the mesh " << mesh.nPoints()
            << exit(FatalError);
    }

    scalar departure;
    vector d = displacement(departure);
    reduce(departure, maxOp<scalar>());
    if (departure > rigidTol)
    {
        FatalErrorInFunction
            << "couplingGrid: the mesh is not a rigid translation of "
            << "constant/polyMesh/points (a point is " << departure
            << " m off): the coupling grid needs the rigid surge"
            << exit(FatalError);
    }
    // The master's displacement on every processor (round-off apart, the same)
    Pstream::scatter(d);

    findNodes(d);
    clearDirectory();
    Info<< "couplingGrid: set up in "
        << seconds(t0, wallClock::now()) << " s" << nl << endl;
}


// * * * * * * * * * * * * * * * Member Functions  * * * * * * * * * * * * * //

void Foam::couplingGridWriter::write()
{
    if (!active_)
    {
        return;
    }
    const wallClock::time_point t0 = wallClock::now();
    if (haveLastCall_)
    {
        tSteps_ += seconds(lastCall_, t0);
        ++nSteps_;
    }
    lastCall_ = t0;
    haveLastCall_ = true;

    // The mesh must still be a rigid translation of its start
    scalar departure;
    vector d = displacement(departure);
    reduce(departure, maxOp<scalar>());
    if (departure > rigidTol)
    {
        FatalErrorInFunction
            << "couplingGrid: at fluid time " << mesh_.time().timeName()
            << " the mesh is no longer a rigid translation of "
            << "constant/polyMesh/points (a point is " << departure
            << " m off): the coupling grid needs the rigid surge"
            << exit(FatalError);
    }
    Pstream::scatter(d);

    const scalar tf = mesh_.time().value();
    if (tf < writeFrom_ - 1e-9*max(scalar(1), mag(writeFrom_)))
    {
        return;
    }

    // This processor's nodes, 7 values each
    // The water's values: cellPoint of alpha U and alpha grad(p_rgh) over
    // cellPoint of alpha, so that the air's velocity (metres per second
    // above a surface that moves at centimetres) stays out of the water's
    // nodes; plain cellPoint where the node sees no water (air)
    tmp<volVectorField> tgradp(fvc::grad(p_rgh_));
    const volVectorField gradp(calculated("couplingGridGradPrgh", tgradp()));
    tgradp.clear();
    const volVectorField aU(calculated("couplingGridAlphaU", alpha_*U_));
    const volVectorField aG(calculated("couplingGridAlphaGradPrgh", alpha_*gradp));
    if (writeFields_ && mesh_.time().writeTime())
    {
        gradp.write();
        aU.write();
        aG.write();
    }
    const interpolationCellPoint<vector> iU(U_);
    const interpolationCellPoint<vector> iG(gradp);
    const interpolationCellPoint<vector> iAU(aU);
    const interpolationCellPoint<vector> iAG(aG);
    const interpolationCellPoint<scalar> iA(alpha_);
    const label nx = counts_[0], ny = counts_[1];
    const bool zeroYLayer = mirrorY_ && origin_.y() == 0;
    // Persistent buffers (fresh multi-MB blocks every step cost page faults):
    // the master's nodes go straight into the snapshot, NaN where no
    // processor holds a node (never written), the others' into the block
    // they send
    if (Pstream::master() && data_.empty())
    {
        data_.assign(7*nNodes_, std::numeric_limits<float>::quiet_NaN());
        alphaSum_.assign(nNodes_, 0.0);
    }
    sendVals_.resize(7*nodes_.size());
    sendSums_.resize(segNodes_.size());
    forAll(nodes_, k)
    {
        const cellPointWeight& w = weights_[k];
        const scalar a = iA.interpolate(w);
        vector u, g;
        if (a >= waterMin)
        {
            u = iAU.interpolate(w)/a;
            g = iAG.interpolate(w)/a;
        }
        else
        {
            u = iU.interpolate(w);
            g = iG.interpolate(w);
        }
        if (zeroYLayer && (nodes_[k]/nx) % ny == 0)
        {
            u.y() = 0;      // the symmetry plane
            g.y() = 0;
        }
        float* v = Pstream::master() ? &data_[7*nodes_[k]] : &sendVals_[7*k];
        v[0] = u.x(); v[1] = u.y(); v[2] = u.z();
        v[3] = g.x(); v[4] = g.y(); v[5] = g.z();
        v[6] = alpha_[w.cell()];    // replaced by the segment's mean below
    }

    // alpha summed over this processor's points of each node's segment
    forAll(segNodes_, si)
    {
        double sum = 0;
        for (label q = segStart_[si]; q < segStart_[si + 1]; ++q)
        {
            sum += alpha_[segCells_[q]];
        }
        if (Pstream::master())
        {
            alphaSum_[segNodes_[si]] = sum;
        }
        else
        {
            sendSums_[si] = sum;
        }
    }
    // (the timings: interpolation up to the slowest processor, then gather)
    if (Pstream::parRun())
    {
        label sync = 0;
        reduce(sync, sumOp<label>());
    }
    const wallClock::time_point t1 = wallClock::now();

    // Onto the master, as raw blocks of known size (the node lists never
    // change; OpenFOAM's serialising streams took about 10 ns a byte here)
    if (Pstream::master())
    {
        recvVals_.resize(Pstream::nProcs());
        recvSums_.resize(Pstream::nProcs());
        for (int proci = Pstream::firstSlave(); proci <= Pstream::lastSlave(); ++proci)
        {
            const labelList& nodes = procNodes_[proci];
            const labelList& segNodes = procSegNodes_[proci];
            std::vector<float>& vals = recvVals_[proci];
            std::vector<double>& sums = recvSums_[proci];
            vals.resize(7*nodes.size());
            sums.resize(segNodes.size());
            if (!vals.empty())
            {
                UIPstream::read
                (
                    Pstream::commsTypes::scheduled, proci,
                    reinterpret_cast<char*>(vals.data()),
                    vals.size()*sizeof(float)
                );
            }
            if (!sums.empty())
            {
                UIPstream::read
                (
                    Pstream::commsTypes::scheduled, proci,
                    reinterpret_cast<char*>(sums.data()),
                    sums.size()*sizeof(double)
                );
            }
            forAll(nodes, k)
            {
                std::copy(&vals[7*k], &vals[7*k] + 7, &data_[7*nodes[k]]);
            }
            forAll(segNodes, si)
            {
                // a node's segment may lie on several processors
                alphaSum_[segNodes[si]] += sums[si];
            }
        }
        // A node found: alpha the mean over its segment's points, a point in
        // no fluid cell (in the hull) water below z = 0 and air above, so
        // that the calm surface at the hull comes out at z = 0
        for (label n = 0; n < nNodes_; ++n)
        {
            if (segCount_[n] > 0 && !std::isnan(data_[7*n]))
            {
                data_[7*n + 6] =
                    float((alphaSum_[n] + segHullBelow_[n])/nAlpha);
            }
            alphaSum_[n] = 0;
        }
    }
    else
    {
        if (!sendVals_.empty())
        {
            UOPstream::write
            (
                Pstream::commsTypes::scheduled, Pstream::masterNo(),
                reinterpret_cast<const char*>(sendVals_.data()),
                sendVals_.size()*sizeof(float)
            );
        }
        if (!sendSums_.empty())
        {
            UOPstream::write
            (
                Pstream::commsTypes::scheduled, Pstream::masterNo(),
                reinterpret_cast<const char*>(sendSums_.data()),
                sendSums_.size()*sizeof(double)
            );
        }
    }
    const wallClock::time_point t2 = wallClock::now();

    const scalar t = tf - timeOffset_;
    if (Pstream::master())
    {
        std::ostringstream h;
        h   << "# icefoam flow grid 2\n"
            << "# made by iceInterFoam (couplingGridWriter) from "
            << dictPath_.c_str() << "\n"
            << "# case " << mesh_.time().globalPath().c_str() << ", "
            << Pstream::nProcs() << " processor(s)\n"
            << "# fluid time " << num(tf) << " s, time step "
            << num(mesh_.time().deltaTValue()) << " s, mesh displacement "
            << num3(d) << " m\n";
        for (const string& line : comment_)
        {
            std::istringstream lines(line);
            std::string one;
            while (std::getline(lines, one))
            {
                h << "# " << one << "\n";
            }
        }
        h   << "speed " << num(speed_) << "\n"
            << "hull_sha256 " << hullSha256_.c_str() << "\n"
            << "time " << num(t) << "\n"
            << "mirror_y " << (mirrorY_ ? 1 : 0) << "\n"
            << "origin " << num3(origin_) << "\n"
            << "spacing " << num3(spacing_) << "\n"
            << "counts " << counts_[0] << " " << counts_[1] << " "
            << counts_[2] << "\n"
            << "columns ux uy uz gx gy gz alpha\n"
            << "data float32\n";
        char name[64];
        std::snprintf(name, sizeof(name), "snapshot_%06d.bin", int(nWritten_));
        writeFile(name, h.str(), data_);
    }
    const wallClock::time_point t3 = wallClock::now();

    tInterp_ += seconds(t0, t1);
    tGather_ += seconds(t1, t2);
    tFile_ += seconds(t2, t3);
    tLast_ = seconds(t0, t3);
    Info<< "couplingGrid: snapshot " << nWritten_ << ", time " << num(t).c_str()
        << " (fluid " << mesh_.time().timeName() << "), "
        << 1e3*seconds(t0, t3) << " ms (interpolation "
        << 1e3*seconds(t0, t1) << ", gather " << 1e3*seconds(t1, t2)
        << ", file " << 1e3*seconds(t2, t3) << ")" << endl;
    ++nWritten_;
    lastTime_ = t;
}


void Foam::couplingGridWriter::end()
{
    if (!active_)
    {
        return;
    }
    if (Pstream::master())
    {
        writeFile
        (
            "done",
            "snapshots " + std::to_string(nWritten_) + " last_time "
          + num(lastTime_) + "\n",
            std::vector<float>()
        );
    }
    const scalar n = max(nWritten_, label(1));
    const scalar writer = (tInterp_ + tGather_ + tFile_)/n;
    Info<< "couplingGrid: " << nWritten_ << " snapshots in " << dir_.c_str()
        << ", done written" << nl
        << "couplingGrid: writer " << 1e3*writer << " ms per snapshot"
        << " (interpolation " << 1e3*tInterp_/n << ", gather "
        << 1e3*tGather_/n << ", file " << 1e3*tFile_/n << ")";
    if (nSteps_ > 0)
    {
        // The intervals between calls hold every snapshot's writer but the
        // last one's: what is left is the fluid's own steps
        const scalar fluid =
            (tSteps_ - (tInterp_ + tGather_ + tFile_ - tLast_))/nSteps_;
        Info<< "; the fluid's own wall per step " << 1e3*fluid << " ms ("
            << nSteps_ << " steps): the writer adds "
            << 100*writer/max(fluid, SMALL) << " %";
    }
    Info<< nl << endl;
}


// ************************************************************************* //
