#include "model/run/resource_limits.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <vector>

#include "des/dem_setup.h"
#include "des/particle_input.h"
#include "des/particle_seeding.h"
#include "model/fluid/gas_settings.h"
#include "model/input/validation.h"

namespace tribofix::run {
namespace {

namespace fs = std::filesystem;
constexpr double kGiB = 1024.0 * 1024.0 * 1024.0;

std::optional<double> read_limit(const char* path) {
  std::ifstream in(path);
  std::string text;
  if (!(in >> text) || text == "max") return std::nullopt;
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  if (end == text.c_str() || !(value > 0.0)) return std::nullopt;
  return value;
}

std::string gib(double bytes) {
  char buffer[64];
  const double g = bytes / kGiB;
  if (g >= 10.0) std::snprintf(buffer, sizeof buffer, "%.0f", g);
  else std::snprintf(buffer, sizeof buffer, "%.2g", g);
  return buffer;
}

std::string count_text(double n) {
  char buffer[64];
  if (n < 1e6) std::snprintf(buffer, sizeof buffer, "%.0f", n);
  else std::snprintf(buffer, sizeof buffer, "%.3g", n);
  return buffer;
}

// Rows of a particle file, counted without keeping them: its line ends minus the header lines
// (a Version 2.0 .dat has 34, a .csv 1).
double particle_file_rows(const fs::path& file) {
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> in(std::fopen(file.c_str(), "rb"), &std::fclose);
  if (!in) return 0.0;
  std::vector<char> buffer(1 << 20);
  double lines = 0.0;
  bool version2 = false;
  bool first = true;
  std::size_t got = 0;
  while ((got = std::fread(buffer.data(), 1, buffer.size(), in.get())) > 0) {
    if (first) version2 = std::string_view(buffer.data(), std::min<std::size_t>(got, 16)).find("Version 2") == 0;
    first = false;
    lines += static_cast<double>(std::count(buffer.data(), buffer.data() + got, '\n'));
  }
  const double header = file.extension() == ".csv" ? 1.0 : (version2 ? 34.0 : 0.0);
  return std::max(0.0, lines - header);
}

struct Need {
  double bytes = 0.0;
  input::SourceLocation where;
  std::string keyword;
  std::string what;  // "1.0E+12 cells ...", for the message
};

}  // namespace

std::optional<double> machine_memory_bytes() {
  const long pages = ::sysconf(_SC_PHYS_PAGES);
  const long page = ::sysconf(_SC_PAGE_SIZE);
  std::optional<double> bytes;
  if (pages > 0 && page > 0) bytes = static_cast<double>(pages) * static_cast<double>(page);
  for (const char* limit : {"/sys/fs/cgroup/memory.max", "/sys/fs/cgroup/memory/memory.limit_in_bytes"}) {
    const std::optional<double> cgroup = read_limit(limit);
    if (cgroup && (!bytes || *cgroup < *bytes)) bytes = cgroup;
  }
  return bytes;
}

bool grid_fits_in_memory(const input::Deck& deck) {
  // Only the grid part matters here: the particles are not built by any check.
  const std::optional<double> machine = machine_memory_bytes();
  if (!machine || !fluid::gas_requested(deck)) return true;
  double cells = 1.0;
  const char* names[3] = {"IMAX", "JMAX", "KMAX"};
  for (int a = 0; a < 3; ++a) {
    if (a == 2 && deck.logical("NO_K")) continue;
    if (deck.registry().find(names[a]) && deck.defined(names[a]) && deck.integer(names[a]) > 1)
      cells *= static_cast<double>(deck.integer(names[a]));
  }
  return cells * kBytesPerGasCell <= *machine;
}

void validate_resource_limits(const input::Deck& deck, const std::string& input_file, input::Diagnostics& diagnostics,
                              std::optional<double> machine_bytes) {
  if (!machine_bytes) machine_bytes = machine_memory_bytes();
  if (!machine_bytes) return;
  const auto defined_long = [&](const char* name) -> std::optional<long> {
    if (!deck.registry().find(name) || !deck.defined(name)) return std::nullopt;
    return deck.integer(name);
  };

  // ---- the gas grid ----
  Need grid;
  if (fluid::gas_requested(deck)) {
    const char* names[3] = {"IMAX", "JMAX", "KMAX"};
    double cells = 1.0;
    double largest = 0.0;
    std::string product;
    for (int a = 0; a < 3; ++a) {
      if (a == 2 && deck.logical("NO_K")) continue;
      const std::optional<long> n = defined_long(names[a]);
      if (!n || *n < 1) continue;
      cells *= static_cast<double>(*n);
      product += (product.empty() ? "" : " x ") + std::to_string(*n);
      if (static_cast<double>(*n) > largest) {
        largest = static_cast<double>(*n);
        grid.keyword = names[a];
      }
    }
    if (!grid.keyword.empty()) {
      grid.bytes = cells * kBytesPerGasCell;
      grid.where = input::location_of(deck, grid.keyword, input_file);
      grid.what = count_text(cells) + " gas cells (IMAX x JMAX x KMAX = " + product + ") at about " +
                  count_text(kBytesPerGasCell) + " bytes each";
    }
  }

  // ---- the particles ----
  Need particles;
  if (des::dem_requested(deck)) {
    if (deck.registry().find("GENER_PART_CONFIG") && deck.logical("GENER_PART_CONFIG")) {
      input::Diagnostics ignored;  // seeding's own checks report its keyword problems
      double total = 0.0;
      double largest = -1.0;
      for (const des::SeedRegion& region : des::seed_regions_from_deck(deck, input_file, ignored)) {
        for (const des::SeedPhase& phase : region.phases) {
          const double n = static_cast<double>(des::requested_count(region, phase));
          total += n;
          if (n > largest) {
            largest = n;
            particles.keyword = phase.amount_keyword;
            particles.where = phase.amount_where.is_default() ? input::location_of(deck, "GENER_PART_CONFIG", input_file)
                                                              : phase.amount_where;
          }
        }
      }
      particles.what = count_text(total) + " particles seeded in the IC regions";
      particles.bytes = total * kBytesPerParticle;
    } else {
      const fs::path case_dir = fs::path(input_file).parent_path().empty() ? fs::path(".") : fs::path(input_file).parent_path();
      if (const std::optional<fs::path> file = des::find_particle_file(case_dir)) {
        double rows = particle_file_rows(*file);
        const std::optional<long> limit = defined_long("PARTICLES");
        if (limit && *limit >= 0 && static_cast<double>(*limit) < rows) rows = static_cast<double>(*limit);
        particles.bytes = rows * kBytesPerParticle;
        particles.keyword = "PARTICLES";
        particles.where = limit ? input::location_of(deck, "PARTICLES", input_file)
                                : input::SourceLocation{file->filename().string(), 0};
        particles.what = count_text(rows) + " particles of " + file->filename().string();
      }
    }
    if (!particles.keyword.empty()) particles.what += " at about " + count_text(kBytesPerParticle) + " bytes each";
  }

  const std::string machine = " (" + gib(*machine_bytes) + " GiB on this machine)";
  const auto refuse = [&](const Need& need, double bytes, const std::string& what, const std::string& advice) {
    diagnostics.error(need.where, need.keyword,
                      "would need " + gib(bytes) + " GiB" + machine + ": " + what + "; " + advice);
  };
  const bool grid_over = grid.bytes > *machine_bytes;
  const bool particles_over = particles.bytes > *machine_bytes;
  if (grid_over)
    refuse(grid, grid.bytes, grid.what, "expected a grid that fits in memory: lower IMAX, JMAX or KMAX");
  if (particles_over)
    refuse(particles, particles.bytes, particles.what,
           "expected particles that fit in memory: fewer or larger particles, or a smaller region");
  if (!grid_over && !particles_over && grid.bytes + particles.bytes > *machine_bytes) {
    const Need& larger = grid.bytes >= particles.bytes ? grid : particles;
    refuse(larger, grid.bytes + particles.bytes, grid.what + " and " + particles.what,
           "expected a case that fits in memory: a coarser grid or fewer particles");
  }
}

}  // namespace tribofix::run
