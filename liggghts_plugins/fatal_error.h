// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 icefoam-dem contributors
/* Stopping a run from one of this project's styles so that the message is not lost.
   LIGGGHTS's Error::one prints only to the calling rank's screen (stdout, buffered when
   redirected) and calls MPI_Abort, which kills the ranks before any buffer is flushed,
   and it never reaches the log file (open on rank 0 only): with `mpirun ... -log log.x
   > out 2>&1` the log ends early and out holds only MPI's abort banner. Error::all
   writes screen and log on rank 0 and exits cleanly, but only when every rank calls it.
   Both helpers below also write the message to stderr (unbuffered) and flush. */

#ifndef ICE_FATAL_ERROR_H
#define ICE_FATAL_ERROR_H

#include <string>

namespace LAMMPS_NS { class LAMMPS; }

namespace IceError {

// Collective: every rank calls it with the same message. Rank 0 writes it to stderr,
// then Error::all writes it to screen and log file and ends the run.
void all(LAMMPS_NS::LAMMPS *lmp, const char *file, int line, const std::string &msg);

// One rank: writes "ERROR on proc N: msg" to stderr, to its screen and log file (if it
// has them), flushes them, then Error::one aborts all ranks. Only for errors that other
// ranks cannot be told of; a fix should rather collect its faults and stop with all().
void one(LAMMPS_NS::LAMMPS *lmp, const char *file, int line, const std::string &msg);

// Collective: the message of the lowest rank whose msg is not empty ("" where none is).
std::string first_of_ranks(LAMMPS_NS::LAMMPS *lmp, const std::string &msg);

}  // namespace IceError

#endif
