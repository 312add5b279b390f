/* fix fluid/force: one-way fluid loads on granular spheres.
   Documentation: doc/fix_fluid_force.txt; force models: coupling/ (ice_coupling).

   Every update_every steps (one fluid step) the fix samples the fluid field at
   each local particle of its group. With `hold forces` (default) it evaluates
   the force models then and adds the same loads on every step until the next
   update; with `hold field` it keeps the samples and re-evaluates the force
   models on every step with the current position and velocity. Loads and samples
   are stored per atom and migrate with their atoms, so a particle that changes
   rank between updates keeps them. Each rank samples only the atoms it owns:
   nothing here depends on how the fluid is decomposed. */

#include "fix_fluid_force.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>

#include <unistd.h>

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "fix_gravity.h"
#include "memory.h"
#include "modify.h"
#include "update.h"

#include "ice_coupling/fluid_field.h"
#include "ice_coupling/force_models.h"

using namespace LAMMPS_NS;
using namespace FixConst;
namespace cpl = IceFoam::coupling;

namespace {

const char *const VALID_FIELDS = "still_water, frozen_flow FILE, live_flow DIRECTORY";
const char *const VALID_KEYWORDS[3] = {
  "level density gravity drag rotational_damping update_every hold",               // still_water
  "stem velocity density gravity drag rotational_damping update_every hold",       // frozen_flow
  "stem velocity density gravity drag rotational_damping update_every hold wait"};  // live_flow
const double POLL_SECONDS = 0.02;  // live_flow: how often a DEM rank looks for the next snapshot
const double PI = 3.14159265358979323846;

double parse_double(Error *error, const char *key, const char *val)
{
  char *end = NULL;
  errno = 0;
  const double v = std::strtod(val, &end);
  if (end == val || *end != '\0' || errno == ERANGE || !std::isfinite(v)) {
    std::string msg = std::string("Fix fluid/force: keyword '") + key + "' needs a number, got '" + val + "'";
    error->all(FLERR, msg.c_str());
  }
  return v;
}

int parse_int(Error *error, const char *key, const char *val)
{
  char *end = NULL;
  errno = 0;
  const long v = std::strtol(val, &end, 10);
  if (end == val || *end != '\0' || errno == ERANGE || v > 2147483647L || v < -2147483647L) {
    std::string msg = std::string("Fix fluid/force: keyword '") + key + "' needs an integer, got '" + val + "'";
    error->all(FLERR, msg.c_str());
  }
  return static_cast<int>(v);
}

}

/* ---------------------------------------------------------------------- */

FixFluidForce::FixFluidForce(LAMMPS *lmp, int narg, char **arg) :
  Fix(lmp, narg, arg),
  level(NAN), density(-1.0), gravity(-1.0),
  drag_coefficient(cpl::kDefaultDragCoefficient), rotational_damping(0.0), update_every(1),
  hold(HOLD_FORCES), hold_checked(false), grid(NULL), live_k(-1), live_next(NAN), live_next_known(false),
  live_ended(false), live_wait(3600.0), live_first(-1), live_face_speed(0.0), live_face_time(NAN),
  live_waited(0.0), live_reading(0.0), live_run_start(0.0),
  store(NULL), nmax_store(0), vector_step(-1)
{
  if (!atom->radius_flag || !atom->rmass_flag || !atom->omega_flag || !atom->torque_flag)
    error->all(FLERR, "Fix fluid/force needs atom_style granular (radius, rmass, omega, torque)");

  if (narg < 4) {
    std::string msg = std::string("Fix fluid/force: missing fluid field style; valid: ") + VALID_FIELDS;
    error->all(FLERR, msg.c_str());
  }
  const int style = !strcmp(arg[3], "still_water") ? 0 : !strcmp(arg[3], "frozen_flow") ? 1
                  : !strcmp(arg[3], "live_flow") ? 2 : -1;
  if (style < 0) {
    std::string msg = std::string("Fix fluid/force: unknown fluid field style '") + arg[3] + "'; valid: " + VALID_FIELDS;
    error->all(FLERR, msg.c_str());
  }
  const bool gridded = style > 0;
  if (style == 1 && narg < 5) error->all(FLERR, "Fix fluid/force: frozen_flow needs the flow grid file: frozen_flow FILE");
  if (style == 2 && narg < 5)
    error->all(FLERR, "Fix fluid/force: live_flow needs the fluid run's snapshot directory: live_flow DIRECTORY");
  const std::string valid = VALID_KEYWORDS[style];
  double stem0 = NAN, ship_speed = NAN;

  for (int iarg = gridded ? 5 : 4; iarg < narg; iarg += 2) {
    const char *key = arg[iarg];
    if ((" " + valid + " ").find(std::string(" ") + key + " ") == std::string::npos) {
      std::string msg = std::string("Fix fluid/force: unknown keyword '") + key + "' for " + arg[3] +
        "; valid: " + valid;
      error->all(FLERR, msg.c_str());
    }
    if (iarg + 1 >= narg) {
      std::string msg = std::string("Fix fluid/force: keyword '") + key + "' needs a value";
      error->all(FLERR, msg.c_str());
    }
    const char *val = arg[iarg + 1];
    if (!strcmp(key, "level")) level = parse_double(error, key, val);
    else if (!strcmp(key, "stem")) stem0 = parse_double(error, key, val);
    else if (!strcmp(key, "velocity")) ship_speed = parse_double(error, key, val);
    else if (!strcmp(key, "density")) density = parse_double(error, key, val);
    else if (!strcmp(key, "gravity")) gravity = parse_double(error, key, val);
    else if (!strcmp(key, "drag")) drag_coefficient = parse_double(error, key, val);
    else if (!strcmp(key, "rotational_damping")) rotational_damping = parse_double(error, key, val);
    else if (!strcmp(key, "update_every")) update_every = parse_int(error, key, val);
    else if (!strcmp(key, "wait")) live_wait = parse_double(error, key, val);
    else if (!strcmp(val, "forces")) hold = HOLD_FORCES;
    else if (!strcmp(val, "field")) hold = HOLD_FIELD;
    else {
      std::string msg = std::string("Fix fluid/force: keyword 'hold' needs 'forces' or 'field', got '") + val + "'";
      error->all(FLERR, msg.c_str());
    }
  }

  if (!gridded && std::isnan(level))
    error->all(FLERR, "Fix fluid/force: still_water needs 'level z0' (height of the free surface)");
  if (gridded && (std::isnan(stem0) || std::isnan(ship_speed))) {
    std::string msg = std::string("Fix fluid/force: ") + arg[3] + " needs 'stem X0' (the stem's x at time 0, where "
      "the grid's x = 0 lies) and 'velocity V' (the ship's speed along +x, m/s)";
    error->all(FLERR, msg.c_str());
  }
  if (!(live_wait > 0.0)) error->all(FLERR, "Fix fluid/force: wait must be > 0 (seconds)");
  if (density <= 0.0) error->all(FLERR, "Fix fluid/force: needs 'density rho_w' with rho_w > 0");
  if (gravity <= 0.0) error->all(FLERR, "Fix fluid/force: needs 'gravity g' with g > 0 (acts along -z)");
  if (drag_coefficient < 0.0) error->all(FLERR, "Fix fluid/force: drag must be >= 0");
  if (rotational_damping < 0.0) error->all(FLERR, "Fix fluid/force: rotational_damping must be >= 0");
  if (update_every < 1) error->all(FLERR, "Fix fluid/force: update_every must be >= 1");

  try {
    if (style == 1) {
      grid = new cpl::GridField(arg[4], stem0, ship_speed, density, gravity);
      field.reset(grid);
    } else if (style == 2) {
      live_dir = arg[4];
      std::string marker;
      if (wait_for_snapshot(0, &marker) != cpl::SnapshotState::Ready) {
        std::string msg = std::string("Fix fluid/force: live_flow ") + live_dir + ": the fluid run ended without "
          "writing snapshot_000000.bin (system/couplingGrid's writeFrom): " + marker;
        error->all(FLERR, msg.c_str());
      }
      grid = new cpl::GridField(cpl::snapshotPath(live_dir, 0), stem0, ship_speed, density, gravity);
      field.reset(grid);
      live_k = live_first = 0;
      live_face_speed = grid->faceSpeed();
      live_face_time = grid->time();
    } else {
      field.reset(new cpl::StillWater(level, density, gravity));
    }
  } catch (const std::exception &e) {
    std::string msg = std::string("Fix fluid/force: ") + e.what();
    error->all(FLERR, msg.c_str());
  }

  vector_flag = 1;
  size_vector = 11;
  global_freq = 1;
  extvector = 1;
  peratom_flag = 1;
  size_peratom_cols = NCOL;
  peratom_freq = 1;
  for (int k = 0; k < NCOL; ++k) vector_all[k] = 0.0;

  grow_arrays(atom->nmax);
  atom->add_callback(0);
}

FixFluidForce::~FixFluidForce()
{
  atom->delete_callback(id, 0);
  memory->destroy(store);
}

int FixFluidForce::setmask()
{
  return POST_FORCE;
}

// The ice weight comes from fix gravity; warn where it disagrees with the
// gravity of the fluid field (buoyancy would no longer balance the weight at
// the Archimedes draft). Called from setup, once every fix is initialised
// (fix gravity sets its acceleration in init).
void FixFluidForce::check_gravity()
{
  if (comm->me != 0) return;
  int found = 0;
  for (int i = 0; i < modify->nfix; ++i) {
    if (strcmp(modify->fix[i]->style, "gravity") != 0) continue;
    FixGravity *fg = dynamic_cast<FixGravity *>(modify->fix[i]);
    if (!fg) continue;
    ++found;
    double a[3];
    fg->get_gravity(a);
    const double mag = std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
    const double tol = 1e-6 * gravity;
    if (std::fabs(a[0]) > tol || std::fabs(a[1]) > tol || std::fabs(a[2] + gravity) > tol) {
      char msg[320];
      snprintf(msg, sizeof(msg), "Fix fluid/force: fix %s accelerates by (%g %g %g) (|g| = %g), but fluid/force "
               "assumes gravity %g along -z", fg->id, a[0], a[1], a[2], mag, gravity);
      error->warning(FLERR, msg);
    }
  }
  if (!found) error->warning(FLERR, "Fix fluid/force: no fix gravity defined; the particles have no weight");
}

/* ---------------------------------------------------------------------- */

void FixFluidForce::setup(int)
{
  check_gravity();
  if (!hold_checked) check_hold();
  if (!live_dir.empty()) {
    live_waited = live_reading = 0.0;
    live_run_start = MPI_Wtime();
    advance_live(true);
  }
  if (grid) check_grid();
  sample_field();
  evaluate_and_apply();
}

void FixFluidForce::post_force(int)
{
  const bool new_snapshot = !live_dir.empty() && advance_live(false);
  const bool update_step = new_snapshot || update->ntimestep % update_every == 0;
  if (update_step) sample_field();
  if (update_step || hold == HOLD_FIELD)
    evaluate_and_apply();
  else
    apply();
}

// The flow grid must overlap the particles; its largest face speed is logged, so
// that a grid too small to hold the hull's disturbance shows.
void FixFluidForce::check_grid()
{
  grid->update(update->ntimestep * update->dt);
  const Eigen::Vector3d lo = grid->lower(), hi = grid->upper();
  double **x = atom->x;
  int *mask = atom->mask;
  double counts[2] = {0.0, 0.0}, all[2];
  for (int i = 0; i < atom->nlocal; ++i) {
    if (!(mask[i] & groupbit)) continue;
    counts[0] += 1.0;
    bool inside = true;
    for (int a = 0; a < 3; ++a) {
      // a particle above the grid's top layer takes its values, as long as it is over the grid
      const double top = a == 2 ? INFINITY : hi[a];
      inside = inside && x[i][a] >= lo[a] && x[i][a] <= top;
    }
    counts[1] += inside;
  }
  MPI_Allreduce(counts, all, 2, MPI_DOUBLE, MPI_SUM, world);
  if (all[0] > 0.0 && all[1] == 0.0) {
    char msg[400];
    snprintf(msg, sizeof(msg), "Fix fluid/force: the flow grid misses the ice: none of the %.0f particles lies "
             "in its box x [%g, %g] y [%g, %g] z >= %g at step " BIGINT_FORMAT " (check the grid's box and the "
             "'stem' keyword)", all[0], lo.x(), hi.x(), lo.y(), hi.y(), lo.z(), update->ntimestep);
    error->all(FLERR, msg);
  }
  if (comm->me == 0) {
    char msg[400];
    snprintf(msg, sizeof(msg), "Fix fluid/force: %s grid of %ld nodes, x [%g, %g] y [%g, %g] z [%g, %g] "
             "now; %.0f of %.0f particles over it; largest flow speed on its front and side faces %.3g m/s\n",
             live_dir.empty() ? "frozen_flow" : "live_flow", grid->nodes(), lo.x(), hi.x(), lo.y(), hi.y(), lo.z(),
             hi.z(), all[1], all[0], grid->faceSpeed());
    if (screen) fputs(msg, screen);
    if (logfile) fputs(msg, logfile);
  }
}

// live_flow: waits until snapshot k of the fluid run exists or the run has ended. Every
// rank polls the directory itself (no rank spins in a collective while the fluid, on the
// same cores, computes); they agree because a snapshot is renamed into place before any
// marker is written (cpl::snapshotState).
cpl::SnapshotState FixFluidForce::wait_for_snapshot(long k, std::string *marker)
{
  const double start = MPI_Wtime();
  double next_note = 60.0;
  for (;;) {
    const cpl::SnapshotState state = cpl::snapshotState(live_dir, k, marker);
    const double waited = MPI_Wtime() - start;
    if (state != cpl::SnapshotState::Pending) {
      live_waited += waited;
      return state;
    }
    if (waited > live_wait) {
      char msg[600];
      snprintf(msg, sizeof(msg), "Fix fluid/force: live_flow %s: no snapshot %ld and no done or failed marker "
               "after %.0f s (keyword wait): the fluid run has stopped writing; the DEM stops here, its restart "
               "files are intact", live_dir.c_str(), k, waited);
      error->one(FLERR, msg);
    }
    if (comm->me == 0 && waited > next_note) {
      char msg[400];
      snprintf(msg, sizeof(msg), "Fix fluid/force: waiting %.0f s for the fluid's snapshot %ld in %s\n", waited, k,
               live_dir.c_str());
      if (screen) fputs(msg, screen);
      if (logfile) fputs(msg, logfile);
      next_note += 60.0;
    }
    usleep(static_cast<useconds_t>(POLL_SECONDS * 1e6));
  }
}

// live_flow: brings in the snapshot that holds at this step's time t = step x dt: snapshot k
// holds from the first step with t >= t_k until the step before t >= t_{k+1}, so the DEM
// takes whatever number of substeps the two time steps give, the remainder carried. A step
// that passes two snapshot times, a fluid run that failed, or one that ended before t stops
// the run. starting (setup, also after a restart): snapshots before t are skipped unread.
// Returns whether another snapshot was loaded.
bool FixFluidForce::advance_live(bool starting)
{
  const double t = update->ntimestep * update->dt, tol = 1e-6 * update->dt;
  long k = live_k;
  if (live_k == live_first && t < grid->time() - tol) {
    char msg[400];
    snprintf(msg, sizeof(msg), "Fix fluid/force: live_flow %s: its first snapshot is at t = %g s, after the DEM's "
             "t = %g s: the fluid must write from before the DEM starts (system/couplingGrid's writeFrom and "
             "timeOffset)", live_dir.c_str(), grid->time(), t);
    error->all(FLERR, msg);
  }
  for (;;) {
    if (!live_next_known && !live_ended) {
      std::string marker;
      const cpl::SnapshotState state = wait_for_snapshot(k + 1, &marker);
      int codes[2] = {static_cast<int>(state), -static_cast<int>(state)}, agreed[2];
      MPI_Allreduce(codes, agreed, 2, MPI_INT, MPI_MAX, world);
      if (agreed[0] != -agreed[1]) error->all(FLERR, "Fix fluid/force: live_flow: the ranks disagree on the snapshots");
      if (state == cpl::SnapshotState::Failed) {
        std::string msg = "Fix fluid/force: live_flow " + live_dir + ": the fluid run failed before snapshot " +
          std::to_string(k + 1) + " (the DEM stops here; its restart files are intact): " + marker;
        error->all(FLERR, msg.c_str());
      }
      live_ended = state == cpl::SnapshotState::Done;
      if (!live_ended) {
        const double start = MPI_Wtime();
        try {
          live_next = cpl::GridField::snapshotTime(cpl::snapshotPath(live_dir, k + 1));
        } catch (const std::exception &e) {
          error->one(FLERR, (std::string("Fix fluid/force: ") + e.what()).c_str());
        }
        live_next_known = true;
        live_reading += MPI_Wtime() - start;
      }
    }
    if (live_ended || t < live_next - tol) break;
    ++k;
    live_next_known = false;
  }
  if (!starting && k > live_k + 1) {
    char msg[400];
    snprintf(msg, sizeof(msg), "Fix fluid/force: live_flow: one DEM step (dt = %g s) passes %ld fluid snapshots "
             "(%ld to %ld): the DEM step must not be longer than the fluid's", update->dt, k - live_k, live_k + 1, k);
    error->all(FLERR, msg);
  }
  const bool loaded = k != live_k;
  if (loaded) {
    const double start = MPI_Wtime();
    try {
      grid->load(cpl::snapshotPath(live_dir, k));
    } catch (const std::exception &e) {
      error->one(FLERR, (std::string("Fix fluid/force: ") + e.what()).c_str());
    }
    live_reading += MPI_Wtime() - start;
    live_k = k;
    if (starting) live_first = k;
    const double face = grid->faceSpeed();
    if (face > live_face_speed) {
      live_face_speed = face;
      live_face_time = grid->time();
    }
  }
  if (live_ended && !live_next_known && t > grid->time() + update->dt) {
    char msg[400];
    snprintf(msg, sizeof(msg), "Fix fluid/force: live_flow %s: the fluid run ended at t = %g s (its last snapshot); "
             "the DEM is at t = %g s: run the fluid as long as the DEM", live_dir.c_str(), grid->time(), t);
    error->all(FLERR, msg);
  }
  return loaded;
}

void FixFluidForce::post_run()
{
  if (live_dir.empty() || comm->me != 0) return;
  char msg[600];
  snprintf(msg, sizeof(msg), "Fix fluid/force: live_flow %s: snapshots %ld to %ld used (t = %g s now); largest flow "
           "speed on the grid's front and side faces %.3g m/s (snapshot at t = %g s); of this run's %.1f s on rank 0, "
           "%.2f s reading snapshots, %.2f s waiting for the fluid\n", live_dir.c_str(), live_first, live_k,
           grid->time(), live_face_speed, live_face_time, MPI_Wtime() - live_run_start, live_reading, live_waited);
  if (screen) fputs(msg, screen);
  if (logfile) fputs(msg, logfile);
}

// Holding the loads over an update interval Delta = N dt delays the restoring
// buoyancy of a floating particle by Delta/2 on average, a negative damping of
// ratio zeta = omega Delta / 4 for the heave frequency omega (amplitude growth
// exp(pi omega Delta / 2) per cycle). omega^2 <= rho_w g pi r^2 / m (section
// through the centre). Warn above zeta = 0.005 (3 % growth per cycle).
void FixFluidForce::check_hold()
{
  hold_checked = true;
  if (hold != HOLD_FORCES || update_every == 1) return;
  double *radius = atom->radius;
  double *rmass = atom->rmass;
  int *mask = atom->mask;
  double w2 = 0.0;
  for (int i = 0; i < atom->nlocal; ++i)
    if ((mask[i] & groupbit) && rmass[i] > 0.0)
      w2 = std::max(w2, density * gravity * PI * radius[i] * radius[i] / rmass[i]);
  double w2_all;
  MPI_Allreduce(&w2, &w2_all, 1, MPI_DOUBLE, MPI_MAX, world);
  const double delta = update_every * update->dt;
  const double zeta = std::sqrt(w2_all) * delta / 4.0;
  if (zeta > 0.005 && comm->me == 0) {
    char msg[400];
    snprintf(msg, sizeof(msg), "Fix fluid/force: 'hold forces' over %g s (update_every %d) delays the buoyancy "
             "by half of that: a negative heave damping of up to %.3g of critical (amplitude x%.3g per cycle "
             "before drag); use 'hold field' or a shorter update interval",
             delta, update_every, zeta, std::exp(2.0 * PI * zeta));
    error->warning(FLERR, msg);
  }
}

void FixFluidForce::sample_atom(int i)
{
  const Eigen::Vector3d x(atom->x[i][0], atom->x[i][1], atom->x[i][2]);
  const cpl::FluidSample fs = field->sample(x);
  double *s = store[i];
  for (int k = 0; k < 3; ++k) {
    s[S_U + k] = fs.velocity[k];
    s[S_GP + k] = fs.pressure_gradient[k];
  }
  s[S_ETA] = fs.surface_elevation;
  s[S_RHO] = fs.density;
  s[S_G] = fs.gravity;
  s[S_HAS_GP] = fs.has_pressure_gradient ? 1.0 : 0.0;
}

void FixFluidForce::sample_field()
{
  field->update(update->ntimestep * update->dt);  // step x dt: right after a restart too
  int *mask = atom->mask;
  for (int i = 0; i < atom->nlocal; ++i)
    if (mask[i] & groupbit) sample_atom(i);
}

// Computes the loads from the held field sample and the present particle state,
// keeps them (per-atom output, held loads) and adds them to the atoms.
void FixFluidForce::evaluate_and_apply()
{
  double **x = atom->x;
  double **f = atom->f;
  double **torque = atom->torque;
  double **v = atom->v;
  double **omega = atom->omega;
  double *radius = atom->radius;
  int *mask = atom->mask;
  const int nlocal = atom->nlocal;

  cpl::ForceModelParameters param;
  param.drag_coefficient = drag_coefficient;
  param.rotational_damping = rotational_damping;

  for (int i = 0; i < nlocal; ++i) {
    double *h = store[i];
    if (!(mask[i] & groupbit)) {
      for (int k = 0; k < NSTORE; ++k) h[k] = 0.0;
      continue;
    }
    if (h[S_RHO] == 0.0) sample_atom(i);  // joined the group or was created since the last update
    cpl::FluidSample fs;
    fs.velocity = Eigen::Vector3d(h[S_U], h[S_U + 1], h[S_U + 2]);
    fs.surface_elevation = h[S_ETA];
    fs.density = h[S_RHO];
    fs.gravity = h[S_G];
    fs.has_pressure_gradient = h[S_HAS_GP] != 0.0;
    fs.pressure_gradient = Eigen::Vector3d(h[S_GP], h[S_GP + 1], h[S_GP + 2]);
    cpl::ParticleState p;
    p.position = Eigen::Vector3d(x[i][0], x[i][1], x[i][2]);
    p.velocity = Eigen::Vector3d(v[i][0], v[i][1], v[i][2]);
    p.angular_velocity = Eigen::Vector3d(omega[i][0], omega[i][1], omega[i][2]);
    p.radius = radius[i];
    const cpl::FluidForces ff = cpl::fluidForces(fs, p, param);
    h[FB] = ff.buoyancy.z();
    for (int k = 0; k < 3; ++k) {
      h[FD + k] = ff.drag[k];
      h[FP + k] = ff.pressure[k];
      h[TQ + k] = ff.torque[k];
    }
    h[VSUB] = ff.submerged_volume;
    const Eigen::Vector3d force = ff.force();
    for (int k = 0; k < 3; ++k) {
      f[i][k] += force[k];
      torque[i][k] += ff.torque[k];
    }
  }
  vector_step = -1;
}

// Adds the held loads (hold forces, between updates).
void FixFluidForce::apply()
{
  double **f = atom->f;
  double **torque = atom->torque;
  int *mask = atom->mask;
  const int nlocal = atom->nlocal;
  for (int i = 0; i < nlocal; ++i) {
    if (!(mask[i] & groupbit)) continue;
    const double *h = store[i];
    f[i][0] += h[FD] + h[FP];
    f[i][1] += h[FD + 1] + h[FP + 1];
    f[i][2] += h[FB] + h[FD + 2] + h[FP + 2];
    torque[i][0] += h[TQ];
    torque[i][1] += h[TQ + 1];
    torque[i][2] += h[TQ + 2];
  }
}

// 1: total buoyancy (z), 2-4: total drag, 5: total submerged volume,
// 6-8: total rotational damping torque, 9-11: total non-hydrostatic pressure
// force; all of the loads currently applied (held since the last update).
double FixFluidForce::compute_vector(int n)
{
  if (vector_step != update->ntimestep) {
    double local[NCOL];
    for (int k = 0; k < NCOL; ++k) local[k] = 0.0;
    int *mask = atom->mask;
    for (int i = 0; i < atom->nlocal; ++i) {
      if (!(mask[i] & groupbit)) continue;
      for (int k = 0; k < NCOL; ++k) local[k] += store[i][k];
    }
    MPI_Allreduce(local, vector_all, NCOL, MPI_DOUBLE, MPI_SUM, world);
    vector_step = update->ntimestep;
  }
  static const int column[11] = {FB, FD, FD + 1, FD + 2, VSUB, TQ, TQ + 1, TQ + 2, FP, FP + 1, FP + 2};
  return vector_all[column[n]];
}

/* ---------------------------------------------------------------------- */

void FixFluidForce::grow_arrays(int nmax)
{
  memory->grow(store, nmax, NSTORE, "fluid/force:store");
  for (int i = nmax_store; i < nmax; ++i)
    for (int k = 0; k < NSTORE; ++k) store[i][k] = 0.0;
  nmax_store = nmax;
  array_atom = store;  // first NCOL columns: per-atom output
}

void FixFluidForce::copy_arrays(int i, int j, int)
{
  for (int k = 0; k < NSTORE; ++k) store[j][k] = store[i][k];
}

void FixFluidForce::set_arrays(int i)
{
  for (int k = 0; k < NSTORE; ++k) store[i][k] = 0.0;
}

int FixFluidForce::pack_exchange(int i, double *buf)
{
  for (int k = 0; k < NSTORE; ++k) buf[k] = store[i][k];
  return NSTORE;
}

int FixFluidForce::unpack_exchange(int nlocal, double *buf)
{
  for (int k = 0; k < NSTORE; ++k) store[nlocal][k] = buf[k];
  return NSTORE;
}

double FixFluidForce::memory_usage()
{
  return static_cast<double>(nmax_store) * NSTORE * sizeof(double);
}
