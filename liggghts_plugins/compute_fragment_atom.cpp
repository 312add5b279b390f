/* compute fragment/atom: connected components of the bond graph of a
   fix bond/parallel. Documentation: doc/compute_fragment_atom.txt

   Labelling. Each rank joins its local atoms with their bond partners (local
   or ghost) in a union-find forest over local + ghost indices, so a fragment
   that lies inside one subdomain is labelled in a single pass. Every atom
   starts with its own tag as label. Each sweep gives every local atom the
   smallest label found in its union-find set (ghost labels included), then
   forward communication copies the owners' labels onto the ghosts. The loop
   ends when no rank changed a label (MPI_Allreduce). The fixed point is the
   smallest tag of each connected component, whatever the decomposition; the
   number of sweeps grows with the number of subdomain crossings along a
   fragment, not with its size.

   Statistics. Each rank counts its atoms per label, sends (label, count)
   pairs to rank label % nprocs (MPI_Alltoallv), which sums the counts of the
   labels it is responsible for; histograms, count and largest size are then
   reduced with MPI_Allreduce. */

#include "compute_fragment_atom.h"

#include <climits>
#include <cstdio>
#include <cstring>
#include <string>
#include <unordered_map>
#include <vector>

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "fix_bond_parallel.h"
#include "force.h"
#include "memory.h"
#include "modify.h"
#include "update.h"

using namespace LAMMPS_NS;

ComputeFragmentAtom::ComputeFragmentAtom(LAMMPS *lmp, int &iarg, int narg, char **arg) :
  Compute(lmp, iarg, narg, arg),
  bond_fix_id(NULL), bond_fix(NULL), nbins(20), nmax(0), fragment(NULL),
  stats_step(-1), iterations(0)
{
  if (iarg >= narg) error->all(FLERR, "Illegal compute fragment/atom command: expected 'fragment/atom bond_fix_ID [bins N]'");
  bond_fix_id = new char[strlen(arg[iarg]) + 1];
  strcpy(bond_fix_id, arg[iarg]);
  ++iarg;
  while (iarg < narg) {
    if (!strcmp(arg[iarg], "bins")) {
      if (iarg + 1 >= narg) error->all(FLERR, "Compute fragment/atom: keyword 'bins' needs a value");
      nbins = force->inumeric(FLERR, arg[iarg + 1]);
      if (nbins < 1 || nbins > 62) error->all(FLERR, "Compute fragment/atom: bins must be in 1..62");
      iarg += 2;
    } else {
      std::string msg = std::string("Compute fragment/atom: unknown keyword '") + arg[iarg] + "'; valid: bins";
      error->all(FLERR, msg.c_str());
    }
  }

  peratom_flag = 1;
  size_peratom_cols = 0;
  vector_flag = 1;
  size_vector = 4;
  extvector = 0;
  array_flag = 1;
  size_array_rows = nbins;
  size_array_cols = 2;
  extarray = 0;
  comm_forward = 1;

  vector = stats;
  for (int k = 0; k < 4; ++k) stats[k] = 0.0;
  memory->create(array, nbins, 2, "fragment/atom:array");
  for (int b = 0; b < nbins; ++b) array[b][0] = array[b][1] = 0.0;
}

ComputeFragmentAtom::~ComputeFragmentAtom()
{
  delete[] bond_fix_id;
  memory->destroy(fragment);
  memory->destroy(array);
}

void ComputeFragmentAtom::init()
{
  if (atom->tag_enable == 0) error->all(FLERR, "Compute fragment/atom needs atom IDs");
  if (atom->map_style == 0)
    error->all(FLERR, "Compute fragment/atom needs 'atom_modify map array' (or hash) before the box is created");
  const int ifix = modify->find_fix(bond_fix_id);
  if (ifix < 0) {
    std::string msg = std::string("Compute fragment/atom: no fix with ID '") + bond_fix_id + "'";
    error->all(FLERR, msg.c_str());
  }
  bond_fix = dynamic_cast<FixBondParallel *>(modify->fix[ifix]);
  if (!bond_fix) {
    std::string msg = std::string("Compute fragment/atom: fix '") + bond_fix_id + "' is not a fix bond/parallel";
    error->all(FLERR, msg.c_str());
  }
}

/* ---------------------------------------------------------------------- */

int ComputeFragmentAtom::find_root(int i)
{
  while (parent[i] != i) {
    parent[i] = parent[parent[i]];  // path halving
    i = parent[i];
  }
  return i;
}

void ComputeFragmentAtom::compute_peratom()
{
  invoked_peratom = update->ntimestep;
  if (atom->nmax > nmax) {
    memory->destroy(fragment);
    nmax = atom->nmax;
    memory->create(fragment, nmax, "fragment/atom:fragment");
  }
  vector_atom = fragment;
  label_fragments();
  stats_step = -1;  // statistics must follow the new labels
}

void ComputeFragmentAtom::label_fragments()
{
  int *tag = atom->tag;
  int *mask = atom->mask;
  const int nlocal = atom->nlocal;
  const int nall = nlocal + atom->nghost;

  parent.resize(nall);
  for (int i = 0; i < nall; ++i) parent[i] = i;

  int missing = 0;
  for (int i = 0; i < nlocal; ++i) {
    if (!(mask[i] & groupbit)) continue;
    const int nb = bond_fix->bond_count(i);
    for (int k = 0; k < nb; ++k) {
      const int t = bond_fix->bond_partner(i, k);
      const int j = (t >= 1 && t <= atom->map_tag_max) ? atom->map(t) : -1;
      if (j < 0) { ++missing; continue; }
      if (!(mask[j] & groupbit)) continue;  // bonds leaving the group do not connect
      const int ri = find_root(i), rj = find_root(j);
      if (ri != rj) parent[ri < rj ? rj : ri] = ri < rj ? ri : rj;
    }
  }
  int missing_all = 0;
  MPI_Allreduce(&missing, &missing_all, 1, MPI_INT, MPI_SUM, world);
  if (missing_all && comm->me == 0) {
    char msg[200];
    snprintf(msg, sizeof(msg), "Compute fragment/atom: %d bond partners are neither local nor ghost atoms; "
             "those bonds are ignored", missing_all);
    error->warning(FLERR, msg);
  }

  for (int i = 0; i < nlocal; ++i) fragment[i] = (mask[i] & groupbit) ? tag[i] : 0.0;
  comm->forward_comm_compute(this);

  best.assign(nall, 0.0);
  iterations = 0;
  while (true) {
    ++iterations;
    for (int i = 0; i < nall; ++i) best[i] = 0.0;
    for (int i = 0; i < nall; ++i) {
      if (!(mask[i] & groupbit) || fragment[i] <= 0.0) continue;
      const int r = find_root(i);
      if (best[r] == 0.0 || fragment[i] < best[r]) best[r] = fragment[i];
    }
    int changed = 0;
    for (int i = 0; i < nlocal; ++i) {
      if (!(mask[i] & groupbit)) continue;
      const double b = best[find_root(i)];
      if (b < fragment[i]) { fragment[i] = b; changed = 1; }
    }
    int changed_all = 0;
    MPI_Allreduce(&changed, &changed_all, 1, MPI_INT, MPI_MAX, world);
    if (!changed_all) break;
    comm->forward_comm_compute(this);
  }
}

int ComputeFragmentAtom::pack_comm(int n, int *list, double *buf, int, int *)
{
  for (int i = 0; i < n; ++i) buf[i] = fragment[list[i]];
  return 1;
}

void ComputeFragmentAtom::unpack_comm(int n, int first, double *buf)
{
  for (int i = 0; i < n; ++i) fragment[first + i] = buf[i];
}

/* ---------------------------------------------------------------------- */

void ComputeFragmentAtom::gather_statistics()
{
  if (!(invoked_flag & INVOKED_PERATOM)) {  // labels not yet computed for this step
    compute_peratom();
    invoked_flag |= INVOKED_PERATOM;
  }
  if (stats_step == update->ntimestep) return;

  // atoms per label on this rank
  int *mask = atom->mask;
  const int nlocal = atom->nlocal;
  std::unordered_map<int, int> mine;
  for (int i = 0; i < nlocal; ++i)
    if (mask[i] & groupbit) ++mine[static_cast<int>(fragment[i])];

  // (label, count) pairs to the rank that owns label % nprocs
  const int nprocs = comm->nprocs;
  std::vector<int> sendcount(nprocs, 0), recvcount(nprocs, 0), sdispl(nprocs, 0), rdispl(nprocs, 0);
  for (const auto &lc : mine) sendcount[lc.first % nprocs] += 2;
  for (int p = 1; p < nprocs; ++p) sdispl[p] = sdispl[p - 1] + sendcount[p - 1];
  std::vector<int> sendbuf(sdispl[nprocs - 1] + sendcount[nprocs - 1] + 1);
  std::vector<int> fill(sdispl);
  for (const auto &lc : mine) {
    const int p = lc.first % nprocs;
    sendbuf[fill[p]++] = lc.first;
    sendbuf[fill[p]++] = lc.second;
  }
  MPI_Alltoall(&sendcount[0], 1, MPI_INT, &recvcount[0], 1, MPI_INT, world);
  for (int p = 1; p < nprocs; ++p) rdispl[p] = rdispl[p - 1] + recvcount[p - 1];
  const int nrecv = rdispl[nprocs - 1] + recvcount[nprocs - 1];
  std::vector<int> recvbuf(nrecv + 1);
  MPI_Alltoallv(&sendbuf[0], &sendcount[0], &sdispl[0], MPI_INT, &recvbuf[0], &recvcount[0], &rdispl[0], MPI_INT,
                world);

  std::unordered_map<int, double> size;  // fragments owned by this rank
  for (int m = 0; m < nrecv; m += 2) size[recvbuf[m]] += recvbuf[m + 1];

  std::vector<double> local(2 * nbins + 2, 0.0), all(2 * nbins + 2, 0.0);
  double largest = 0.0;
  for (const auto &ls : size) {
    const double s = ls.second;
    int b = 0;
    for (unsigned long long v = static_cast<unsigned long long>(s); v > 1 && b < nbins - 1; v >>= 1) ++b;
    local[2 * b] += 1.0;
    local[2 * b + 1] += s;
    local[2 * nbins] += 1.0;
    local[2 * nbins + 1] += s;
    if (s > largest) largest = s;
  }
  MPI_Allreduce(&local[0], &all[0], 2 * nbins + 2, MPI_DOUBLE, MPI_SUM, world);
  double largest_all = 0.0;
  MPI_Allreduce(&largest, &largest_all, 1, MPI_DOUBLE, MPI_MAX, world);
  int label_largest = INT_MAX;  // the smallest label among the largest fragments
  for (const auto &ls : size)
    if (ls.second == largest_all && ls.first < label_largest) label_largest = ls.first;
  int label_all = INT_MAX;
  MPI_Allreduce(&label_largest, &label_all, 1, MPI_INT, MPI_MIN, world);

  for (int b = 0; b < nbins; ++b) {
    array[b][0] = all[2 * b];
    array[b][1] = all[2 * b + 1];
  }
  const double nfrag = all[2 * nbins], natoms_group = all[2 * nbins + 1];
  stats[0] = nfrag;
  stats[1] = largest_all;
  stats[2] = nfrag > 0.0 ? natoms_group / nfrag : 0.0;
  stats[3] = nfrag > 0.0 ? static_cast<double>(label_all) : 0.0;
  stats_step = update->ntimestep;
}

void ComputeFragmentAtom::compute_vector()
{
  invoked_vector = update->ntimestep;
  gather_statistics();
}

void ComputeFragmentAtom::compute_array()
{
  invoked_array = update->ntimestep;
  gather_statistics();
}

double ComputeFragmentAtom::memory_usage()
{
  return nmax * sizeof(double) + parent.capacity() * sizeof(int) + best.capacity() * sizeof(double) +
         2.0 * nbins * sizeof(double);
}
