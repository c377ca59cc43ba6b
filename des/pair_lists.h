// Extra neighbour lists for modules (electrostatics): the DEM's own list holds contact-range
// pairs only, while a pair force with a cut-off of a few diameters needs every pair within that
// range. A module asks for a range once (tfx_pair_list_open) and reads the list every substep
// (tfx_pair_list_get); the list is rebuilt only when a particle moved more than half its skin
// or particle indices changed (re-sort, removal), so reading it is free most substeps.
//
// These lists never re-sort the particles (the DEM list owns the order) and carry no payloads.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "des/neighbor_list.h"
#include "des/particle_store.h"

namespace tribofix::des {

class PairLists {
 public:
  // skin: rebuild margin (m) added to every requested range; > 0.
  explicit PairLists(double skin) : skin_(skin) {}

  // A list of every pair with |x_i - x_j| < r_i + r_j + range (range >= 0, m). Returns its handle.
  int open(double range);
  std::size_t count() const { return lists_.size(); }

  // Brings list `handle` up to date with the current particles (rebuilds if needed).
  const NeighborList& get(int handle, ParticleStore& store, const SearchBox& box);

 private:
  struct Entry {
    double range = 0.0;
    std::unique_ptr<NeighborList> list;
    std::uint64_t generation = 0;
    bool built = false;
  };
  double skin_;
  std::vector<Entry> lists_;
};

}  // namespace tribofix::des
