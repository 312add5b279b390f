#include "register_styles.h"

#include <map>
#include <string>

#include "lammps.h"
#include "modify.h"
#include "style_ice_fix.h"
#include "style_ice_compute.h"

using namespace LAMMPS_NS;

namespace {

typedef Fix *(*FixCreator)(LAMMPS *, int, char **);
typedef Compute *(*ComputeCreator)(LAMMPS *, int, int, char **);
typedef std::map<std::string, FixCreator> *Modify::*FixMapMember;
typedef std::map<std::string, ComputeCreator> *Modify::*ComputeMapMember;

// Modify keeps its style tables private. An explicit template instantiation may
// name a private member ([temp.explicit]/12); the friend function it defines
// hands the member pointer out without touching the library's headers or layout.
template <class Tag, typename Tag::type member> struct PrivateMember {
  friend typename Tag::type get(Tag) { return member; }
};
struct FixTable { typedef FixMapMember type; friend type get(FixTable); };
struct ComputeTable { typedef ComputeMapMember type; friend type get(ComputeTable); };
template struct PrivateMember<FixTable, &Modify::fix_map>;
template struct PrivateMember<ComputeTable, &Modify::compute_map>;

template <class T> Fix *create_fix(LAMMPS *lmp, int narg, char **arg) { return new T(lmp, narg, arg); }
template <class T> Compute *create_compute(LAMMPS *lmp, int iarg, int narg, char **arg)
{
  return new T(lmp, iarg, narg, arg);
}

}

void IceFoam::register_styles(LAMMPS *lmp)
{
  std::map<std::string, FixCreator> &fixes = *(lmp->modify->*get(FixTable()));
  std::map<std::string, ComputeCreator> &computes = *(lmp->modify->*get(ComputeTable()));
#define FIX_CLASS
#define FixStyle(key, Class) fixes[#key] = &create_fix<Class>;
#include "style_ice_fix.h"
#undef FixStyle
#undef FIX_CLASS
#define COMPUTE_CLASS
#define ComputeStyle(key, Class) computes[#key] = &create_compute<Class>;
#include "style_ice_compute.h"
#undef ComputeStyle
#undef COMPUTE_CLASS
}

void IceFoam::print_styles(FILE *out)
{
  std::fprintf(out, "\nStyles added by icefoam-dem (liggghts-ice):\n* Fix styles:");
#define FIX_CLASS
#define FixStyle(key, Class) std::fprintf(out, " %s", #key);
#include "style_ice_fix.h"
#undef FixStyle
#undef FIX_CLASS
  std::fprintf(out, "\n* Compute styles:");
#define COMPUTE_CLASS
#define ComputeStyle(key, Class) std::fprintf(out, " %s", #key);
#include "style_ice_compute.h"
#undef ComputeStyle
#undef COMPUTE_CLASS
  std::fprintf(out, "\n");
}
