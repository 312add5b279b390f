/* fix bond/parallel: Potyondy & Cundall (2004) parallel bonds, incremental form
   as in Ni et al. (2020) Eqs. 11-16. Documentation: doc/fix_bond_parallel.txt

   Each atom stores its own copy of every bond it takes part in (partner tag and
   history), so bonds migrate and restart with atoms. A bond is always evaluated
   with its atoms ordered by tag (a: lower, b: higher), so the two owners of a
   bond that spans two subdomains update identical copies and reach the same
   rupture decision bit for bit. A bond whose atoms are both local is evaluated
   once and both copies are written.

   Speed: the bonds a rank evaluates in a step are collected into a compact list
   (atom indices, both history copies, rest length, stiffness, strength factor), kept
   until atoms are re-indexed (re-neighbouring) or a bond breaks. The history of a bond is one
   64-byte aligned record, one cache line per copy, fetched a few bonds ahead; the
   three constants per bond are stored apart. The kernel runs on four bonds at a time
   (one per lane of an AVX register, where the CPU has AVX2, chosen at run time) or
   two (SSE2, the x86-64 baseline), and on single bonds for the rest. Every lane
   performs the operations of the one-bond form in the same order (there are no
   fused multiply-adds: no FMA instruction set is enabled), and the loads are added
   to the atoms in the order of the sequential loop over atoms and their bonds, so
   the results do not depend on the lane width and are those of evaluating one bond
   at a time, to the last bit. */

#include "fix_bond_parallel.h"

#ifdef __SSE2__
#include <emmintrin.h>
#endif

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>
#include <unordered_map>
#include <vector>

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "memory.h"
#include "update.h"

using namespace LAMMPS_NS;
using namespace FixConst;

namespace {

const double PI = 3.14159265358979323846;

#ifndef PREFETCH_DISTANCE
#define PREFETCH_DISTANCE 8  // bonds
#endif

// offsets in a bond's history record (FixBondParallel::FN ... NHIST, less FN)
enum { H_FN = 0, H_FS = 1, H_MT = 4, H_MB = 5 };

// splitmix64 (Steele, Lea & Flood 2014): a 64-bit mixing function
inline uint64_t splitmix64(uint64_t z)
{
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

#define ALWAYS_INLINE inline __attribute__((always_inline))
#pragma GCC diagnostic ignored "-Wpsabi"  // v4d values pass only between inlined functions

// Lane types: the bond kernel is written once for T = double (one bond), T = v2d (two
// bonds side by side in an SSE2 register, the x86-64 baseline) and T = v4d (four
// bonds in an AVX register, used where the CPU has AVX2). Every lane goes through
// the same IEEE operations in the same order (no fused multiply-adds: the build
// targets no FMA instruction set), so all widths give the bits of the scalar form.
typedef double v2d __attribute__((vector_size(16)));
typedef double v4d __attribute__((vector_size(32)));
typedef decltype(v2d{} < v2d{}) v2l;  // lane masks: the types of vector comparisons
typedef decltype(v4d{} < v4d{}) v4l;

// gather(f): the lanes f(0), f(1), ... of one value
template <class T> struct Lanes;
template <> struct Lanes<double> {
  enum { L = 1 };
  template <class F> static ALWAYS_INLINE double gather(const F &f) { return f(0); }
};
template <> struct Lanes<v2d> {
  enum { L = 2 };
  template <class F> static ALWAYS_INLINE v2d gather(const F &f) { return v2d{f(0), f(1)}; }
};
template <> struct Lanes<v4d> {
  enum { L = 4 };
  template <class F> static ALWAYS_INLINE v4d gather(const F &f) { return v4d{f(0), f(1), f(2), f(3)}; }
};

ALWAYS_INLINE double lane(double v, int) { return v; }
template <class T> ALWAYS_INLINE double lane(const T &v, int l) { return v[l]; }
ALWAYS_INLINE bool lane_true(bool m, int) { return m; }
template <class M> ALWAYS_INLINE bool lane_true(const M &m, int l) { return m[l] != 0; }
ALWAYS_INLINE bool all(bool m) { return m; }
#ifdef __SSE2__
ALWAYS_INLINE bool all(const v2l &m) { return _mm_movemask_pd((__m128d)m) == 3; }
ALWAYS_INLINE bool any(const v2l &m) { return _mm_movemask_pd((__m128d)m) != 0; }
ALWAYS_INLINE v2d vsqrt(const v2d &v) { return _mm_sqrt_pd(v); }
#else
ALWAYS_INLINE bool all(const v2l &m) { return (m[0] & m[1]) != 0; }
ALWAYS_INLINE bool any(const v2l &m) { return (m[0] | m[1]) != 0; }
ALWAYS_INLINE v2d vsqrt(const v2d &v) { return v2d{std::sqrt(v[0]), std::sqrt(v[1])}; }
#endif
ALWAYS_INLINE bool all(const v4l &m) { return (m[0] & m[1] & m[2] & m[3]) != 0; }
ALWAYS_INLINE bool any(bool m) { return m; }
ALWAYS_INLINE bool any(const v4l &m) { return (m[0] | m[1] | m[2] | m[3]) != 0; }
ALWAYS_INLINE bool mor(bool p, bool q) { return p || q; }
template <class M> ALWAYS_INLINE M mor(const M &p, const M &q) { return p | q; }
ALWAYS_INLINE double select(bool m, double p, double q) { return m ? p : q; }
template <class M, class T> ALWAYS_INLINE T select(const M &m, const T &p, const T &q) { return m ? p : q; }
ALWAYS_INLINE double vsqrt(double v) { return std::sqrt(v); }
ALWAYS_INLINE v4d vsqrt(const v4d &v)  // two correctly rounded halves: SSE2 intrinsics inline anywhere
{
  const v2d lo = vsqrt(v2d{v[0], v[1]}), hi = vsqrt(v2d{v[2], v[3]});
  return v4d{lo[0], lo[1], hi[0], hi[1]};
}
ALWAYS_INLINE double vabs(double v) { return std::fabs(v); }
ALWAYS_INLINE v2d vabs(const v2d &v) { return (v2d)((v2l)v & 0x7fffffffffffffffL); }
ALWAYS_INLINE v4d vabs(const v4d &v) { return (v4d)((v4l)v & 0x7fffffffffffffffL); }
ALWAYS_INLINE bool is_finite(double v) { return std::isfinite(v); }
template <class T> ALWAYS_INLINE auto is_finite(const T &v) -> decltype(v < v) { return v - v == 0.0; }

// A 3-vector held in registers: the bond kernel loads each per-atom or per-bond
// vector once and stores it once.
template <class T> struct V3 {
  T x, y, z;
};
typedef V3<double> Vec3;
template <class T> ALWAYS_INLINE V3<T> operator+(const V3<T> &a, const V3<T> &b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
template <class T> ALWAYS_INLINE V3<T> operator-(const V3<T> &a, const V3<T> &b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
template <class T, class S> ALWAYS_INLINE V3<T> operator*(const S &s, const V3<T> &a) { return {s * a.x, s * a.y, s * a.z}; }
template <class T> ALWAYS_INLINE T dot(const V3<T> &a, const V3<T> &b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
template <class T> ALWAYS_INLINE V3<T> cross(const V3<T> &a, const V3<T> &b)
{
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline Vec3 load(const double *p) { return {p[0], p[1], p[2]}; }
// the 3-vectors p(0), p(1), ... (one per lane) as one V3<T>
template <class T, class F> ALWAYS_INLINE V3<T> gather3(const F &p)
{
  return {Lanes<T>::gather([&](int l) { return p(l)[0]; }), Lanes<T>::gather([&](int l) { return p(l)[1]; }),
          Lanes<T>::gather([&](int l) { return p(l)[2]; })};
}
// Transposes rows r0..r3 of L lanes: out + l * stride receives (r0, r1, r2, r3) of
// lane l, four doubles at a 32-byte boundary.
ALWAYS_INLINE void transpose4(double r0, double r1, double r2, double r3, double *out, int)
{
  out[0] = r0;
  out[1] = r1;
  out[2] = r2;
  out[3] = r3;
}
ALWAYS_INLINE void transpose4(const v2d &r0, const v2d &r1, const v2d &r2, const v2d &r3, double *out, int stride)
{
  const v2l lo = {0, 2}, hi = {1, 3};
  const v2d c00 = __builtin_shuffle(r0, r1, lo), c01 = __builtin_shuffle(r2, r3, lo);
  const v2d c10 = __builtin_shuffle(r0, r1, hi), c11 = __builtin_shuffle(r2, r3, hi);
  std::memcpy(out, &c00, sizeof(v2d));
  std::memcpy(out + 2, &c01, sizeof(v2d));
  std::memcpy(out + stride, &c10, sizeof(v2d));
  std::memcpy(out + stride + 2, &c11, sizeof(v2d));
}
ALWAYS_INLINE void transpose4(const v4d &r0, const v4d &r1, const v4d &r2, const v4d &r3, double *out, int stride)
{
  const v4l even = {0, 4, 2, 6}, odd = {1, 5, 3, 7}, low = {0, 1, 4, 5}, high = {2, 3, 6, 7};
  const v4d t0 = __builtin_shuffle(r0, r1, even), t1 = __builtin_shuffle(r0, r1, odd);
  const v4d t2 = __builtin_shuffle(r2, r3, even), t3 = __builtin_shuffle(r2, r3, odd);
  const v4d c0 = __builtin_shuffle(t0, t2, low), c1 = __builtin_shuffle(t1, t3, low);
  const v4d c2 = __builtin_shuffle(t0, t2, high), c3 = __builtin_shuffle(t1, t3, high);
  std::memcpy(out, &c0, sizeof(v4d));
  std::memcpy(out + stride, &c1, sizeof(v4d));
  std::memcpy(out + 2 * stride, &c2, sizeof(v4d));
  std::memcpy(out + 3 * stride, &c3, sizeof(v4d));
}

// p[0..2] += v[0..2], or -= (the same as += -1.0 * v), x and y in one SSE2 operation
template <bool subtract> ALWAYS_INLINE void add3(double *p, const double *v)
{
  v2d pxy, vxy;
  std::memcpy(&pxy, p, sizeof(pxy));
  std::memcpy(&vxy, v, sizeof(vxy));
  pxy = subtract ? pxy - vxy : pxy + vxy;
  std::memcpy(p, &pxy, sizeof(pxy));
  p[2] = subtract ? p[2] - v[2] : p[2] + v[2];
}

// Carries a vector that should lie in the plane normal to n into the current
// bond frame: drop its component along n, keep its length, then turn it about n
// by the mean spin of the two spheres over the step (Potyondy & Cundall 2004).
// A lane whose vector has no part normal to n keeps the projected vector.
template <class T> ALWAYS_INLINE V3<T> rotate_into_plane(const V3<T> &v_old, const V3<T> &n, const T &spin_dt)
{
  const T vn = dot(v_old, n);
  const V3<T> v = v_old - vn * n;
  const T new2 = dot(v, v);
  const auto zero = new2 == 0.0;
  // rescale by sqrt(|v_old|^2 / |v_new|^2) = sqrt(1 + q); the series is exact to
  // round-off for the tiny q of one step
  const T q = vn * vn / select(zero, Lanes<T>::gather([](int) { return 1.0; }), new2);
  const auto small = q < 1e-4;
  T s = 1.0 + q * (0.5 - 0.125 * q);
  if (!all(mor(small, zero))) s = select(small, s, vsqrt(1.0 + q));
  const V3<T> turned = s * (v + spin_dt * cross(n, v));
  return {select(zero, v.x, turned.x), select(zero, v.y, turned.y), select(zero, v.z, turned.z)};
}

}

/* ---------------------------------------------------------------------- */

FixBondParallel::FixBondParallel(LAMMPS *lmp, int narg, char **arg) :
  Fix(lmp, narg, arg),
  youngs_modulus(-1.0), stiffness_ratio(-1.0), radius_factor(1.0),
  tensile_strength(-1.0), shear_strength(-1.0), damping(0.0), weibull_modulus(0.0), strength_seed(1),
  gap_tolerance(0.0),
  dt_safety(0.5), create_step(-1), max_bonds(16), bonds_created(false),
  max_rest_length(0.0), nbond(NULL), partner(NULL), rest(NULL), state(NULL), state_nmax(0),
  broken_tension(0.0), broken_shear(0.0), bonds_now_valid(false)
{
#if defined(__x86_64__) && !defined(FIX_BOND_PARALLEL_NO_AVX2)
  use_avx2 = __builtin_cpu_supports("avx2");
#else
  use_avx2 = false;
#endif
  if (!atom->radius_flag || !atom->rmass_flag || !atom->omega_flag || !atom->torque_flag)
    error->all(FLERR, "Fix bond/parallel needs atom_style granular (radius, rmass, omega, torque)");

  for (int iarg = 3; iarg < narg; iarg += 2) {
    if (iarg + 1 >= narg) {
      std::string msg = std::string("Fix bond/parallel: keyword '") + arg[iarg] + "' needs a value";
      error->all(FLERR, msg.c_str());
    }
    const char *key = arg[iarg];
    const char *val = arg[iarg + 1];
    if (!strcmp(key, "youngs_modulus")) youngs_modulus = force->numeric(FLERR, val);
    else if (!strcmp(key, "stiffness_ratio")) stiffness_ratio = force->numeric(FLERR, val);
    else if (!strcmp(key, "radius_factor")) radius_factor = force->numeric(FLERR, val);
    else if (!strcmp(key, "tensile_strength")) tensile_strength = force->numeric(FLERR, val);
    else if (!strcmp(key, "shear_strength")) shear_strength = force->numeric(FLERR, val);
    else if (!strcmp(key, "damping")) damping = force->numeric(FLERR, val);
    else if (!strcmp(key, "weibull_modulus")) weibull_modulus = force->numeric(FLERR, val);
    else if (!strcmp(key, "seed")) strength_seed = force->inumeric(FLERR, val);
    else if (!strcmp(key, "gap")) gap_tolerance = force->numeric(FLERR, val);
    else if (!strcmp(key, "dt_safety")) dt_safety = force->numeric(FLERR, val);
    else if (!strcmp(key, "create_at")) create_step = force->inumeric(FLERR, val);
    else if (!strcmp(key, "max_bonds")) max_bonds = force->inumeric(FLERR, val);
    else {
      std::string msg = std::string("Fix bond/parallel: unknown keyword '") + key +
        "'; valid: youngs_modulus stiffness_ratio radius_factor tensile_strength shear_strength "
        "damping weibull_modulus seed gap dt_safety create_at max_bonds";
      error->all(FLERR, msg.c_str());
    }
  }
  if (youngs_modulus <= 0.0) error->all(FLERR, "Fix bond/parallel: youngs_modulus must be given and > 0");
  if (stiffness_ratio <= 0.0) error->all(FLERR, "Fix bond/parallel: stiffness_ratio (k_n/k_s) must be given and > 0");
  if (tensile_strength <= 0.0) error->all(FLERR, "Fix bond/parallel: tensile_strength must be given and > 0");
  if (shear_strength <= 0.0) error->all(FLERR, "Fix bond/parallel: shear_strength must be given and > 0");
  if (radius_factor <= 0.0 || radius_factor > 1.0) error->all(FLERR, "Fix bond/parallel: radius_factor must be in (0, 1]");
  if (damping < 0.0 || damping > 1.0) error->all(FLERR, "Fix bond/parallel: damping must be in [0, 1]");
  if (weibull_modulus < 0.0 || (weibull_modulus > 0.0 && weibull_modulus < 1.0))
    error->all(FLERR, "Fix bond/parallel: weibull_modulus must be 0 (uniform strengths) or >= 1");
  if (strength_seed <= 0) error->all(FLERR, "Fix bond/parallel: seed must be a positive integer");
  if (gap_tolerance < 0.0) error->all(FLERR, "Fix bond/parallel: gap must be >= 0");
  if (dt_safety <= 0.0 || dt_safety > 1.0) error->all(FLERR, "Fix bond/parallel: dt_safety must be in (0, 1]");
  if (max_bonds < 1) error->all(FLERR, "Fix bond/parallel: max_bonds must be >= 1");
  shear_per_normal = 1.0 / stiffness_ratio;

  restart_global = 1;
  restart_peratom = 1;
  peratom_flag = 1;
  size_peratom_cols = 0;
  peratom_freq = 1;
  vector_flag = 1;
  size_vector = 5;
  global_freq = 1;
  extvector = 0;

  grow_arrays(atom->nmax);
  atom->add_callback(0);
  atom->add_callback(1);
  for (int i = 0; i < atom->nmax; ++i) nbond[i] = 0.0;
  vector_atom = nbond;
}

FixBondParallel::~FixBondParallel()
{
  atom->delete_callback(id, 0);
  atom->delete_callback(id, 1);
  memory->destroy(nbond);
  memory->destroy(partner);
  memory->destroy(rest);
  free(state);
}

int FixBondParallel::setmask()
{
  return PRE_EXCHANGE | PRE_NEIGHBOR | POST_FORCE;
}

void FixBondParallel::init()
{
  if (atom->map_style == 0)
    error->all(FLERR, "Fix bond/parallel needs 'atom_modify map array' (or hash) before the box is created");
}

double FixBondParallel::extend_cut_ghost()
{
  return max_rest_length;
}

/* ---------------------------------------------------------------------- */

void FixBondParallel::setup(int vflag)
{
  if (!bonds_created && (create_step < 0 || update->ntimestep >= create_step)) create_bonds();
  if (bonds_created) check_timestep();
  bonds_now_valid = false;
  apply_bonds(0.0);  // loads at the current state; the history advances only in steps
}

// Atoms migrate right after pre_exchange (and the map is cleared meanwhile): every
// copy of the history that travels, or stays behind, must be current.
void FixBondParallel::setup_pre_exchange()
{
  update_twins();
}

void FixBondParallel::pre_exchange()
{
  update_twins();
}

// Atoms have been exchanged, sorted and their ghosts rebuilt: indices changed.
void FixBondParallel::pre_neighbor()
{
  bonds_now_valid = false;
}

// Between runs other commands may move atoms or read the history.
void FixBondParallel::post_run()
{
  update_twins();
}

// Copies the history of each bond whose atoms are both local from its lower-tag atom,
// the copy the kernel updates, to its higher-tag atom.
void FixBondParallel::update_twins()
{
  int *tag = atom->tag;
  const int nlocal = atom->nlocal;
  for (int i = 0; i < nlocal; ++i)
    for (int k = 0; k < static_cast<int>(nbond[i]); ++k)
      if (partner[i][k] < tag[i]) std::memcpy(history(i, k), current_history(i, k), NSTATE * sizeof(double));
}

// The up-to-date history of slot k of local atom i: the lower-tag atom's copy when
// both atoms are local (found through the atom map; while it is cleared during
// exchange, pre_exchange has already made both copies current).
const double *FixBondParallel::current_history(int i, int k) const
{
  const int tag_j = partner[i][k];
  if (tag_j > atom->tag[i]) return history(i, k);
  const int j = atom->map(tag_j);
  if (j < 0 || j >= atom->nlocal) return history(i, k);
  const int kj = find_slot(j, atom->tag[i]);
  return kj >= 0 ? history(j, kj) : history(i, k);
}

// Bonds every pair of atoms in the group whose surfaces are at most `gap` apart.
// Local and ghost atoms are binned on a uniform grid; each rank bonds its own
// atoms, so a pair spanning two ranks is bonded by both with the same rest length.
void FixBondParallel::create_bonds()
{
  double **x = atom->x;
  double *radius = atom->radius;
  int *tag = atom->tag;
  int *mask = atom->mask;
  const int nlocal = atom->nlocal;
  const int nall = nlocal + atom->nghost;

  double rmax = 0.0;
  for (int i = 0; i < nall; ++i) rmax = std::max(rmax, radius[i]);
  double rmax_all;
  MPI_Allreduce(&rmax, &rmax_all, 1, MPI_DOUBLE, MPI_MAX, world);
  const double cell = 2.0 * rmax_all + gap_tolerance;
  if (cell <= 0.0) error->all(FLERR, "Fix bond/parallel: atoms have zero radius");

  double lo[3] = {x[0][0], x[0][1], x[0][2]};
  for (int i = 0; i < nall; ++i)
    for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], x[i][k]);

  typedef long long Key;
  auto cell_of = [&](const double *p, int k) { return static_cast<long long>(std::floor((p[k] - lo[k]) / cell)); };
  auto key_of = [](long long cx, long long cy, long long cz) -> Key {
    return (cx & 0x1FFFFF) | ((cy & 0x1FFFFF) << 21) | ((cz & 0x1FFFFF) << 42);
  };
  std::unordered_map<Key, std::vector<int> > bins;
  for (int i = 0; i < nall; ++i)
    if (mask[i] & groupbit) bins[key_of(cell_of(x[i], 0), cell_of(x[i], 1), cell_of(x[i], 2))].push_back(i);

  for (int i = 0; i < nlocal; ++i) nbond[i] = 0.0;
  double rest_max = 0.0;
  int overflow_tag = 0;
  for (int i = 0; i < nlocal; ++i) {
    if (!(mask[i] & groupbit)) continue;
    const long long cx = cell_of(x[i], 0), cy = cell_of(x[i], 1), cz = cell_of(x[i], 2);
    for (long long dx = -1; dx <= 1; ++dx)
      for (long long dy = -1; dy <= 1; ++dy)
        for (long long dz = -1; dz <= 1; ++dz) {
          auto it = bins.find(key_of(cx + dx, cy + dy, cz + dz));
          if (it == bins.end()) continue;
          for (int j : it->second) {
            if (tag[j] == tag[i] || find_slot(i, tag[j]) >= 0) continue;
            const int a = tag[i] < tag[j] ? i : j, b = tag[i] < tag[j] ? j : i;
            const Vec3 d = load(x[b]) - load(x[a]);
            const double r = std::sqrt(dot(d, d));
            if (r > radius[i] + radius[j] + gap_tolerance) continue;
            const int k = static_cast<int>(nbond[i]);
            if (k == max_bonds) { overflow_tag = tag[i]; continue; }
            partner[i][k] = tag[j];
            rest[i][k * NREST + L0] = r;
            rest[i][k * NREST + KN] = youngs_modulus / r;
            rest[i][k * NREST + SF] = strength_factor(tag[a], tag[b]);
            double *h = history(i, k);
            for (int m = 0; m < NSTATE; ++m) h[m] = 0.0;
            nbond[i] = k + 1;
            rest_max = std::max(rest_max, r);
          }
        }
  }
  int overflow_all;
  MPI_Allreduce(&overflow_tag, &overflow_all, 1, MPI_INT, MPI_MAX, world);
  if (overflow_all) {
    char msg[256];
    snprintf(msg, sizeof(msg), "Fix bond/parallel: atom %d has more than max_bonds = %d neighbours within the gap; "
             "raise max_bonds or reduce gap", overflow_all, max_bonds);
    error->all(FLERR, msg);
  }
  MPI_Allreduce(&rest_max, &max_rest_length, 1, MPI_DOUBLE, MPI_MAX, world);
  bonds_created = true;
  bonds_now_valid = false;

  // bond count, and the strength factors' sum, sum of squares and minimum, each bond
  // once (from its lower-tag atom)
  double sums[3] = {0.0, 0.0, 0.0}, sums_all[3], low = 1.0, low_all;
  for (int i = 0; i < nlocal; ++i) {
    sums[0] += nbond[i];
    for (int k = 0; k < static_cast<int>(nbond[i]); ++k) {
      if (partner[i][k] < tag[i]) continue;
      const double w = rest[i][k * NREST + SF];
      sums[1] += w;
      sums[2] += w * w;
      low = std::min(low, w);
    }
  }
  MPI_Allreduce(sums, sums_all, 3, MPI_DOUBLE, MPI_SUM, world);
  MPI_Allreduce(&low, &low_all, 1, MPI_DOUBLE, MPI_MIN, world);
  if (comm->me == 0) {
    const double n = 0.5 * sums_all[0];
    char msg[512];
    snprintf(msg, sizeof(msg), "Fix bond/parallel: created %.0f bonds (%.3f per atom) at step " BIGINT_FORMAT,
             n, atom->natoms > 0 ? sums_all[0] / atom->natoms : 0.0, update->ntimestep);
    error->message(FLERR, msg);
    if (weibull_modulus > 0.0 && n > 0.0) {
      const double mean = sums_all[1] / n, var = std::max(0.0, sums_all[2] / n - mean * mean);
      snprintf(msg, sizeof(msg), "Fix bond/parallel: strength factors (Weibull modulus %g, seed %d): mean %.4f, "
               "coefficient of variation %.4f, minimum %.4f", weibull_modulus, strength_seed, mean,
               std::sqrt(var) / mean, low_all);
      error->message(FLERR, msg);
    }
  }
}

// Strength factor of the bond between the atoms tagged tag_a < tag_b: 1, or with
// weibull_modulus m a Weibull variate of mean 1, w = (-ln(1 - u))^(1/m) / Gamma(1 + 1/m),
// u uniform in (0, 1) from a hash (splitmix64) of the seed and the two tags, so that it
// does not depend on the ranks, the order of creation or a restart.
double FixBondParallel::strength_factor(int tag_a, int tag_b) const
{
  if (weibull_modulus == 0.0) return 1.0;
  const uint64_t z = splitmix64(splitmix64(splitmix64(strength_seed) ^ tag_a) ^ tag_b);
  const double u = (static_cast<double>(z >> 11) + 0.5) * (1.0 / 9007199254740992.0);  // (0, 1)
  return std::pow(-std::log1p(-u), 1.0 / weibull_modulus) / std::tgamma(1.0 + 1.0 / weibull_modulus);
}

// Explicit integration of a particle on its bonds is stable for dt < 2/omega;
// omega^2 <= max(sum k_trans / m, sum k_rot / I_p) with the sums over the
// particle's bonds. dt_bond = 1/omega leaves a factor ~1.4 for the coupling of
// neighbours (Gershgorin bound on the lattice stiffness).
void FixBondParallel::check_timestep()
{
  double *radius = atom->radius;
  double *rmass = atom->rmass;
  const int nlocal = atom->nlocal;
  double omega2_max = 0.0;
  for (int i = 0; i < nlocal; ++i) {
    double k_trans = 0.0, k_rot = 0.0;
    for (int k = 0; k < static_cast<int>(nbond[i]); ++k) {
      const int j = atom->map(partner[i][k]);
      const double rj = j >= 0 ? radius[j] : radius[i];
      const double L = rest[i][k * NREST + L0];
      const double R = radius_factor * std::min(radius[i], rj);
      const double A = PI * R * R, I = 0.25 * PI * R * R * R * R, J = 2.0 * I;
      const double kn = youngs_modulus / L, ks = kn / stiffness_ratio;
      const double lever = 0.5 * L;
      k_trans += std::max(kn, ks) * A;
      k_rot += std::max(kn * I, ks * J) + ks * A * lever * lever;
    }
    if (k_trans == 0.0) continue;
    const double I_p = 0.4 * rmass[i] * radius[i] * radius[i];
    omega2_max = std::max(omega2_max, std::max(k_trans / rmass[i], k_rot / I_p));
  }
  double omega2_all;
  MPI_Allreduce(&omega2_max, &omega2_all, 1, MPI_DOUBLE, MPI_MAX, world);
  if (omega2_all == 0.0) return;
  const double dt_bond = 1.0 / std::sqrt(omega2_all);
  char msg[320];
  if (update->dt > dt_bond) {
    snprintf(msg, sizeof(msg), "Fix bond/parallel: time step %g s exceeds the bond stability limit %g s "
             "(sqrt(m / sum k) over the stiffest particle); use timestep <= %g", update->dt, dt_bond,
             dt_safety * dt_bond);
    error->all(FLERR, msg);
  }
  if (comm->me != 0) return;
  if (update->dt > dt_safety * dt_bond) {
    snprintf(msg, sizeof(msg), "Fix bond/parallel: time step %g s is above %g x the bond stability limit %g s",
             update->dt, dt_safety, dt_bond);
    error->warning(FLERR, msg);
  } else {
    snprintf(msg, sizeof(msg), "Fix bond/parallel: time step %g s = %.3f x the bond stability limit %g s",
             update->dt, update->dt / dt_bond, dt_bond);
    error->message(FLERR, msg);
  }
}

/* ---------------------------------------------------------------------- */

void FixBondParallel::post_force(int)
{
  if (!bonds_created) {
    if (create_step < 0 || update->ntimestep < create_step) return;
    create_bonds();
    check_timestep();
  }
  apply_bonds(update->dt);
}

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
  if (p == bonds_now.size()) return;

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
    } while (p == CHUNK);
    if (p == chunk.size()) return;
    broken = &chunk[p];
  }
}

// Appends to out, in the order of the sequential loop (local atoms i, their slots k),
// the bonds this rank evaluates, starting at slot k of atom i, until out holds max;
// leaves (i, k) at the next slot to visit. A bond whose atoms are both local is taken
// from its lower-tag atom only.
void FixBondParallel::collect_bonds(int &i, int &k, std::vector<BondRef> &out, std::size_t max)
{
  int *tag = atom->tag;
  const int nlocal = atom->nlocal;
  const bool periodic = domain->xperiodic || domain->yperiodic || domain->zperiodic;

  for (; i < nlocal; ++i, k = 0) {
    for (; k < static_cast<int>(nbond[i]); ++k) {
      if (out.size() >= max) return;
      const int tag_j = partner[i][k];
      int j = atom->map(tag_j);
      if (j < 0) {
        char msg[256];
        snprintf(msg, sizeof(msg), "Fix bond/parallel: bond partner %d of atom %d is not on this rank "
                 "(ghost cutoff too short, or the atom was lost)", tag_j, tag[i]);
        error->one(FLERR, msg);
      }
      if (periodic) j = domain->closest_image(i, j);
      const bool both_local = j < nlocal;
      if (both_local && tag_j < tag[i]) continue;  // evaluated from the lower tag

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

// Removes a broken bond from both atoms that hold a copy on this rank and counts it
// (once per bond: on the rank of its lower-tag atom).
void FixBondParallel::break_bond(const BondRef &e, int mode)
{
  int i, k;
  slot_of(e.h, i, k);
  if (i == e.a) (mode == 1 ? broken_tension : broken_shear) += 1.0;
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
  double radius_factor, shear_per_normal, tensile_strength, shear_strength, damping, dt;
};

// The bond kernel for the L lanes of T (bonds e[0..L)): advances the history of each
// bond by dt, both copies when both atoms are local, and adds the loads to whichever
// of a and b is local, bond by bond. Returns L, or the lane of the first bond that
// breaks (mode 1 on tensile rupture, 2 on shear rupture); the bonds after it are
// left untouched.
template <class T, bool DAMPED, bool SPREAD>
ALWAYS_INLINE int FixBondParallel::evaluate_lanes(const BondRef *e, const Context &c, int &mode)
{
  // The terms are formed in an order that keeps few of them alive at a time; each
  // is the expression of the one-bond form.
  const int L = Lanes<T>::L;
  const double dt = c.dt;
  // lane l of a value is that of bond e[l]
  auto of_a = [&](const double *p) { return gather3<T>([&](int l) { return p + 3 * e[l].a; }); };
  auto of_b = [&](const double *p) { return gather3<T>([&](int l) { return p + 3 * e[l].b; }); };
  const T ra = Lanes<T>::gather([&](int l) { return c.radius[e[l].a]; });
  const T rb = Lanes<T>::gather([&](int l) { return c.radius[e[l].b]; });

  const V3<T> d = of_b(c.x) - of_a(c.x);
  const T r = vsqrt(dot(d, d));
  const V3<T> n = (1.0 / r) * d;

  const T R = c.radius_factor * select(rb < ra, rb, ra);  // std::min(ra, rb)
  const T A = PI * R * R, I = 0.25 * A * R * R, J = 2.0 * I;
  const T kn = Lanes<T>::gather([&](int l) { return e[l].kn; }), ks = kn * c.shear_per_normal;
  // lever arms from the centres to the bond's mid plane
  const T la = ra + 0.5 * (r - ra - rb), lb = r - la;

  const V3<T> wa = of_a(c.omega), wb = of_b(c.omega);
  const T spin_dt = 0.5 * (dot(wa, n) + dot(wb, n)) * dt;
  const V3<T> w_rel = wb - wa;
  const T w_n = dot(w_rel, n);
  const V3<T> w_s = w_rel - w_n * n;
  const V3<T> wb_x_n = cross(wb, n), wa_x_n = cross(wa, n);

  // moments (Eqs. 15, 16) and the history record's second half
  alignas(32) double rec[L][NSTATE];
  const V3<T> Mb = rotate_into_plane(gather3<T>([&](int l) { return e[l].h + H_MB; }), n, spin_dt) -
                   (kn * I * dt) * w_s;
  const T Mt = Lanes<T>::gather([&](int l) { return e[l].h[H_MT]; }) - ks * J * w_n * dt;
  const T Mb2 = dot(Mb, Mb);
  V3<T> moment_b = Mt * n + Mb;  // bond moment on b; a gets the opposite
  transpose4(Mt, Mb.x, Mb.y, Mb.z, rec[0] + H_MT, NSTATE);

  // velocity of b's surface point relative to a's, at the mid plane
  const V3<T> vc = (of_b(c.v) - lb * wb_x_n) - (of_a(c.v) + la * wa_x_n);
  const T vn = dot(vc, n);
  const V3<T> vt = vc - vn * n;

  // forces (Eqs. 12, 13, elastic parts; F_n > 0 in tension) and the record's first half
  const V3<T> Fs = rotate_into_plane(gather3<T>([&](int l) { return e[l].h + H_FS; }), n, spin_dt) -
                   (ks * A * dt) * vt;
  const T Fn = kn * A * (r - Lanes<T>::gather([&](int l) { return e[l].rest_length; }));
  const T Fs2 = dot(Fs, Fs);
  V3<T> f_b = Fs - Fn * n;  // force on b; a gets -f_b
  transpose4(Fn, Fs.x, Fs.y, Fs.z, rec[0] + H_FN, NSTATE);

  // Rupture, sigma = F_n/A + |M_b| R/I > w sigma_t or tau = |F_s|/A + |M_t| R/J > w tau_s
  // (w: the bond's strength factor),
  // multiplied through by A R (I = A R^2/4, J = A R^2/2) to need no root or division:
  // 4 |M_b| > (w sigma_t A - F_n) R  or  |F_s| R > w tau_s A R - 2 |M_t|.
  const auto finite = is_finite(Fn + Fs2 + Mb2 + Mt);
  const T strength = Lanes<T>::gather([&](int l) { return SPREAD ? e[l].strength : 1.0; });
  const T tension_margin = (c.tensile_strength * strength * A - Fn) * R;
  const T shear_margin = c.shear_strength * strength * A * R - 2.0 * vabs(Mt);
  const auto broken = mor(mor(tension_margin < 0.0, 16.0 * Mb2 > tension_margin * tension_margin),
                          mor(shear_margin < 0.0, Fs2 * R * R > shear_margin * shear_margin));

  if (DAMPED) {
    const double damping = c.damping;
    const T ma = Lanes<T>::gather([&](int l) { return c.rmass[e[l].a]; });
    const T mb = Lanes<T>::gather([&](int l) { return c.rmass[e[l].b]; });
    const T m_eff = ma * mb / (ma + mb);
    const T Ia = 0.4 * ma * ra * ra, Ib = 0.4 * mb * rb * rb, I_eff = Ia * Ib / (Ia + Ib);
    const T cn = 2.0 * damping * vsqrt(m_eff * kn * A), cs = 2.0 * damping * vsqrt(m_eff * ks * A);
    const T cb = 2.0 * damping * vsqrt(I_eff * kn * I), ct = 2.0 * damping * vsqrt(I_eff * ks * J);
    f_b = f_b - (cn * vn) * n - cs * vt;
    moment_b = moment_b - cb * w_s - (ct * w_n) * n;
  }
  // torque of f_b about b's centre (arm -lb n) and of -f_b about a's centre (arm la n)
  const V3<T> n_x_f = cross(n, f_b);
  const V3<T> torque_a = -1.0 * moment_b - la * n_x_f, torque_b = moment_b - lb * n_x_f;

  // A lane that breaks or is not finite ends the group: the bonds before it are
  // applied, those after it are left for the caller.
  int nok = L;
  if (!all(finite) || any(broken)) {
    for (nok = 0; nok < L; ++nok) {
      const BondRef &b = e[nok];
      if (!lane_true(finite, nok)) {
        char msg[256];
        snprintf(msg, sizeof(msg), "Fix bond/parallel: bond %d-%d has a non-finite load at step " BIGINT_FORMAT
                 " (time step too large?)", atom->tag[b.a], atom->tag[b.b], update->ntimestep);
        error->one(FLERR, msg);
      }
      if (lane_true(broken, nok)) {
        const double R_l = lane(R, nok), A_l = lane(A, nok), I_l = lane(I, nok), J_l = lane(J, nok);
        const double sigma = lane(Fn, nok) / A_l + std::sqrt(lane(Mb2, nok)) * R_l / I_l;
        const double tau = std::sqrt(lane(Fs2, nok)) / A_l + std::fabs(lane(Mt, nok)) * R_l / J_l;
        mode = sigma / tensile_strength >= tau / shear_strength ? 1 : 2;
        break;
      }
    }
  }

  // The results bond by bond: the lanes are transposed into rows, the history record
  // (above, in its memory order) and the force on b and the two torques, as (x, y, z, -).
  enum { FB = 0, TA = 1, TB = 2 };
  alignas(32) double load[L][3][4];
  transpose4(f_b.x, f_b.y, f_b.z, f_b.z, load[0][FB], 12);
  transpose4(torque_a.x, torque_a.y, torque_a.z, torque_a.z, load[0][TA], 12);
  transpose4(torque_b.x, torque_b.y, torque_b.z, torque_b.z, load[0][TB], 12);

  const int nlocal = c.nlocal;
  double *f = c.f, *torque = c.torque;
  for (int l = 0; l < nok; ++l) {
    const std::ptrdiff_t a = e[l].a, b = e[l].b;
    std::memcpy(e[l].h, rec[l], sizeof(rec[l]));
    if (a < nlocal) {
      add3<true>(f + 3 * a, load[l][FB]);  // -f_b
      add3<false>(torque + 3 * a, load[l][TA]);
    }
    if (b < nlocal) {
      add3<false>(f + 3 * b, load[l][FB]);
      add3<false>(torque + 3 * b, load[l][TB]);
    }
  }
  return nok;
}

// Evaluates bonds e[0..n) in order, L = lanes of T at a time; returns the index of
// the first bond that breaks (its loads not applied; mode 1: tension, 2: shear), or n.
template <class T, bool DAMPED, bool SPREAD>
ALWAYS_INLINE std::size_t FixBondParallel::evaluate_run(const BondRef *e, std::size_t n, double dt, int &mode)
{
  const Context c = {atom->x[0], atom->v[0], atom->omega[0], atom->radius, atom->rmass, atom->f[0], atom->torque[0],
                     atom->nlocal, radius_factor, shear_per_normal, tensile_strength, shear_strength, damping, dt};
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

// The kernel compiled for this fix's options: bond damping, spread of strengths.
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

// Elastic energy stored in the bonds this rank counts (those whose lower-tag atom is local).
double FixBondParallel::bond_energy() const
{
  double *radius = atom->radius;
  int *tag = atom->tag;
  double energy = 0.0;
  for (int i = 0; i < atom->nlocal; ++i)
    for (int k = 0; k < static_cast<int>(nbond[i]); ++k) {
      if (partner[i][k] < tag[i]) continue;
      const int j = atom->map(partner[i][k]);
      const double R = radius_factor * std::min(radius[i], j >= 0 ? radius[j] : radius[i]);
      const double A = PI * R * R, I = 0.25 * A * R * R, J = 2.0 * I;
      const double *h = history(i, k);
      const double kn = rest[i][k * NREST + KN], ks = kn * shear_per_normal;
      const Vec3 Fs = load(&h[H_FS]), Mb = load(&h[H_MB]);
      energy += 0.5 * (h[H_FN] * h[H_FN] / (kn * A) + dot(Fs, Fs) / (ks * A) + h[H_MT] * h[H_MT] / (ks * J) +
                       dot(Mb, Mb) / (kn * I));
    }
  return energy;
}

int FixBondParallel::find_slot(int i, int tag_partner) const
{
  for (int k = 0; k < static_cast<int>(nbond[i]); ++k)
    if (partner[i][k] == tag_partner) return k;
  return -1;
}

void FixBondParallel::remove_bond(int i, int k)
{
  const int last = static_cast<int>(nbond[i]) - 1;
  if (k != last) {
    partner[i][k] = partner[i][last];
    std::memcpy(&rest[i][k * NREST], &rest[i][last * NREST], NREST * sizeof(double));
    std::memcpy(history(i, k), history(i, last), NSTATE * sizeof(double));
  }
  nbond[i] = last;
}

/* ---------------------------------------------------------------------- */

double FixBondParallel::compute_vector(int n)
{
  if (n == 0) {
    double local = 0.0, all = 0.0;
    for (int i = 0; i < atom->nlocal; ++i) local += nbond[i];
    MPI_Allreduce(&local, &all, 1, MPI_DOUBLE, MPI_SUM, world);
    return 0.5 * all;
  }
  const double local = n == 1 ? broken_tension + broken_shear : n == 2 ? broken_tension
                     : n == 3 ? broken_shear : bond_energy();
  double all;
  MPI_Allreduce(&local, &all, 1, MPI_DOUBLE, MPI_SUM, world);
  return all;
}

double FixBondParallel::memory_usage()
{
  return atom->nmax * (sizeof(double) + max_bonds * (sizeof(int) + NHIST * sizeof(double))) +
         (bonds_now.capacity() + chunk.capacity()) * sizeof(BondRef);
}

/* ---- per-atom storage: grow, copy, migrate, restart ------------------- */

void FixBondParallel::grow_arrays(int nmax)
{
  memory->grow(nbond, nmax, "bond/parallel:nbond");
  memory->grow(partner, nmax, max_bonds, "bond/parallel:partner");
  memory->grow(rest, nmax, max_bonds * NREST, "bond/parallel:rest");
  if (nmax > state_nmax) {
    // each record is one cache line: 8 doubles at a 64-byte boundary
    const std::size_t row = static_cast<std::size_t>(max_bonds) * NSTATE * sizeof(double);
    void *grown = NULL;
    if (posix_memalign(&grown, 64, nmax * row) != 0) error->one(FLERR, "Fix bond/parallel: out of memory");
    if (state) std::memcpy(grown, state, state_nmax * row);
    free(state);
    state = static_cast<double *>(grown);
    state_nmax = nmax;
  }
  vector_atom = nbond;
  bonds_now_valid = false;
}

void FixBondParallel::copy_arrays(int i, int j, int)
{
  const int n = static_cast<int>(nbond[i]);
  nbond[j] = n;
  for (int k = 0; k < n; ++k) partner[j][k] = partner[i][k];
  std::memcpy(rest[j], rest[i], n * NREST * sizeof(double));
  std::memcpy(history(j, 0), history(i, 0), n * NSTATE * sizeof(double));
  bonds_now_valid = false;
}

// Layout shared by exchange and restart: nbond, then per bond the partner tag and the
// NHIST values L0, KN, SF, FN, FS, MT, MB.
int FixBondParallel::pack_atom(int i, double *buf) const
{
  const int n = static_cast<int>(nbond[i]);
  int m = 0;
  buf[m++] = n;
  for (int k = 0; k < n; ++k) {
    buf[m++] = partner[i][k];
    for (int q = 0; q < NREST; ++q) buf[m++] = rest[i][k * NREST + q];
    const double *h = current_history(i, k);
    for (int q = 0; q < NSTATE; ++q) buf[m++] = h[q];
  }
  return m;
}

int FixBondParallel::unpack_atom(int i, const double *buf)
{
  int m = 0;
  const int n = static_cast<int>(buf[m++]);
  if (n > max_bonds) error->one(FLERR, "Fix bond/parallel: restart data holds more bonds per atom than max_bonds");
  nbond[i] = n;
  for (int k = 0; k < n; ++k) {
    partner[i][k] = static_cast<int>(buf[m++]);
    for (int q = 0; q < NREST; ++q) rest[i][k * NREST + q] = buf[m++];
    double *h = history(i, k);
    for (int q = 0; q < NSTATE; ++q) h[q] = buf[m++];
  }
  return m;
}

int FixBondParallel::pack_exchange(int i, double *buf)
{
  return pack_atom(i, buf);
}

int FixBondParallel::unpack_exchange(int nlocal, double *buf)
{
  bonds_now_valid = false;
  return unpack_atom(nlocal, buf);
}

int FixBondParallel::pack_restart(int i, double *buf)
{
  const int m = pack_atom(i, buf + 1);
  buf[0] = m + 1;
  return m + 1;
}

void FixBondParallel::unpack_restart(int nlocal, int nth)
{
  double **extra = atom->extra;
  int m = 0;
  for (int i = 0; i < nth; ++i) m += static_cast<int>(extra[nlocal][m]);
  unpack_atom(nlocal, &extra[nlocal][m + 1]);
  bonds_now_valid = false;
}

int FixBondParallel::size_restart(int nlocal)
{
  return 2 + static_cast<int>(nbond[nlocal]) * (1 + NHIST);
}

int FixBondParallel::maxsize_restart()
{
  return 2 + max_bonds * (1 + NHIST);
}

void FixBondParallel::write_restart(FILE *fp)
{
  double local[2] = {broken_tension, broken_shear}, all[2];
  MPI_Allreduce(local, all, 2, MPI_DOUBLE, MPI_SUM, world);
  if (comm->me == 0) {
    // state[0]: 0 before the bonds form, else the length of the per-bond record
    const double state[4] = {bonds_created ? double(NHIST) : 0.0, max_rest_length, all[0], all[1]};
    int size = sizeof(state);
    fwrite(&size, sizeof(int), 1, fp);
    fwrite(state, sizeof(state), 1, fp);
  }
}

void FixBondParallel::restart(char *buf)
{
  const double *state = reinterpret_cast<const double *>(buf);
  if (state[0] > 0.5 && state[0] != NHIST) {
    char msg[256];
    snprintf(msg, sizeof(msg), "Fix bond/parallel: the restart file holds %g values per bond, this version %d "
             "(written before the strength factor was added?); start again from the data file", state[0], int(NHIST));
    error->all(FLERR, msg);
  }
  bonds_created = state[0] > 0.5;
  max_rest_length = state[1];
  broken_tension = comm->me == 0 ? state[2] : 0.0;  // totals live on rank 0
  broken_shear = comm->me == 0 ? state[3] : 0.0;
}
