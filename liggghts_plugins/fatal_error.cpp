// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 icefoam-dem contributors
#include "fatal_error.h"

#include <cstdio>
#include <vector>

#include "error.h"
#include "lammps.h"
#include "mpi.h"

namespace IceError {

void all(LAMMPS_NS::LAMMPS *lmp, const char *file, int line, const std::string &msg)
{
  int me;
  MPI_Comm_rank(lmp->world, &me);
  if (me == 0) {
    std::fprintf(stderr, "ERROR: %s (%s:%d)\n", msg.c_str(), file, line);
    std::fflush(stderr);
  }
  lmp->error->all(file, line, msg.c_str());
  // Error::all exits
}

void one(LAMMPS_NS::LAMMPS *lmp, const char *file, int line, const std::string &msg)
{
  int me;
  MPI_Comm_rank(lmp->world, &me);
  std::fprintf(stderr, "ERROR on proc %d: %s (%s:%d)\n", me, msg.c_str(), file, line);
  std::fflush(stderr);
  if (lmp->logfile) {
    std::fprintf(lmp->logfile, "ERROR on proc %d: %s (%s:%d)\n", me, msg.c_str(), file, line);
    std::fflush(lmp->logfile);
  }
  if (lmp->screen) std::fflush(lmp->screen);
  lmp->error->one(file, line, msg.c_str());  // prints to screen, then MPI_Abort
}

std::string first_of_ranks(LAMMPS_NS::LAMMPS *lmp, const std::string &msg)
{
  int me, nprocs;
  MPI_Comm_rank(lmp->world, &me);
  MPI_Comm_size(lmp->world, &nprocs);
  int mine = msg.empty() ? nprocs : me, first;
  MPI_Allreduce(&mine, &first, 1, MPI_INT, MPI_MIN, lmp->world);
  if (first == nprocs) return std::string();
  int n = me == first ? static_cast<int>(msg.size()) : 0;
  MPI_Bcast(&n, 1, MPI_INT, first, lmp->world);
  std::vector<char> buf(msg.begin(), msg.end());
  buf.resize(n);
  MPI_Bcast(buf.data(), n, MPI_CHAR, first, lmp->world);
  return std::string(buf.begin(), buf.end());
}

}  // namespace IceError
