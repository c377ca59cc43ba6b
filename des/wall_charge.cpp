#include "des/wall_charge.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "des/io/particle_restart.h"

namespace tribofix::des {

bool WallCharges::configure(const Domain& domain, std::array<int, 3> cells) {
  faces_.clear();
  centres_.clear();
  for (const Wall& wall : domain.walls) {
    Face face;
    face.number = wall.number;
    face.axis = wall.axis;
    face.first = centres_.size() / 3;
    for (std::size_t k = 0; k < 2; ++k) {
      const std::size_t a = static_cast<std::size_t>((wall.axis + 1 + static_cast<int>(k)) % 3);
      face.cells[k] = std::max(1, cells[a]);
      face.lo[k] = domain.lo[a];
      face.width[k] = (domain.hi[a] - domain.lo[a]) / face.cells[k];
    }
    for (int v = 0; v < face.cells[1]; ++v)
      for (int u = 0; u < face.cells[0]; ++u) {
        double centre[3];
        centre[wall.axis] = wall.position;
        centre[(wall.axis + 1) % 3] = face.lo[0] + (u + 0.5) * face.width[0];
        centre[(wall.axis + 2) % 3] = face.lo[1] + (v + 0.5) * face.width[1];
        centres_.insert(centres_.end(), centre, centre + 3);
      }
    faces_.push_back(face);
  }
  charge_.assign(centres_.size() / 3, 0.0);
  pending_.assign(charge_.size(), 0.0);
  if (has_restored_) {
    if (restored_.size() != charge_.size()) return false;
    charge_ = restored_;
  }
  return true;
}

bool WallCharges::deposit(int number, const double point[3], double charge) {
  for (const Face& face : faces_) {
    if (face.number != number) continue;
    int index[2];
    for (std::size_t k = 0; k < 2; ++k) {
      const double coordinate = point[(face.axis + 1 + static_cast<int>(k)) % 3];
      const double cell = std::floor((coordinate - face.lo[k]) / face.width[k]);
      index[k] = std::clamp(std::isfinite(cell) ? static_cast<int>(std::clamp(cell, -1.0, 1e9)) : 0, 0,
                            face.cells[k] - 1);
    }
    const std::size_t cell = face.first + static_cast<std::size_t>(index[1]) * static_cast<std::size_t>(face.cells[0]) +
                             static_cast<std::size_t>(index[0]);
    (deferred_ ? pending_ : charge_)[cell] += charge;
    return true;
  }
  return false;
}

void WallCharges::set_deferred(bool deferred) {
  deferred_ = deferred;
  pending_.assign(charge_.size(), 0.0);
}

double WallCharges::total() const { return std::accumulate(charge_.begin(), charge_.end(), 0.0); }

void WallCharges::write(hid_t group) const {
  io::write_restart_array(group, "charge", std::span<const double>(charge_));
}

void WallCharges::read(hid_t group) {
  restored_ = io::read_restart_doubles(group, "charge");
  has_restored_ = true;
}

}  // namespace tribofix::des
