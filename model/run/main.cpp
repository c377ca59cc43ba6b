// tribofix: the solver executable. MPI is initialised here (a plain `tribofix` is a singleton
// MPI run; `mpirun -np N tribofix` runs the supported cases decomposed); everything else is in
// the core library.
#include <mpi.h>

#include <iostream>
#include <string_view>

#include "model/run/command_line.h"

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  int ranks = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &ranks);
  int status = 0;
  // Several ranks: the pure granular DEM runs decomposed (docs/parallel.md); the run loop refuses
  // every other case before work, on all ranks alike. The tools below are one-process commands.
  const std::string_view command = argc > 1 ? std::string_view(argv[1]) : std::string_view();
  if (ranks > 1 && (command == "batch" || command == "build-usr")) {
    int rank = 0;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    if (rank == 0)
      std::cerr << "tribofix " << command << " runs on 1 rank (it starts its own runs); got " << ranks << " ranks\n";
    status = 1;
  } else {
    status = tribofix::run::tribofix_main(argc, argv);
  }
  MPI_Finalize();
  return status;
}
