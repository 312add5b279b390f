// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 icefoam-dem contributors
/* fix bond/parallel, one step's bonds: the bond kernel (bond_kernel.h) run over the
   intact bonds, loads added to the atoms, broken bonds removed, counted and recorded.
   The rest of the fix (storage, migration, restart, diagnostics): fix_bond_parallel.cpp.

   Speed: the bonds a rank evaluates in a step are collected into a compact list
   (atom indices, both history copies, rest length, stiffness, strength factor), kept
   until atoms are re-indexed (re-neighbouring) or a bond breaks. The history of a bond is one
   64-byte aligned record, one cache line per copy, fetched a few bonds ahead; the
   three constants per bond are stored apart. The kernel runs on four bonds at a time
   (one per lane of an AVX register, where the CPU has AVX2, chosen at run time) or
   two (SSE2, the x86-64 baseline), and on single bonds for the rest. Every lane
   performs the operations of the one-bond form in the same order (bond_lanes.h), and
   the loads are added to the atoms in the order of the sequential loop over atoms and
   their bonds, so the results do not depend on the lane width and are those of
   evaluating one bond at a time, to the last bit. */

#include <cstring>
#include <vector>

#include "atom.h"
#include "bond_kernel.h"
#include "bond_record.h"
#include "domain.h"
#include "fix_bond_parallel.h"
#include "update.h"

using namespace LAMMPS_NS;
using namespace IceBond;

#ifndef PREFETCH_DISTANCE
#define PREFETCH_DISTANCE 8  // bonds
#endif

// Adds the loads of all intact bonds to local atoms, advancing their history by dt.
void FixBondParallel::apply_bonds(double dt)
{
  if (!bonds_now_valid) {
    bonds_now.clear();
    int i = 0, k = 0;
    collect_bonds(i, k, bonds_now, bonds_now.max_size());
    bonds_now_valid = true;
  }
  int mode = 0;
  std::size_t p = evaluate_bonds(bonds_now.data(), bonds_now.size(), dt, mode);
  if (p == bonds_now.size() || !fault.empty()) return;  // a fault stops the run in check_health

  // A bond broke. Its removal reorders the slots of its atoms, so the rest of the
  // step follows the sequential loop again from the broken bond's slot (which now
  // holds another bond), a chunk of bonds at a time; the next step collects anew.
  bonds_now_valid = false;
  const std::size_t CHUNK = 64;
  const BondRef *broken = &bonds_now[p];
  while (true) {
    int i, k;
    slot_of(broken->h, i, k);
    break_bond(*broken, mode);
    do {
      chunk.clear();
      collect_bonds(i, k, chunk, CHUNK);
      p = evaluate_bonds(chunk.data(), chunk.size(), dt, mode);
    } while (p == CHUNK && fault.empty());
    if (p == chunk.size() || !fault.empty()) return;
    broken = &chunk[p];
  }
}

// Appends to out, in the order of the sequential loop (local atoms i, their slots k),
// the bonds this rank evaluates, starting at slot k of atom i, until out holds max;
// leaves (i, k) at the next slot to visit. A bond whose atoms are both local is taken
// from its lower-tag atom only; one between two sleepers (keyword sleeping), whose atoms
// do not move, not at all.
void FixBondParallel::collect_bonds(int &i, int &k, std::vector<BondRef> &out, std::size_t max)
{
  int *tag = atom->tag, *mask = atom->mask;
  const int nlocal = atom->nlocal;
  const bool periodic = domain->xperiodic || domain->yperiodic || domain->zperiodic;

  for (; i < nlocal; ++i, k = 0) {
    for (; k < static_cast<int>(nbond[i]); ++k) {
      if (out.size() >= max) return;
      const int tag_j = partner[i][k];
      int j = atom->map(tag_j);
      if (j < 0) {  // skipped; the run stops in check_health
        if (fault.empty()) {
          char msg[320];
          snprintf(msg, sizeof(msg), "Fix bond/parallel: bond partner %d of atom %d is not on its rank at step "
                   BIGINT_FORMAT " (ghost cutoff too short, or the atom was lost: a blown-up run?)", tag_j, tag[i],
                   update->ntimestep);
          fault = msg;
        }
        continue;
      }
      if (periodic) j = domain->closest_image(i, j);
      const bool both_local = j < nlocal;
      if (both_local && tag_j < tag[i]) continue;  // evaluated from the lower tag
      if ((mask[i] & sleeping_bit) && (mask[j] & sleeping_bit)) continue;  // both held still: no change

      BondRef e;
      const bool i_is_a = tag[i] < tag_j;
      e.a = i_is_a ? i : j;
      e.b = i_is_a ? j : i;
      e.h = history(i, k);
      e.rest_length = rest[i][k * NREST + L0];
      e.kn = rest[i][k * NREST + KN];
      e.strength = rest[i][k * NREST + SF];
      out.push_back(e);
    }
  }
}

// Removes a broken bond from both atoms that hold a copy on this rank, and counts and
// records it once per bond: on the rank of its lower-tag atom.
void FixBondParallel::break_bond(const BondRef &e, int mode)
{
  int i, k;
  slot_of(e.h, i, k);
  if (i == e.a) {
    (mode == TENSION ? broken_tension : broken_shear) += 1.0;
    if (record) {
      double **x = atom->x;
      const double midpoint[3] = {0.5 * (x[e.a][0] + x[e.b][0]), 0.5 * (x[e.a][1] + x[e.b][1]),
                                  0.5 * (x[e.a][2] + x[e.b][2])};
      record->add(update->ntimestep, atom->tag[e.a], atom->tag[e.b], midpoint, mode);
    }
  }
  const int j = i == e.a ? e.b : e.a;
  if (j < atom->nlocal) {
    const int kj = find_slot(j, atom->tag[i]);
    if (kj >= 0) remove_bond(j, kj);
  }
  remove_bond(i, k);
}

// The atom and slot of a history record.
void FixBondParallel::slot_of(const double *h, int &i, int &k) const
{
  const std::size_t s = static_cast<std::size_t>(h - state) / NSTATE;
  i = static_cast<int>(s / max_bonds);
  k = static_cast<int>(s % max_bonds);
}

// What the kernel reads in every group of bonds, loaded once per step.
struct FixBondParallel::Context {
  const double *x, *v, *omega, *radius, *rmass;  // per-atom arrays (n x 3 contiguous)
  double *f, *torque;
  int nlocal;
  Params params;
};

// The bond kernel for the L lanes of T (bonds e[0..L)): advances the history of each
// bond by dt, both copies when both atoms are local, and adds the loads to whichever
// of a and b is local, bond by bond. Returns L, or the lane of the first bond that
// breaks (mode: its RuptureMode); the bonds after it are left untouched.
template <class T, bool DAMPED, bool SPREAD>
ALWAYS_INLINE int FixBondParallel::evaluate_lanes(const BondRef *e, const Context &c, int &mode)
{
  const int L = Lanes<T>::L;
  // the kernel's inputs, lane l from bond e[l], gathered where the kernel reads them
  struct Gather {
    const BondRef *e;
    const Context &c;
    ALWAYS_INLINE int BondRef::*end(End s) const { return s == END_A ? &BondRef::a : &BondRef::b; }
    ALWAYS_INLINE V3<T> at(const double *p, End s) const { return gather3<T>([&](int l) { return p + 3 * (e[l].*end(s)); }); }
    ALWAYS_INLINE T of(const double *p, End s) const { return Lanes<T>::gather([&](int l) { return p[e[l].*end(s)]; }); }
    ALWAYS_INLINE T each(double BondRef::*m) const { return Lanes<T>::gather([&](int l) { return e[l].*m; }); }
    ALWAYS_INLINE V3<T> x(End s) const { return at(c.x, s); }
    ALWAYS_INLINE V3<T> v(End s) const { return at(c.v, s); }
    ALWAYS_INLINE V3<T> omega(End s) const { return at(c.omega, s); }
    ALWAYS_INLINE T radius(End s) const { return of(c.radius, s); }
    ALWAYS_INLINE T mass(End s) const { return of(c.rmass, s); }
    ALWAYS_INLINE T rest_length() const { return each(&BondRef::rest_length); }
    ALWAYS_INLINE T kn() const { return each(&BondRef::kn); }
    ALWAYS_INLINE T strength() const
    {
      return SPREAD ? each(&BondRef::strength) : Lanes<T>::gather([](int) { return 1.0; });
    }
    ALWAYS_INLINE V3<T> Fs() const { return gather3<T>([&](int l) { return e[l].h + H_FS; }); }
    ALWAYS_INLINE T Mt() const { return Lanes<T>::gather([&](int l) { return e[l].h[H_MT]; }); }
    ALWAYS_INLINE V3<T> Mb() const { return gather3<T>([&](int l) { return e[l].h + H_MB; }); }
  };
  // the kernel's results, transposed into rows bond by bond as they come: the history
  // record (in its memory order) and the force on b and the two torques, as (x, y, z, -)
  struct Scatter {
    alignas(32) double rec[L][NSTATE];
    alignas(32) double load[L][3][4];
    Mask<T> broken, finite;
    enum { FB = 0, TA = 1, TB = 2 };
    ALWAYS_INLINE void moments(const T &Mt, const V3<T> &Mb) { transpose4(Mt, Mb.x, Mb.y, Mb.z, rec[0] + H_MT, NSTATE); }
    ALWAYS_INLINE void forces(const T &Fn, const V3<T> &Fs) { transpose4(Fn, Fs.x, Fs.y, Fs.z, rec[0] + H_FN, NSTATE); }
    ALWAYS_INLINE void rupture(const Mask<T> &b, const Mask<T> &f) { broken = b, finite = f; }
    ALWAYS_INLINE void loads(const V3<T> &f, const V3<T> &ta, const V3<T> &tb)
    {
      transpose4(f.x, f.y, f.z, f.z, load[0][FB], 12);
      transpose4(ta.x, ta.y, ta.z, ta.z, load[0][TA], 12);
      transpose4(tb.x, tb.y, tb.z, tb.z, load[0][TB], 12);
    }
  } out;
  bond_kernel<T, DAMPED>(Gather{e, c}, out, c.params);

  // A lane that breaks or is not finite ends the group: the bonds before it are
  // applied, those after it are left for the caller.
  int nok = L;
  if (!all(out.finite) || any(out.broken)) {
    for (nok = 0; nok < L; ++nok) {
      const BondRef &b = e[nok];
      if (!lane_true(out.finite, nok)) {  // the bonds from here on are left; the run stops in check_health
        char msg[256];
        snprintf(msg, sizeof(msg), "Fix bond/parallel: bond %d-%d has a non-finite load at step " BIGINT_FORMAT
                 " (time step too large?)", atom->tag[b.a], atom->tag[b.b], update->ntimestep);
        if (fault.empty()) fault = msg;
        break;
      }
      if (lane_true(out.broken, nok)) {
        const double *h = out.rec[nok];
        const History<double> after = {h[H_FN], load(h + H_FS), h[H_MT], load(h + H_MB)};
        mode = rupture_mode(after, section(c.params.radius_factor, c.radius[b.a], c.radius[b.b]), c.params);
        break;
      }
    }
  }

  const int nlocal = c.nlocal;
  double *f = c.f, *torque = c.torque;
  for (int l = 0; l < nok; ++l) {
    const std::ptrdiff_t a = e[l].a, b = e[l].b;
    std::memcpy(e[l].h, out.rec[l], sizeof(out.rec[l]));
    if (a < nlocal) {
      add3<true>(f + 3 * a, out.load[l][Scatter::FB]);  // -f_b
      add3<false>(torque + 3 * a, out.load[l][Scatter::TA]);
    }
    if (b < nlocal) {
      add3<false>(f + 3 * b, out.load[l][Scatter::FB]);
      add3<false>(torque + 3 * b, out.load[l][Scatter::TB]);
    }
  }
  return nok;
}

// Evaluates bonds e[0..n) in order, L = lanes of T at a time; returns the index of
// the first bond that breaks (its loads not applied; mode: its RuptureMode), or n.
template <class T, bool DAMPED, bool SPREAD>
ALWAYS_INLINE std::size_t FixBondParallel::evaluate_run(const BondRef *e, std::size_t n, double dt, int &mode)
{
  const Context c = {atom->x[0], atom->v[0], atom->omega[0], atom->radius, atom->rmass, atom->f[0], atom->torque[0],
                     atom->nlocal, {radius_factor, shear_per_normal, tensile_strength, shear_strength, damping,
                      rupture_moments ? 1.0 : 0.0, dt}};
  const std::size_t L = Lanes<T>::L, AHEAD = PREFETCH_DISTANCE;
  std::size_t p = 0;
  for (; p + L <= n; p += L) {
    // the history records are spread over the per-atom arrays: fetch them ahead
    if (p + AHEAD + L <= n)
      for (std::size_t q = p + AHEAD; q < p + AHEAD + L; ++q) __builtin_prefetch(e[q].h, 1);
    const int done = evaluate_lanes<T, DAMPED, SPREAD>(e + p, c, mode);
    if (done < static_cast<int>(L)) return p + done;
  }
  for (; p < n; ++p)
    if (evaluate_lanes<double, DAMPED, SPREAD>(e + p, c, mode) == 0) return p;
  return n;
}

// The kernel compiled for this fix's options: bond damping, spread of strengths (without
// one every strength factor is 1: the kernel need not read them).
template <class T>
ALWAYS_INLINE std::size_t FixBondParallel::evaluate_variant(const BondRef *e, std::size_t n, double dt, int &mode)
{
  const bool spread = weibull_modulus > 0.0;
  if (damping > 0.0)
    return spread ? evaluate_run<T, true, true>(e, n, dt, mode) : evaluate_run<T, true, false>(e, n, dt, mode);
  return spread ? evaluate_run<T, false, true>(e, n, dt, mode) : evaluate_run<T, false, false>(e, n, dt, mode);
}
#ifdef __x86_64__
// Compiled for AVX2 (256-bit registers, three-operand instructions; no FMA), called
// only where the CPU has it.
__attribute__((target("avx2"))) std::size_t FixBondParallel::evaluate_run_avx2(const BondRef *e, std::size_t n,
                                                                               double dt, int &mode)
{
  return evaluate_variant<v4d>(e, n, dt, mode);
}
#else
std::size_t FixBondParallel::evaluate_run_avx2(const BondRef *e, std::size_t n, double dt, int &mode)
{
  return evaluate_variant<v4d>(e, n, dt, mode);
}
#endif

std::size_t FixBondParallel::evaluate_bonds(const BondRef *e, std::size_t n, double dt, int &mode)
{
  if (use_avx2) return evaluate_run_avx2(e, n, dt, mode);
  return evaluate_variant<v2d>(e, n, dt, mode);
}
