// decomposition: how evenly Cartesian blocks and METIS split a settled bed among 2 and 4 ranks
// (README.md). The bed: N particles (default 10^5) in a 0.16 x 0.64 x 0.16 m column of 16 x 64
// x 16 cells, 90 % of them packed into the bottom quarter (a dense bed) and 10 % spread over the
// rest (the dilute freeboard), positions drawn from a seeded generator; only the particle count
// per cell matters here. Per layout: particles per rank max/mean (the DEM's imbalance), fluid
// cells per rank max/mean (the gas solver's), and the cut faces (cell faces between two ranks,
// the halo traffic of a one-layer exchange).
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "model/parallel/load_balance.h"
#include "model/parallel/metis_partition.h"
#include "model/parallel/ownership_map.h"

#ifndef TRIBOFIX_BENCH_RESULTS_DIR
#define TRIBOFIX_BENCH_RESULTS_DIR "bench/results"
#endif

namespace {

using tribofix::parallel::OwnershipMap;

struct Row {
  int parts = 0;
  std::string layout;
  double particle_imbalance = 0.0;
  double fluid_imbalance = 0.0;
  long long max_particles = 0;
  long long cut_faces = 0;
  double seconds = 0.0;
};

long long cut_faces(const OwnershipMap& map) {
  const auto n = map.cells();
  long long cut = 0;
  for (int k = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j)
      for (int i = 0; i < n[0]; ++i) {
        const int o = map.owner(i, j, k);
        if (i + 1 < n[0] && map.owner(i + 1, j, k) != o) ++cut;
        if (j + 1 < n[1] && map.owner(i, j + 1, k) != o) ++cut;
        if (k + 1 < n[2] && map.owner(i, j, k + 1) != o) ++cut;
      }
  return cut;
}

}  // namespace

int main(int argc, char** argv) {
  long particles = 100000;
  unsigned seed = 12345;
  bool write = true;
  std::string output_dir = TRIBOFIX_BENCH_RESULTS_DIR;
  for (int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    if (arg == "--particles" && a + 1 < argc) particles = std::atol(argv[++a]);
    else if (arg == "--seed" && a + 1 < argc) seed = static_cast<unsigned>(std::atol(argv[++a]));
    else if (arg == "--no-write") write = false;
    else if (arg == "--output-dir" && a + 1 < argc) output_dir = argv[++a];
    else {
      std::cerr << "usage: decomposition [--particles N] [--seed S] [--no-write] [--output-dir DIR]\n";
      return arg == "--help" ? 0 : 2;
    }
  }
  const std::array<int, 3> cells{16, 64, 16};
  const double lx = 0.16, ly = 0.64, lz = 0.16;
  const std::size_t ncells = static_cast<std::size_t>(cells[0]) * cells[1] * cells[2];
  std::vector<std::int64_t> per_cell(ncells, 0), fluid(ncells, 1);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (long p = 0; p < particles; ++p) {
    const double x = lx * u(rng), z = lz * u(rng);
    const double y = (u(rng) < 0.9 ? 0.25 * u(rng) : 0.25 + 0.75 * u(rng)) * ly;  // bed + freeboard
    const int i = std::min(cells[0] - 1, static_cast<int>(x / lx * cells[0]));
    const int j = std::min(cells[1] - 1, static_cast<int>(y / ly * cells[1]));
    const int k = std::min(cells[2] - 1, static_cast<int>(z / lz * cells[2]));
    ++per_cell[static_cast<std::size_t>(i + cells[0] * (j + cells[1] * k))];
  }

  std::vector<Row> rows;
  const auto add = [&](int parts, const std::string& layout, const OwnershipMap& map, double seconds) {
    const auto pl = tribofix::parallel::load_report(map, per_cell);
    const auto fl = tribofix::parallel::load_report(map, fluid);
    rows.push_back({parts, layout, pl.imbalance, fl.imbalance, static_cast<long long>(pl.max), cut_faces(map), seconds});
  };
  for (int parts : {2, 4}) {
    add(parts, "CARTESIAN NODESJ=" + std::to_string(parts), OwnershipMap::cartesian(cells, {1, parts, 1}), 0.0);
    if (parts == 2) add(parts, "CARTESIAN NODESI=2", OwnershipMap::cartesian(cells, {2, 1, 1}), 0.0);
    if (parts == 4) add(parts, "CARTESIAN NODESI=2 NODESK=2", OwnershipMap::cartesian(cells, {2, 1, 2}), 0.0);
    const auto t0 = std::chrono::steady_clock::now();
    const std::vector<int> owners = tribofix::parallel::metis_partition(cells, fluid, per_cell, parts);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    add(parts, "METIS (fluid + particles)", OwnershipMap::from_owners(cells, parts, owners), seconds);
    const auto t1 = std::chrono::steady_clock::now();
    const std::vector<int> fluid_only = tribofix::parallel::metis_partition(cells, fluid, {}, parts);
    const double s1 = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
    add(parts, "METIS (fluid only)", OwnershipMap::from_owners(cells, parts, fluid_only), s1);
  }

  std::ostringstream md, js;
  md << "# decomposition: load imbalance on a settled bed\n\n"
     << particles << " particles (seed " << seed << ", 90 % in the bottom quarter) in " << cells[0] << " x " << cells[1]
     << " x " << cells[2] << " cells. Imbalance = max/mean per rank (1 = even). Cut faces = cell faces between "
     << "two ranks (one-layer halo size). Written by bench/decomposition/run.sh.\n\n"
     << "| ranks | layout | particles max/mean | fluid cells max/mean | max particles on a rank | cut faces | partition time (s) |\n"
     << "|---|---|---|---|---|---|---|\n";
  js << "{\n  \"benchmark\": \"decomposition\",\n  \"particles\": " << particles << ",\n  \"seed\": " << seed
     << ",\n  \"cells\": [" << cells[0] << ", " << cells[1] << ", " << cells[2] << "],\n  \"rows\": [\n";
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const Row& row = rows[r];
    char line[512];
    std::snprintf(line, sizeof line, "| %d | %s | %.4f | %.4f | %lld | %lld | %.4f |\n", row.parts, row.layout.c_str(),
                  row.particle_imbalance, row.fluid_imbalance, row.max_particles, row.cut_faces, row.seconds);
    md << line;
    std::snprintf(line, sizeof line,
                  "    {\"ranks\": %d, \"layout\": \"%s\", \"particle_imbalance\": %.6f, \"fluid_imbalance\": %.6f, "
                  "\"max_particles\": %lld, \"cut_faces\": %lld, \"partition_seconds\": %.6f}%s\n",
                  row.parts, row.layout.c_str(), row.particle_imbalance, row.fluid_imbalance, row.max_particles,
                  row.cut_faces, row.seconds, r + 1 < rows.size() ? "," : "");
    js << line;
  }
  js << "  ]\n}\n";
  std::cout << md.str();
  if (write) {
    std::filesystem::create_directories(output_dir);
    const std::string stem = output_dir + "/decomposition";
    std::ofstream(stem + ".md") << md.str();
    std::ofstream(stem + ".json") << js.str();
    std::cout << "wrote " << stem << ".{md,json}\n";
  }
  return 0;
}
