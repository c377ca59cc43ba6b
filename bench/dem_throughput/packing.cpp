#include "packing.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <vector>

namespace tribofix::bench {

const char* bed_name(Bed bed) {
  switch (bed) {
    case Bed::Dense: return "dense";
    case Bed::Loose: return "loose";
    case Bed::Contact: return "contact";
  }
  return "?";
}

PackingSpec packing_spec(Bed bed, std::size_t target) {
  PackingSpec s;
  s.bed = bed;
  const double d = 276e-6;
  s.diameter = d;
  // n_z = aspect * n_side, N = aspect * n_side^3.
  const double aspect = bed == Bed::Loose ? 156.0 / 30.0 : 3.0;
  s.n_side = std::max(2, static_cast<int>(std::lround(std::cbrt(static_cast<double>(target) / aspect))));
  s.n_z = std::max(2, static_cast<int>(std::lround(aspect * s.n_side)));
  switch (bed) {
    case Bed::Dense:
      s.spacing = 10e-3 / 36;
      s.v_rms = 0.05;
      break;
    case Bed::Loose:
      s.spacing = 1.208 * d;
      s.jitter = 0.45 * (s.spacing - d);
      s.v_rms = 0.2;
      break;
    case Bed::Contact:
      s.spacing = 10e-3 / 36;
      s.diameter = 1.001 * s.spacing;
      s.v_rms = 0.0;
      break;
  }
  return s;
}

des::ParticleStore make_packing(const PackingSpec& spec) {
  des::ParticleStore store;
  store.reserve(spec.particles());
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> jitter(-spec.jitter, spec.jitter);
  const double a = spec.spacing, r = 0.5 * spec.diameter;
  for (int k = 0; k < spec.n_z; ++k)
    for (int j = 0; j < spec.n_side; ++j)
      for (int i = 0; i < spec.n_side; ++i) {
        double x = (i + 0.5) * a, y = (j + 0.5) * a, z = (k + 0.5) * a + r;
        if (spec.jitter > 0.0) {
          x += jitter(rng);
          y += jitter(rng);
          z += jitter(rng);
        }
        store.add(x, y, z, r, spec.density, 1);
      }
  if (spec.v_rms > 0.0) {
    std::normal_distribution<double> gauss(0.0, spec.v_rms / std::sqrt(3.0));
    double* v[3] = {store.real(des::Real::VX), store.real(des::Real::VY), store.real(des::Real::VZ)};
    for (std::size_t p = 0; p < store.size(); ++p)
      for (double* c : v) c[p] = gauss(rng);
  }
  if (spec.shuffle) {
    std::vector<std::uint32_t> order(store.size());
    std::iota(order.begin(), order.end(), 0u);
    std::shuffle(order.begin(), order.end(), rng);
    store.permute(order);
  }
  return store;
}

}  // namespace tribofix::bench
