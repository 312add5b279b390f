// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 icefoam-dem contributors
/* fix active/zone: keeps ice that does nothing asleep. Documentation: doc/fix_active_zone.txt.

   Each atom of the fix group is in exactly one of two groups the input defines: AWAKE (the
   integrator, gravity and the fluid forces act on it) or ASLEEP (held still). This fix
   leaves pairs of two sleepers out of the neighbour lists, as `neigh_modify exclude group
   ASLEEP ASLEEP` would, and fix bond/parallel's `sleeping ASLEEP` skips bonds between two
   sleepers, so that they cost nothing. A sleeper does not
   move, so the bonds and contacts among sleepers are what they were when they fell asleep;
   its bonds and contacts with awake atoms are evaluated as always, and load it.

   Sleepers change state only when the neighbour lists are rebuilt (pre_exchange), so that the
   new masks reach the ghosts and the lists leave the sleepers' pairs out in the same step:
   - a sleeper wakes where the zone variable is nonzero, or where the load of its awake
     neighbours exceeds wake_force. It moves from that step on, from rest, as it slept, with
     the whole load (its bonds and contacts with other sleepers return with the new lists);
   - an awake atom outside the zone falls asleep when it has been slower than rest_speed
     (and |omega| r too) with a load below wake_force at every check for rest_for steps; its
     velocity and spin are set to zero. (Not a test of its force: the bonds' vibrations at
     rest have accelerations of tens of m/s^2 at amplitudes of microns.) rest_for of one
     heave period keeps ice that a wave carries from falling asleep at the wave's turning
     points, where it is momentarily at rest away from its place of rest.
   The lists are rebuilt when atoms have moved half the skin. Every check_every steps the fix
   looks for atoms due to change: one due to wake has the lists rebuilt in the next step;
   atoms due to sleep do so at most once every sleep_every steps (else they wait for the next
   rebuild). A rebuild costs tens of steps (the hull's lists are rebuilt with the atoms'), so
   check_every is best near the natural rebuild interval, and sleep_every longer: ice that
   waves wake again and again then changes at most once in that time.
   The state is the group masks and each atom's step since it is at rest (migrating with the
   atom; both and a rebuild due are written to restart files), so a restart file keeps it and
   any decomposition holds it. */

#include "fix_active_zone.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "group.h"
#include "input.h"
#include "memory.h"
#include "neighbor.h"
#include "update.h"
#include "variable.h"

using namespace LAMMPS_NS;
using namespace FixConst;

namespace {

const char *const USAGE =
  "fix ID group active/zone AWAKE ASLEEP zone v_name wake_force F rest_speed V rest_for R check_every N "
  "sleep_every M";

double parse_positive(Error *error, const char *key, const char *val)
{
  char *end = NULL;
  errno = 0;
  const double v = std::strtod(val, &end);
  if (end == val || *end != '\0' || errno == ERANGE || !std::isfinite(v) || v <= 0.0) {
    char msg[256];
    snprintf(msg, sizeof(msg), "Fix active/zone: keyword '%s' needs a positive number, got '%s'", key, val);
    error->all(FLERR, msg);
  }
  return v;
}

int group_bit(Group *group, Error *error, const char *name)
{
  const int g = group->find(name);
  if (g < 0) {
    char msg[256];
    snprintf(msg, sizeof(msg), "Fix active/zone: group '%s' does not exist; define it before the fix "
             "(fresh start: 'group AWAKE union all' and 'group ASLEEP subtract all all')", name);
    error->all(FLERR, msg);
  }
  return group->bitmask[g];
}

}

/* ---------------------------------------------------------------------- */

FixActiveZone::FixActiveZone(LAMMPS *lmp, int narg, char **arg) :
  Fix(lmp, narg, arg), zone_var(-1), wake_force(-1.0), rest_speed(-1.0), rest_for(0), check_every(0),
  sleep_every(0), last_sleep_build(-1), rest_since(NULL), woken_by_zone(0.0), woken_by_load(0.0),
  put_to_sleep(0.0), forced_builds(0.0)
{
  if (!atom->radius_flag || !atom->rmass_flag || !atom->omega_flag)
    error->all(FLERR, "Fix active/zone needs atom_style granular (radius, rmass, omega)");
  if (narg != 17) {
    char msg[256];
    snprintf(msg, sizeof(msg), "Fix active/zone: wrong number of arguments; usage: %s", USAGE);
    error->all(FLERR, msg);
  }
  awake_bit = group_bit(group, error, arg[3]);
  asleep_bit = group_bit(group, error, arg[4]);
  if (awake_bit == asleep_bit) error->all(FLERR, "Fix active/zone: AWAKE and ASLEEP must be two groups");
  for (int iarg = 5; iarg < narg; iarg += 2) {
    const char *key = arg[iarg], *val = arg[iarg + 1];
    if (!strcmp(key, "zone")) {
      if (strncmp(val, "v_", 2) != 0) error->all(FLERR, "Fix active/zone: 'zone' needs an atom-style variable v_name");
      zone_name = val + 2;
    } else if (!strcmp(key, "wake_force")) {
      wake_force = parse_positive(error, key, val);
    } else if (!strcmp(key, "rest_speed")) {
      rest_speed = parse_positive(error, key, val);
    } else if (!strcmp(key, "check_every") || !strcmp(key, "rest_for") || !strcmp(key, "sleep_every")) {
      const double steps = parse_positive(error, key, val);
      if (steps != static_cast<int>(steps)) {
        char msg[128];
        snprintf(msg, sizeof(msg), "Fix active/zone: '%s' needs a whole number of steps, got '%s'", key, val);
        error->all(FLERR, msg);
      }
      if (!strcmp(key, "check_every")) check_every = static_cast<int>(steps);
      else if (!strcmp(key, "rest_for")) rest_for = static_cast<int>(steps);
      else sleep_every = static_cast<int>(steps);
    } else {
      char msg[256];
      snprintf(msg, sizeof(msg), "Fix active/zone: unknown keyword '%s'; usage: %s", key, USAGE);
      error->all(FLERR, msg);
    }
  }
  if (zone_name.empty() || wake_force < 0.0 || rest_speed < 0.0 || rest_for == 0 || check_every == 0 ||
      sleep_every == 0) {
    char msg[300];
    snprintf(msg, sizeof(msg), "Fix active/zone: zone, wake_force, rest_speed, rest_for, check_every and sleep_every "
             "are all required; usage: %s", USAGE);
    error->all(FLERR, msg);
  }
  // what `neigh_modify exclude group ASLEEP ASLEEP` does: no pairs of two sleepers
  char exclude[] = "exclude", by_group[] = "group";
  char *exclusion[4] = {exclude, by_group, arg[4], arg[4]};
  neighbor->modify_params(4, exclusion);
  nevery = 1;  // end_of_step every step: the check itself runs every check_every steps
  force_reneighbor = 1;
  next_reneighbor = -1;
  restart_global = 1;
  restart_peratom = 1;
  grow_arrays(atom->nmax);
  atom->add_callback(0);
  atom->add_callback(1);
  for (int i = 0; i < atom->nlocal; ++i) rest_since[i] = -1.0;
  vector_flag = 1;
  size_vector = 5;
  global_freq = 1;
  extvector = 0;
}

FixActiveZone::~FixActiveZone()
{
  atom->delete_callback(id, 0);
  atom->delete_callback(id, 1);
  memory->destroy(rest_since);
}

int FixActiveZone::setmask()
{
  return PRE_EXCHANGE | END_OF_STEP;
}

void FixActiveZone::init()
{
  zone_var = input->variable->find(const_cast<char *>(zone_name.c_str()));
  if (zone_var < 0 || !input->variable->atomstyle(zone_var)) {
    char msg[256];
    snprintf(msg, sizeof(msg), "Fix active/zone: zone variable '%s' does not exist or is not atom-style",
             zone_name.c_str());
    error->all(FLERR, msg);
  }
}

void FixActiveZone::setup(int)
{
  check_groups();
}

// Every atom of the fix group is awake or asleep, never both nor neither.
void FixActiveZone::check_groups()
{
  int *mask = atom->mask, *tag = atom->tag;
  int bad = 0;
  for (int i = 0; i < atom->nlocal && !bad; ++i)
    if ((mask[i] & groupbit) && !(mask[i] & awake_bit) == !(mask[i] & asleep_bit)) bad = tag[i];
  int bad_all;
  MPI_Allreduce(&bad, &bad_all, 1, MPI_INT, MPI_MAX, world);
  if (bad_all) {
    char msg[256];
    snprintf(msg, sizeof(msg), "Fix active/zone: atom %d is in both or neither of the AWAKE and ASLEEP groups; "
             "each atom of the fix group must be in exactly one", bad_all);
    error->all(FLERR, msg);
  }
}

void FixActiveZone::pre_exchange()
{
  update_states(true);
}

void FixActiveZone::end_of_step()
{
  const bigint n = update->ntimestep;
  if (n % check_every) return;
  int to_wake, to_sleep;
  update_states(false, &to_wake, &to_sleep);  // a check: also counts each atom's time at rest
  const bool sleep_now = to_sleep > 0 && (last_sleep_build < 0 || n + 1 - last_sleep_build >= sleep_every);
  if (to_wake > 0 || sleep_now) {
    next_reneighbor = n + 1;
    forced_builds += 1.0;
    if (sleep_now) last_sleep_build = n + 1;
  }
}

// Finds the atoms due to wake and to fall asleep, as the header says, and, if change, moves
// them (at a rebuild), else counts the time at rest (at a check); gives their numbers on all
// ranks.
void FixActiveZone::update_states(bool change, int *to_wake, int *to_sleep)
{
  const int nlocal = atom->nlocal;
  if (static_cast<int>(zone.size()) < atom->nmax) zone.resize(atom->nmax);
  input->variable->compute_atom(zone_var, igroup, zone.data(), 1, 0);

  double **v = atom->v, **f = atom->f, **omega = atom->omega;
  double *radius = atom->radius;
  int *mask = atom->mask;
  const double wake2 = wake_force * wake_force, rest2 = rest_speed * rest_speed;
  const double now = static_cast<double>(update->ntimestep);
  double counts[3] = {0.0, 0.0, 0.0}, all[3];  // woken by the zone, by load, put to sleep
  for (int i = 0; i < nlocal; ++i) {
    if (!(mask[i] & groupbit)) continue;
    const double f2 = f[i][0] * f[i][0] + f[i][1] * f[i][1] + f[i][2] * f[i][2];
    if (mask[i] & asleep_bit) {
      const bool by_zone = zone[i] != 0.0;
      if (!by_zone && f2 <= wake2) continue;
      counts[by_zone ? 0 : 1] += 1.0;
      if (change) mask[i] = (mask[i] & ~asleep_bit) | awake_bit;
    } else {
      const double speed2 = v[i][0] * v[i][0] + v[i][1] * v[i][1] + v[i][2] * v[i][2];
      const double spin2 = radius[i] * radius[i] * (omega[i][0] * omega[i][0] + omega[i][1] * omega[i][1] +
                                                    omega[i][2] * omega[i][2]);
      const bool at_rest = zone[i] == 0.0 && f2 <= wake2 && speed2 < rest2 && spin2 < rest2;
      if (!change) {
        if (!at_rest) rest_since[i] = -1.0;
        else if (rest_since[i] < 0.0) rest_since[i] = now;
      }
      if (!at_rest || rest_since[i] < 0.0 || now - rest_since[i] < rest_for) continue;
      counts[2] += 1.0;
      if (!change) continue;
      mask[i] = (mask[i] & ~awake_bit) | asleep_bit;
      rest_since[i] = -1.0;
      for (int d = 0; d < 3; ++d) v[i][d] = omega[i][d] = 0.0;
    }
  }
  MPI_Allreduce(counts, all, 3, MPI_DOUBLE, MPI_SUM, world);
  if (change) {
    woken_by_zone += all[0];
    woken_by_load += all[1];
    put_to_sleep += all[2];
  }
  if (to_wake) *to_wake = static_cast<int>(all[0] + all[1]);
  if (to_sleep) *to_sleep = static_cast<int>(all[2]);
}

/* ---- per-atom step since rest: grow, copy, migrate, restart ------------ */

void FixActiveZone::grow_arrays(int nmax)
{
  memory->grow(rest_since, nmax, "active/zone:rest_since");
}

void FixActiveZone::copy_arrays(int i, int j, int)
{
  rest_since[j] = rest_since[i];
}

void FixActiveZone::set_arrays(int i)
{
  rest_since[i] = -1.0;
}

int FixActiveZone::pack_exchange(int i, double *buf)
{
  buf[0] = rest_since[i];
  return 1;
}

int FixActiveZone::unpack_exchange(int nlocal, double *buf)
{
  rest_since[nlocal] = buf[0];
  return 1;
}

int FixActiveZone::pack_restart(int i, double *buf)
{
  buf[0] = 2;
  buf[1] = rest_since[i];
  return 2;
}

void FixActiveZone::unpack_restart(int nlocal, int nth)
{
  double **extra = atom->extra;
  int m = 0;
  for (int i = 0; i < nth; ++i) m += static_cast<int>(extra[nlocal][m]);
  rest_since[nlocal] = extra[nlocal][m + 1];
}

int FixActiveZone::size_restart(int)
{
  return 2;
}

int FixActiveZone::maxsize_restart()
{
  return 2;
}

double FixActiveZone::memory_usage()
{
  return static_cast<double>(atom->nmax) * sizeof(double);
}

// A rebuild due at the step after the restart (a check found atoms to change) happens in
// the resumed run as it would have in the uninterrupted one, and sleepers are forced in as
// often.
void FixActiveZone::write_restart(FILE *fp)
{
  if (comm->me != 0) return;
  const double state[2] = {static_cast<double>(next_reneighbor), static_cast<double>(last_sleep_build)};
  const int size = sizeof(state);
  fwrite(&size, sizeof(int), 1, fp);
  fwrite(state, sizeof(double), 2, fp);
}

void FixActiveZone::restart(char *buf)
{
  const double *state = reinterpret_cast<double *>(buf);
  next_reneighbor = static_cast<bigint>(state[0]);
  last_sleep_build = static_cast<bigint>(state[1]);
}

void FixActiveZone::post_run()
{
  const double asleep = compute_vector(0);
  if (comm->me != 0) return;
  char msg[400];
  snprintf(msg, sizeof(msg), "Fix active/zone: %.0f atoms asleep at the end; this run woke %.0f by the zone and %.0f "
           "by load, put %.0f to sleep, and forced %.0f rebuilds of the neighbour lists\n", asleep,
           woken_by_zone, woken_by_load, put_to_sleep, forced_builds);
  if (screen) fputs(msg, screen);
  if (logfile) fputs(msg, logfile);
}

// 1: atoms asleep now; totals of this run: 2 woken by the zone, 3 woken by load, 4 put to sleep,
// 5 rebuilds forced
double FixActiveZone::compute_vector(int n)
{
  if (n == 0) {
    int *mask = atom->mask;
    double mine = 0.0, all;
    for (int i = 0; i < atom->nlocal; ++i) mine += (mask[i] & groupbit) && (mask[i] & asleep_bit);
    MPI_Allreduce(&mine, &all, 1, MPI_DOUBLE, MPI_SUM, world);
    return all;
  }
  return n == 1 ? woken_by_zone : n == 2 ? woken_by_load : n == 3 ? put_to_sleep : forced_builds;
}
