// Ghost (halo) cells of a cell field for any ownership map, block or METIS (design.md §6: fluid
// halos are exchanged before each stencil).
//
// The local numbering of a rank: its owned cells first, in increasing global id, then its ghost
// cells, grouped by owner rank (increasing) and within a group in increasing global id. Ghost
// cells are the foreign cells within the stencil of an owned cell: Faces = within `layers` face
// steps (|di|+|dj|+|dk| <= layers, what a 7-point stencil of width layers needs), Box = within
// the (2 layers + 1)^3 cube (edges and corners too: interpolation, particle deposition). The
// grid is not periodic. Because both stencils are symmetric, what rank a sends to rank b is
// exactly what b expects from a, so the lists are built once per map without any message.
// exchange() posts one MPI_Irecv and one MPI_Isend per neighbour rank (in rank order) on a
// duplicate of the communicator, so it never mixes with other traffic.
#pragma once

#include <mpi.h>

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "model/parallel/ownership_map.h"

namespace tribofix::parallel {

enum class Stencil { Faces, Box };

class HaloExchange {
 public:
  // Collective over comm (duplicates it); map.ranks() must equal the size of comm.
  HaloExchange(MPI_Comm comm, const OwnershipMap& map, int layers, Stencil stencil = Stencil::Box);
  ~HaloExchange();
  HaloExchange(const HaloExchange&) = delete;
  HaloExchange& operator=(const HaloExchange&) = delete;

  std::size_t owned_count() const { return owned_.size(); }
  std::size_t ghost_count() const { return ghosts_.size(); }
  std::size_t local_count() const { return owned_.size() + ghosts_.size(); }
  std::span<const std::size_t> owned_cells() const { return owned_; }
  std::span<const std::size_t> ghost_cells() const { return ghosts_; }
  // Local index of a global cell id, or -1 when the cell is neither owned nor a ghost here.
  std::int64_t local_index(std::size_t global) const { return local_of_[global]; }
  // Ranks this rank exchanges with (increasing).
  std::span<const int> neighbours() const { return neighbours_; }
  int layers() const { return layers_; }

  // Fills the ghost entries of field (local_count() x components values, cell-major: the
  // components of local cell l at [l components, (l+1) components)) from their owners.
  // Collective over the communicator.
  void exchange(std::span<double> field, int components = 1) const;
  // The reverse: every ghost entry is sent to its owner and added to the owned entry (particle
  // deposition onto cells near a rank boundary); contributions are added in rank order, so the
  // sums are the same in every run. Ghost entries keep their values. Collective.
  void reverse_add(std::span<double> field, int components = 1) const;

 private:
  struct Link {
    int rank = 0;
    std::vector<std::size_t> send;  // local indices of owned cells to send, increasing global id
    std::size_t recv_offset = 0;    // first local index of this rank's ghosts
    std::size_t recv_count = 0;
  };

  MPI_Comm comm_ = MPI_COMM_NULL;
  int layers_ = 1;
  std::vector<std::size_t> owned_;
  std::vector<std::size_t> ghosts_;
  std::vector<std::int64_t> local_of_;
  std::vector<int> neighbours_;
  std::vector<Link> links_;
  mutable std::vector<std::vector<double>> send_buffers_;
};

}  // namespace tribofix::parallel
