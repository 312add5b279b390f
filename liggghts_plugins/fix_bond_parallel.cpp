/* fix bond/parallel: Potyondy & Cundall (2004) parallel bonds, incremental form
   as in Ni et al. (2020) Eqs. 11-16. Documentation: doc/fix_bond_parallel.txt

   Each atom stores its own copy of every bond it takes part in (partner tag and
   history), so bonds migrate and restart with atoms. A bond is always evaluated
   with its atoms ordered by tag (a: lower, b: higher), so the two owners of a
   bond that spans two subdomains update identical copies and reach the same
   rupture decision bit for bit. A bond whose atoms are both local is evaluated
   once and both copies are written. */

#include "fix_bond_parallel.h"

#include <cmath>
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

// A 3-vector held in registers: the bond kernel loads each per-atom or per-bond
// vector once and stores it once.
struct Vec3 {
  double x, y, z;
};
inline Vec3 operator+(const Vec3 &a, const Vec3 &b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline Vec3 operator-(const Vec3 &a, const Vec3 &b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline Vec3 operator*(double s, const Vec3 &a) { return {s * a.x, s * a.y, s * a.z}; }
inline double dot(const Vec3 &a, const Vec3 &b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline Vec3 cross(const Vec3 &a, const Vec3 &b)
{
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline Vec3 load(const double *p) { return {p[0], p[1], p[2]}; }
inline void store(const Vec3 &v, double *p) { p[0] = v.x; p[1] = v.y; p[2] = v.z; }
inline void add_to(const Vec3 &v, double *p) { p[0] += v.x; p[1] += v.y; p[2] += v.z; }

// Carries a vector that should lie in the plane normal to n into the current
// bond frame: drop its component along n, keep its length, then turn it about n
// by the mean spin of the two spheres over the step (Potyondy & Cundall 2004).
inline Vec3 rotate_into_plane(Vec3 v, const Vec3 &n, double spin_dt)
{
  const double vn = dot(v, n);
  v = v - vn * n;
  const double new2 = dot(v, v);
  if (new2 == 0.0) return v;
  // rescale by sqrt(|v_old|^2 / |v_new|^2) = sqrt(1 + q); the series is exact to
  // round-off for the tiny q of one step
  const double q = vn * vn / new2;
  const double s = q < 1e-4 ? 1.0 + q * (0.5 - 0.125 * q) : std::sqrt(1.0 + q);
  return s * (v + spin_dt * cross(n, v));
}

}

/* ---------------------------------------------------------------------- */

FixBondParallel::FixBondParallel(LAMMPS *lmp, int narg, char **arg) :
  Fix(lmp, narg, arg),
  youngs_modulus(-1.0), stiffness_ratio(-1.0), radius_factor(1.0),
  tensile_strength(-1.0), shear_strength(-1.0), damping(0.0), gap_tolerance(0.0),
  dt_safety(0.5), create_step(-1), max_bonds(16), bonds_created(false),
  max_rest_length(0.0), nbond(NULL), partner(NULL), history(NULL),
  broken_tension(0.0), broken_shear(0.0)
{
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
    else if (!strcmp(key, "gap")) gap_tolerance = force->numeric(FLERR, val);
    else if (!strcmp(key, "dt_safety")) dt_safety = force->numeric(FLERR, val);
    else if (!strcmp(key, "create_at")) create_step = force->inumeric(FLERR, val);
    else if (!strcmp(key, "max_bonds")) max_bonds = force->inumeric(FLERR, val);
    else {
      std::string msg = std::string("Fix bond/parallel: unknown keyword '") + key +
        "'; valid: youngs_modulus stiffness_ratio radius_factor tensile_strength shear_strength "
        "damping gap dt_safety create_at max_bonds";
      error->all(FLERR, msg.c_str());
    }
  }
  if (youngs_modulus <= 0.0) error->all(FLERR, "Fix bond/parallel: youngs_modulus must be given and > 0");
  if (stiffness_ratio <= 0.0) error->all(FLERR, "Fix bond/parallel: stiffness_ratio (k_n/k_s) must be given and > 0");
  if (tensile_strength <= 0.0) error->all(FLERR, "Fix bond/parallel: tensile_strength must be given and > 0");
  if (shear_strength <= 0.0) error->all(FLERR, "Fix bond/parallel: shear_strength must be given and > 0");
  if (radius_factor <= 0.0 || radius_factor > 1.0) error->all(FLERR, "Fix bond/parallel: radius_factor must be in (0, 1]");
  if (damping < 0.0 || damping > 1.0) error->all(FLERR, "Fix bond/parallel: damping must be in [0, 1]");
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
  memory->destroy(history);
}

int FixBondParallel::setmask()
{
  return POST_FORCE;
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
  apply_bonds(0.0);  // loads at the current state; the history advances only in steps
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
            double *h = &history[i][k * NHIST];
            for (int m = 0; m < NHIST; ++m) h[m] = 0.0;
            h[L0] = r;
            h[KN] = youngs_modulus / r;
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

  double count = 0.0;
  for (int i = 0; i < nlocal; ++i) count += nbond[i];
  double count_all;
  MPI_Allreduce(&count, &count_all, 1, MPI_DOUBLE, MPI_SUM, world);
  if (comm->me == 0) {
    char msg[256];
    snprintf(msg, sizeof(msg), "Fix bond/parallel: created %.0f bonds (%.3f per atom) at step " BIGINT_FORMAT,
             0.5 * count_all, atom->natoms > 0 ? count_all / atom->natoms : 0.0, update->ntimestep);
    error->message(FLERR, msg);
  }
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
      const double L = history[i][k * NHIST + L0];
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
  if (update->dt > dt_safety * dt_bond && comm->me == 0) {
    snprintf(msg, sizeof(msg), "Fix bond/parallel: time step %g s is above %g x the bond stability limit %g s",
             update->dt, dt_safety, dt_bond);
    error->warning(FLERR, msg);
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
  int *tag = atom->tag;
  const int nlocal = atom->nlocal;
  const bool periodic = domain->xperiodic || domain->yperiodic || domain->zperiodic;

  for (int i = 0; i < nlocal; ++i) {
    for (int k = 0; k < static_cast<int>(nbond[i]); ++k) {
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

      const bool i_is_a = tag[i] < tag_j;
      const int a = i_is_a ? i : j, b = i_is_a ? j : i;
      const int kj = both_local ? find_slot(j, tag[i]) : -1;
      const int broken = evaluate(a, b, dt, &history[i][k * NHIST], kj >= 0 ? &history[j][kj * NHIST] : NULL);

      if (broken) {
        if (i_is_a) (broken == 1 ? broken_tension : broken_shear) += 1.0;
        if (kj >= 0) remove_bond(j, kj);
        remove_bond(i, k);
        --k;
        continue;
      }
    }
  }
}

// Advances the history h of bond (a, b) by dt, and its twin (the partner's copy)
// when both atoms are local, and adds the loads to whichever of a and b is local.
// Returns 0 while intact, 1 on tensile rupture, 2 on shear rupture.
int FixBondParallel::evaluate(int a, int b, double dt, double *h, double *twin)
{
  double **x = atom->x, **v = atom->v, **omega = atom->omega;
  const double ra = atom->radius[a], rb = atom->radius[b];

  const Vec3 d = load(x[b]) - load(x[a]);
  const double r = std::sqrt(dot(d, d));
  const Vec3 n = (1.0 / r) * d;

  const double R = radius_factor * std::min(ra, rb);
  const double A = PI * R * R, I = 0.25 * A * R * R, J = 2.0 * I;
  const double kn = h[KN], ks = kn * shear_per_normal;

  // lever arms from the centres to the bond's mid plane
  const double la = ra + 0.5 * (r - ra - rb), lb = r - la;
  const Vec3 wa = load(omega[a]), wb = load(omega[b]);
  // velocity of b's surface point relative to a's, at the mid plane
  const Vec3 vc = (load(v[b]) - lb * cross(wb, n)) - (load(v[a]) + la * cross(wa, n));
  const double vn = dot(vc, n);
  const Vec3 vt = vc - vn * n;
  const Vec3 w_rel = wb - wa;
  const double w_n = dot(w_rel, n);
  const Vec3 w_s = w_rel - w_n * n;
  const double spin_dt = 0.5 * (dot(wa, n) + dot(wb, n)) * dt;

  const Vec3 Fs = rotate_into_plane(load(&h[FS]), n, spin_dt) - (ks * A * dt) * vt;  // Eq. 13, elastic part
  const Vec3 Mb = rotate_into_plane(load(&h[MB]), n, spin_dt) - (kn * I * dt) * w_s;  // Eq. 16
  const double Mt = h[MT] - ks * J * w_n * dt;                                         // Eq. 15
  const double Fn = kn * A * (r - h[L0]);  // Eq. 12, elastic part; > 0 in tension
  for (double *copy : {h, twin}) {
    if (!copy) continue;
    store(Fs, &copy[FS]);
    store(Mb, &copy[MB]);
    copy[MT] = Mt;
    copy[FN] = Fn;
  }

  // Rupture, sigma = F_n/A + |M_b| R/I > sigma_t or tau = |F_s|/A + |M_t| R/J > tau_s,
  // multiplied through by A R (I = A R^2/4, J = A R^2/2) to need no root or division:
  // 4 |M_b| > (sigma_t A - F_n) R  or  |F_s| R > tau_s A R - 2 |M_t|.
  const double Fs2 = dot(Fs, Fs), Mb2 = dot(Mb, Mb);
  if (!std::isfinite(Fn + Fs2 + Mb2 + Mt)) {
    char msg[256];
    snprintf(msg, sizeof(msg), "Fix bond/parallel: bond %d-%d has a non-finite load at step " BIGINT_FORMAT
             " (time step too large?)", atom->tag[a], atom->tag[b], update->ntimestep);
    error->one(FLERR, msg);
  }
  const double tension_margin = (tensile_strength * A - Fn) * R;
  const double shear_margin = shear_strength * A * R - 2.0 * std::fabs(Mt);
  if (tension_margin < 0.0 || 16.0 * Mb2 > tension_margin * tension_margin ||
      shear_margin < 0.0 || Fs2 * R * R > shear_margin * shear_margin) {
    const double sigma = Fn / A + std::sqrt(Mb2) * R / I, tau = std::sqrt(Fs2) / A + std::fabs(Mt) * R / J;
    return sigma / tensile_strength >= tau / shear_strength ? 1 : 2;
  }

  Vec3 f_b = Fs - Fn * n;        // force on b; a gets -f_b
  Vec3 moment_b = Mt * n + Mb;   // bond moment on b; a gets the opposite
  if (damping > 0.0) {
    const double ma = atom->rmass[a], mb = atom->rmass[b];
    const double m_eff = ma * mb / (ma + mb);
    const double Ia = 0.4 * ma * ra * ra, Ib = 0.4 * mb * rb * rb, I_eff = Ia * Ib / (Ia + Ib);
    const double cn = 2.0 * damping * std::sqrt(m_eff * kn * A), cs = 2.0 * damping * std::sqrt(m_eff * ks * A);
    const double cb = 2.0 * damping * std::sqrt(I_eff * kn * I), ct = 2.0 * damping * std::sqrt(I_eff * ks * J);
    f_b = f_b - (cn * vn) * n - cs * vt;
    moment_b = moment_b - cb * w_s - (ct * w_n) * n;
  }
  // torque of f_b about b's centre (arm -lb n) and of -f_b about a's centre (arm la n)
  const Vec3 n_x_f = cross(n, f_b);
  const int nlocal = atom->nlocal;
  if (a < nlocal) {
    add_to(-1.0 * f_b, atom->f[a]);
    add_to(-1.0 * moment_b - la * n_x_f, atom->torque[a]);
  }
  if (b < nlocal) {
    add_to(f_b, atom->f[b]);
    add_to(moment_b - lb * n_x_f, atom->torque[b]);
  }
  return 0;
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
      const double *h = &history[i][k * NHIST];
      const double kn = h[KN], ks = kn * shear_per_normal;
      const Vec3 Fs = load(&h[FS]), Mb = load(&h[MB]);
      energy += 0.5 * (h[FN] * h[FN] / (kn * A) + dot(Fs, Fs) / (ks * A) + h[MT] * h[MT] / (ks * J) +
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
    std::memcpy(&history[i][k * NHIST], &history[i][last * NHIST], NHIST * sizeof(double));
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
  const double local[4] = {broken_tension + broken_shear, broken_tension, broken_shear, bond_energy()};
  double all[4];
  MPI_Allreduce(local, all, 4, MPI_DOUBLE, MPI_SUM, world);
  return all[n - 1];
}

double FixBondParallel::memory_usage()
{
  return atom->nmax * (sizeof(double) + max_bonds * (sizeof(int) + NHIST * sizeof(double)));
}

/* ---- per-atom storage: grow, copy, migrate, restart ------------------- */

void FixBondParallel::grow_arrays(int nmax)
{
  memory->grow(nbond, nmax, "bond/parallel:nbond");
  memory->grow(partner, nmax, max_bonds, "bond/parallel:partner");
  memory->grow(history, nmax, max_bonds * NHIST, "bond/parallel:history");
  vector_atom = nbond;
}

void FixBondParallel::copy_arrays(int i, int j, int)
{
  const int n = static_cast<int>(nbond[i]);
  nbond[j] = n;
  for (int k = 0; k < n; ++k) partner[j][k] = partner[i][k];
  std::memcpy(history[j], history[i], n * NHIST * sizeof(double));
}

// Layout shared by exchange and restart: nbond, then (tag, history) per bond.
int FixBondParallel::pack_atom(int i, double *buf) const
{
  const int n = static_cast<int>(nbond[i]);
  int m = 0;
  buf[m++] = n;
  for (int k = 0; k < n; ++k) {
    buf[m++] = partner[i][k];
    for (int q = 0; q < NHIST; ++q) buf[m++] = history[i][k * NHIST + q];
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
    for (int q = 0; q < NHIST; ++q) history[i][k * NHIST + q] = buf[m++];
  }
  return m;
}

int FixBondParallel::pack_exchange(int i, double *buf)
{
  return pack_atom(i, buf);
}

int FixBondParallel::unpack_exchange(int nlocal, double *buf)
{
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
    const double state[4] = {bonds_created ? 1.0 : 0.0, max_rest_length, all[0], all[1]};
    int size = sizeof(state);
    fwrite(&size, sizeof(int), 1, fp);
    fwrite(state, sizeof(state), 1, fp);
  }
}

void FixBondParallel::restart(char *buf)
{
  const double *state = reinterpret_cast<const double *>(buf);
  bonds_created = state[0] > 0.5;
  max_rest_length = state[1];
  broken_tension = comm->me == 0 ? state[2] : 0.0;  // totals live on rank 0
  broken_shear = comm->me == 0 ? state[3] : 0.0;
}
