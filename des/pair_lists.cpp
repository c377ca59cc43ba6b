#include "des/pair_lists.h"

#include <stdexcept>

namespace tribofix::des {

int PairLists::open(double range) {
  if (!(range >= 0.0) || !(range < 1e300)) throw std::invalid_argument("pair list range must be finite and >= 0");
  // Same range asked twice (e.g. two force models): one list.
  for (std::size_t h = 0; h < lists_.size(); ++h)
    if (lists_[h].range == range) return static_cast<int>(h);
  NeighborList::Settings settings;
  settings.skin = range + skin_;
  settings.sort_interval = 0;  // the DEM's list owns the particle order
  settings.rebuild_margin = skin_;
  lists_.push_back({range, std::make_unique<NeighborList>(settings), 0, false});
  return static_cast<int>(lists_.size() - 1);
}

const NeighborList& PairLists::get(int handle, ParticleStore& store, const SearchBox& box) {
  if (handle < 0 || static_cast<std::size_t>(handle) >= lists_.size()) throw std::out_of_range("no such pair list");
  Entry& e = lists_[static_cast<std::size_t>(handle)];
  if (!e.built || e.generation != store.layout_generation()) {
    e.list->build(store, box);
    e.built = true;
  } else {
    e.list->update(store, box, 0);  // rebuilds when a particle moved half the margin
  }
  e.generation = store.layout_generation();
  return *e.list;
}

}  // namespace tribofix::des
