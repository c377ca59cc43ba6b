// The gas solve distributed over MPI ranks in slabs (issue 7 item 2; docs/parallel.md "The gas
// solve on N ranks"). The slab axis is the slowest grid index of the active axes (k in 3-D, j in
// 2-D), so a rank's layers [first_layer, end_layer) are one contiguous range of rows of every
// cell and face field (i fastest), and the 7-point stencil reaches into the neighbouring ranks
// only through one layer below and one above. Layers are split as evenly as the count allows
// (the gas cost per cell is uniform; the particles have their own map).
//
// The fields stay whole on every rank (the coupling, the outputs and the restart read them as
// before): each rank assembles and solves its own rows, and gather() brings every rank's rows to
// every rank after each solve. Every reduction is made the same on every rank: sum() gathers the
// parts and adds them in rank order, so all ranks take the same convergence decisions (a rank
// stopping its Krylov loop one iteration before another would wait forever for a halo).
#pragma once

#include <mpi.h>

#include <cstddef>
#include <span>
#include <utility>
#include <vector>

namespace tribofix::fluid {

class SlabPartition {
 public:
  // Collective over comm (works on a duplicate). layers: the cell count along the slab axis;
  // it must be at least the rank count (std::invalid_argument otherwise).
  SlabPartition(MPI_Comm comm, int slab_axis, int layers);
  ~SlabPartition();
  SlabPartition(const SlabPartition&) = delete;
  SlabPartition& operator=(const SlabPartition&) = delete;

  MPI_Comm comm() const { return comm_; }
  int rank() const { return rank_; }
  int ranks() const { return size_; }
  int slab_axis() const { return slab_axis_; }
  int layers() const { return layers_; }
  // Cell layers of rank r: [first_layer(r), end_layer(r)).
  int first_layer(int r) const;
  int end_layer(int r) const;

  // Rank r's rows of a field with `plane` rows per layer and `field_layers` layers along the slab
  // axis (the cell count, or one more for the faces normal to it: the last rank takes the top face
  // layer).
  std::pair<std::size_t, std::size_t> rows(int r, std::size_t plane, int field_layers) const;

  // Collective: values[i] = the sum over the ranks, added in rank order, the same bits everywhere.
  void sum(std::span<double> values) const;
  double sum(double value) const;

  // Collective: every rank's rows of field (whole-grid length plane x field_layers) to every rank.
  void gather(std::span<double> field, std::size_t plane, int field_layers) const;

  // Collective: local holds [one ghost layer below | this rank's rows | one ghost layer above] of a
  // field with `plane` rows per layer; fills the two ghost layers from the neighbouring ranks
  // (zeros where there is none: the box edge).
  void exchange_halo(std::span<double> local, std::size_t plane) const;

 private:
  MPI_Comm comm_ = MPI_COMM_NULL;
  int rank_ = 0, size_ = 1, slab_axis_ = 2, layers_ = 1;
  mutable std::vector<double> gathered_;
  mutable std::vector<int> counts_, displacements_;
};

}  // namespace tribofix::fluid
