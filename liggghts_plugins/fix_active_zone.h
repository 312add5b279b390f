/* fix active/zone: ice at rest outside a zone sleeps (not integrated, its bonds with other
   sleepers and its contacts with them skipped) and wakes when the zone reaches it or its
   awake neighbours load it. Documentation: doc/fix_active_zone.txt */

#ifdef FIX_CLASS

FixStyle(active/zone,FixActiveZone)

#else

#ifndef LMP_FIX_ACTIVE_ZONE_H
#define LMP_FIX_ACTIVE_ZONE_H

#include <string>
#include <vector>

#include "fix.h"

namespace LAMMPS_NS {

class FixActiveZone : public Fix {
 public:
  FixActiveZone(class LAMMPS *, int, char **);
  ~FixActiveZone();
  int setmask();
  void init();
  void setup(int);
  void pre_exchange();
  void end_of_step();
  void post_run();
  void write_restart(FILE *);
  void restart(char *);
  double compute_vector(int);
  double memory_usage();
  void grow_arrays(int);
  void copy_arrays(int, int, int);
  void set_arrays(int);
  int pack_exchange(int, double *);
  int unpack_exchange(int, double *);
  int pack_restart(int, double *);
  void unpack_restart(int, int);
  int size_restart(int);
  int maxsize_restart();

 private:
  int awake_bit, asleep_bit;
  std::string zone_name;   // atom-style variable, nonzero where the ice must be awake
  int zone_var;
  double wake_force;       // a sleeper loaded above this by its awake neighbours wakes
  double rest_speed;       // an awake atom outside the zone slower than this ...
  int rest_for;             // ... at every check for rest_for steps falls asleep
  int check_every;          // look for atoms due to change every check_every steps
  int sleep_every;          // atoms due to sleep force a rebuild at most once every sleep_every steps
  bigint last_sleep_build;  // the step of the last rebuild forced for them (-1: none yet)
  std::vector<double> zone;
  double *rest_since;       // per atom: the check since which it is at rest (-1: not at rest)
  double woken_by_zone, woken_by_load, put_to_sleep, forced_builds;  // totals of the run, all ranks

  void check_groups();
  void update_states(bool change, int *to_wake = NULL, int *to_sleep = NULL);
};

}

#endif
#endif
