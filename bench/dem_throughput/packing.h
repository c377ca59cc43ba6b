// The packings of performance.md §8, scaled to any particle count: spheres of 276 µm on a
// simple cubic lattice in a square cross-section on a bottom wall.
//   dense    36 x 36 x 108 at a = 10 mm / 36 = 1.0064 d, v_rms = 0.05 m/s      (N = 139,968)
//   loose    30 x 30 x 156 at a = 1.208 d, jitter ±0.45 (a - d), v_rms = 0.2 m/s (N = 140,400)
//   contact  the dense lattice with d = 1.001 a: every lattice neighbour overlaps 0.1%, v = 0
// Other sizes keep the spacing and the aspect (n_z = 3 n_side, loose 5.2 n_side), so the density
// is the same. Positions x = (i + 1/2) a, y = (j + 1/2) a, z = (k + 1/2) a + d/2; the box is
// n_side a wide and (n_z + 2) a + d high. Velocities are Gaussian, sigma = v_rms / sqrt(3) per
// component, seed 12345 (std::mt19937_64, so not LAMMPS's random stream).
#pragma once

#include <cstddef>
#include <string>

#include "des/neighbor_list.h"
#include "des/particle_store.h"

namespace tribofix::bench {

enum class Bed { Dense, Loose, Contact };

struct PackingSpec {
  Bed bed = Bed::Dense;
  int n_side = 36;               // lattice sites along x and y
  int n_z = 108;                 // lattice sites along z
  double diameter = 276e-6;      // m
  double spacing = 10e-3 / 36;   // m
  double jitter = 0.0;           // m, uniform ± per coordinate
  double v_rms = 0.05;           // m/s
  double density = 2500.0;       // kg/m^3
  bool shuffle = false;          // random storage order (to measure the cost of losing the sort)

  std::size_t particles() const {
    return static_cast<std::size_t>(n_side) * static_cast<std::size_t>(n_side) * static_cast<std::size_t>(n_z);
  }
  double width() const { return n_side * spacing; }
  double height() const { return (n_z + 2) * spacing + diameter; }
  des::SearchBox box() const { return {{0.0, 0.0, 0.0}, {width(), width(), height()}}; }
};

// The spec of a bed with about `target` particles (the §8 size when target = 140000).
PackingSpec packing_spec(Bed bed, std::size_t target);
const char* bed_name(Bed bed);

des::ParticleStore make_packing(const PackingSpec& spec);

}  // namespace tribofix::bench
