// Charge carried by the walls (tribocharging puts it there, the long-range field reads it):
// each DEM wall is divided into cells of the case's grid (IMAX/JMAX/KMAX over the box; one cell
// per face without a grid), and a deposit goes to the cell under the contact point. Saved in the
// restart as a part of the particle section ("wall_charge"), so a continued run keeps it.
#pragma once

#include <array>
#include <algorithm>
#include <cstddef>
#include <span>
#include <vector>

#include "des/domain.h"
#include "model/io/restart_section.h"

namespace tribofix::des {

class WallCharges final : public tribofix::io::RestartSection {
 public:
  // cells: grid cells along x, y, z (>= 1 each). After a restart read, keeps the restored charges;
  // false when their count does not fit these walls (the walls or the grid changed).
  bool configure(const Domain& domain, std::array<int, 3> cells);

  // Adds charge (C) to the cell of wall `number` under point; false when there is no such wall.
  bool deposit(int number, const double point[3], double charge);
  double total() const;
  // Several ranks: deposits go to a per-rank buffer until merge(sum_over_ranks) adds every rank's
  // (sum_over_ranks replaces the buffer by its sum over the ranks, the same bits on every rank),
  // so the field is the same on every rank after each merge. Collective; off on one rank.
  void set_deferred(bool deferred);
  template <class SumOverRanks>
  void merge(SumOverRanks&& sum_over_ranks) {
    if (!deferred_) return;
    sum_over_ranks(std::span<double>(pending_));
    for (std::size_t c = 0; c < charge_.size(); ++c) charge_[c] += pending_[c];
    std::fill(pending_.begin(), pending_.end(), 0.0);
  }
  std::size_t cell_count() const { return charge_.size(); }
  const std::vector<double>& centres() const { return centres_; }  // 3 per cell, on the wall plane
  const std::vector<double>& charges() const { return charge_; }

  const char* name() const override { return "wall_charge"; }
  void write(hid_t group) const override;
  void read(hid_t group) override;

 private:
  struct Face {
    int number = 0;
    int axis = 0;
    std::size_t first = 0;              // index of its first cell
    std::array<int, 2> cells{1, 1};     // along the in-plane axes (axis+1)%3, (axis+2)%3
    std::array<double, 2> lo{}, width{};
  };
  std::vector<Face> faces_;
  std::vector<double> centres_;
  std::vector<double> charge_;
  std::vector<double> restored_;
  std::vector<double> pending_;  // deferred: this rank's deposits since the last merge
  bool deferred_ = false;
  bool has_restored_ = false;
};

}  // namespace tribofix::des
