#ifndef ICE_REGISTER_STYLES_H
#define ICE_REGISTER_STYLES_H

#include <cstdio>

namespace LAMMPS_NS { class LAMMPS; }

namespace IceFoam {

// Adds this project's fix and compute styles to the style tables of a LIGGGHTS
// instance, so input scripts use them like built-in styles (restart included).
void register_styles(LAMMPS_NS::LAMMPS *lmp);

// Writes the names of this project's styles, one kind per line.
void print_styles(FILE *out);

}

#endif
