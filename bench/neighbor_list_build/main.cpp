// Times NeighborList::build (median of several builds) on a dense polydisperse packing whose rows
// are (a) shuffled at random; (b) sorted by another, coarser cell key in x-major order, one layer
// of rows moved first and one layer of copies appended, paired with set_paired_rows(own, true)
// (the shape of the parallel DEM's rows: owned rows sorted by its own key, the rows that are
// ghosts elsewhere first, the ghosts after the owned rows); (c) in the list's own cell order (the
// serial DEM's path); (d) one rank's rows of the reduced Sippola bed at 2 ranks (a model of it:
// the lower half of the settled lattice, the copies of the upper half's particles within one
// cutoff appended). Prints the median wall and thread CPU times and a hash of the CSR arrays, so
// that two builds of the code can be checked to give the same list.
//   neighbor_list_build [n_side=28] [repeats=21]      (n_side 28: 20 384 particles in (a)-(c))
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <numeric>
#include <random>
#include <vector>

#include "des/neighbor_list.h"
#include "des/particle_store.h"

namespace {

using tribofix::des::Int;
using tribofix::des::NeighborList;
using tribofix::des::ParticleStore;
using tribofix::des::Real;
using tribofix::des::SearchBox;

// A jittered simple cubic lattice (n_side^2 x (n_side - 2) sites) at a spacing of 1.0064 d, radii
// uniform in [0.45 d, 0.5 d], jitter +-0.05 d per coordinate: a dense bed with every lattice
// neighbour within the cutoff.
ParticleStore make_bed(int n_side, double d) {
  ParticleStore store;
  const double a = 1.0064 * d;
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> jitter(-0.05 * d, 0.05 * d), radius(0.45 * d, 0.5 * d);
  const int n_z = n_side - 2;
  for (int k = 0; k < n_z; ++k)
    for (int j = 0; j < n_side; ++j)
      for (int i = 0; i < n_side; ++i)
        store.add((i + 0.5) * a + jitter(rng), (j + 0.5) * a + jitter(rng), (k + 0.5) * a + jitter(rng),
                  radius(rng), 2500.0, 1);
  return store;
}

std::uint64_t hash_list(const NeighborList& list) {
  std::uint64_t h = 1469598103934665603ull;
  auto mix = [&](std::uint32_t v) { h = (h ^ v) * 1099511628211ull; };
  for (std::uint32_t v : list.offsets()) mix(v);
  for (std::uint32_t v : list.partners()) mix(v);
  return h;
}

double thread_cpu_ms() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return 1e3 * static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_nsec);
}

// Median wall time of `repeats` builds after two warm-up ones, and the median thread CPU time
// (on shared cores the CPU time is the steadier of the two: it leaves out the time descheduled).
struct Timing {
  double wall_ms, cpu_ms;
};
Timing median_build_ms(NeighborList& list, ParticleStore& store, const SearchBox& box, int repeats) {
  std::vector<double> wall, cpu;
  for (int k = 0; k < repeats + 2; ++k) {
    const auto t0 = std::chrono::steady_clock::now();
    const double c0 = thread_cpu_ms();
    list.build(store, box);
    const double c1 = thread_cpu_ms();
    const auto t1 = std::chrono::steady_clock::now();
    if (k < 2) continue;
    wall.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
    cpu.push_back(c1 - c0);
  }
  auto median = [](std::vector<double>& v) {
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
    return v[v.size() / 2];
  };
  return {median(wall), median(cpu)};
}

}  // namespace

int main(int argc, char** argv) {
  const int n_side = argc > 1 ? std::atoi(argv[1]) : 28;
  const int repeats = argc > 2 ? std::atoi(argv[2]) : 21;
  const double d = 276e-6, skin = 0.1 * d, a = 1.0064 * d;
  const SearchBox box{{0.0, 0.0, 0.0}, {n_side * a, n_side * a, (n_side - 2) * a}};
  const ParticleStore bed = make_bed(n_side, d);
  const std::size_t n = bed.size();
  std::printf("particles %zu, skin %.3g m\n", n, skin);

  for (int order = 0; order < 3; ++order) {
    ParticleStore store = bed;
    std::vector<std::uint32_t> perm(n);
    std::iota(perm.begin(), perm.end(), 0u);
    if (order == 0) std::shuffle(perm.begin(), perm.end(), std::mt19937(11u));
    std::size_t own = n;
    if (order == 1) {
      // Another key: cells of 1.7 times the list's cutoff, x-major. The rows of the lowest cell
      // layer in x come first (the parallel DEM's rows that are ghosts elsewhere), those of the
      // highest layer last as copies of another rank's particles (paired rows, lower id only).
      const double w = 1.7 * (d + skin), top = n_side * a - w;
      const double* x = store.real(Real::X);
      const double* y = store.real(Real::Y);
      const double* z = store.real(Real::Z);
      auto key = [&](std::uint32_t p) {
        const auto c = [&](double v) { return static_cast<std::uint64_t>(std::max(0.0, v / w)); };
        const std::uint64_t group = x[p] < w ? 0 : x[p] < top ? 1 : 2;
        return (group << 60) | (c(x[p]) << 40) | (c(y[p]) << 20) | c(z[p]);
      };
      std::stable_sort(perm.begin(), perm.end(), [&](std::uint32_t p, std::uint32_t q) { return key(p) < key(q); });
      own = static_cast<std::size_t>(std::count_if(perm.begin(), perm.end(), [&](std::uint32_t p) { return x[p] < top; }));
    }
    store.permute(perm);
    NeighborList list({skin, 0, order == 2 ? 1 : 0});
    if (order == 1) list.set_paired_rows(own, true);
    if (order == 2) {
      list.build(store, box);  // sorts into cell order once; the timed builds find it so
      list.set_sort_interval(0);
    }
    const Timing t = median_build_ms(list, store, box, repeats);
    static const char* names[] = {"shuffled", "other cell key", "in cell order"};
    std::printf("%-15s build %7.3f ms wall %7.3f ms cpu (medians of %d)  pairs %zu  hash %016llx", names[order],
                t.wall_ms, t.cpu_ms, repeats, list.pair_count(), static_cast<unsigned long long>(hash_list(list)));
    if (order == 1) std::printf("  (%zu own rows, %zu copies)", own, n - own);
    std::printf("\n");
  }
  {
    // The reduced Sippola column on one of 2 ranks: the domain 10 x 60 x 10 mm (y up), 276 um
    // particles; the copies of the other rank's particles appended after the owned rows, the
    // owned rows in the parallel DEM's order (its own cell key: cells of one cutoff, not the
    // list's coarsened ones; the rows within one cutoff of the other rank first).
    const double dp = 276e-6, sk = 5.52e-5, cutoff = dp + sk;
    const SearchBox column{{0.0, 0.0, 0.0}, {0.010, 0.060, 0.010}};
    // The deck's cubic lattice (spacing of 140 400 particles in 10 x 40 x 10 mm, IC_DES_RAND
    // 0.3) filled from the bottom with the reduced 35 100: a bed about 10 mm high. This rank
    // holds its lower half, the copies are the other rank's particles within one cutoff.
    const double spacing = std::cbrt(0.010 * 0.040 * 0.010 / 140400.0);
    const int side = static_cast<int>(0.010 / spacing);
    const int layers = static_cast<int>(35100 / (side * side));
    const double split = 0.5 * layers * spacing;
    std::mt19937_64 rng(99);
    std::uniform_real_distribution<double> jitter(-0.15 * spacing, 0.15 * spacing);
    ParticleStore store, copy_rows;
    for (int k = 0; k < layers; ++k)
      for (int j = 0; j < side; ++j)
        for (int i = 0; i < side; ++i) {
          const double px = (i + 0.5) * spacing + jitter(rng);
          const double py = (k + 0.5) * spacing + jitter(rng);
          const double pz = (j + 0.5) * spacing + jitter(rng);
          if (py < split)
            store.add(px, py, pz, 0.5 * dp, 2500.0, 1);
          else if (py < split + cutoff)
            copy_rows.add(px, py, pz, 0.5 * dp, 2500.0, 1);
        }
    const std::size_t own = store.size(), copies = copy_rows.size();
    for (std::size_t k = 0; k < copies; ++k)
      store.add(copy_rows.real(Real::X)[k], copy_rows.real(Real::Y)[k], copy_rows.real(Real::Z)[k], 0.5 * dp, 2500.0, 1);
    const double* x = store.real(Real::X);
    const double* y = store.real(Real::Y);
    const double* z = store.real(Real::Z);
    auto key = [&](std::uint32_t p) {
      if (p >= own) return std::uint64_t{1} << 62 | p;  // copies after the owned rows, as received
      const auto c = [&](double v) { return static_cast<std::uint64_t>(v / cutoff); };
      const std::uint64_t exported = y[p] >= split - cutoff ? 0 : 1;
      return exported << 61 | (c(x[p]) + 30 * (c(y[p]) + 181 * c(z[p])));
    };
    std::vector<std::uint32_t> perm(store.size());
    std::iota(perm.begin(), perm.end(), 0u);
    std::stable_sort(perm.begin(), perm.end(), [&](std::uint32_t p, std::uint32_t q) { return key(p) < key(q); });
    store.permute(perm);
    NeighborList list({sk, 0, 0});
    list.set_paired_rows(own, true);
    const Timing t = median_build_ms(list, store, column, repeats);
    std::printf("%-15s build %7.3f ms wall %7.3f ms cpu (medians of %d)  pairs %zu  hash %016llx"
                "  (%zu own rows, %zu copies)\n",
                "sippola rank", t.wall_ms, t.cpu_ms, repeats, list.pair_count(),
                static_cast<unsigned long long>(hash_list(list)), own, copies);
  }
  return 0;
}
