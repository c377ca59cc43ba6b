// tribofix: the solver executable. MPI is initialised here (a plain `tribofix` is a singleton
// MPI run); everything else is in the core library.
#include <mpi.h>

#include <iostream>

#include "model/run/command_line.h"

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  int ranks = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &ranks);
  int status = 0;
  if (ranks > 1) {
    // Domain decomposition comes with the parallel issue; until then refuse rather than run
    // the same case N times over the same files.
    int rank = 0;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    if (rank == 0)
      std::cerr << "tribofix: parallel runs (" << ranks << " ranks) are not implemented yet; run with 1 rank\n";
    status = 1;
  } else {
    status = tribofix::run::tribofix_main(argc, argv);
  }
  MPI_Finalize();
  return status;
}
