// liggghts-ice: the LIGGGHTS front end (same options: -in, -var, -log, -screen,
// -echo, -help, input on stdin, mpirun) with icefoam-dem's styles registered.
#include <cstdio>
#include <cstring>

#include <mpi.h>

#include "input.h"
#include "lammps.h"
#include "register_styles.h"

int main(int argc, char **argv)
{
  MPI_Init(&argc, &argv);

  // LIGGGHTS prints its help and exits inside the constructor, before our styles
  // exist, so list ours first.
  for (int i = 1; i < argc; ++i)
    if (!std::strcmp(argv[i], "-h") || !std::strcmp(argv[i], "-help")) {
      int rank = 0;
      MPI_Comm_rank(MPI_COMM_WORLD, &rank);
      if (rank == 0) IceFoam::print_styles(stdout);
    }

  LAMMPS_NS::LAMMPS *lmp = new LAMMPS_NS::LAMMPS(argc, argv, MPI_COMM_WORLD);
  IceFoam::register_styles(lmp);
  lmp->input->file();
  delete lmp;

  MPI_Finalize();
  return 0;
}
