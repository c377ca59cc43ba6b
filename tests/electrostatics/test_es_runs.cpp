// The electrostatics modules in real runs of the executable: a settling bed that charges against
// the walls with every force model on, its monitor columns, and a continued run that is
// bit-identical to the uninterrupted one (charges, held forces, wall charge, module state).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "cli/cli_support.h"
#include "support/charging_bed.h"
#include "support/restart_arrays.h"

namespace fs = std::filesystem;
using tribofix::testing::particle_arrays;
using tribofix::testing::run_tribofix;
using tribofix::testing::TempDir;

namespace {

const std::string kCase = tribofix::testing::charging_bed("0.012");

// Column `name` of the last row of a monitor CSV.
double last_value(const std::string& csv, const std::string& name) {
  std::istringstream in(csv);
  std::string header, line, last;
  std::getline(in, header);
  while (std::getline(in, line))
    if (!line.empty()) last = line;
  std::vector<std::string> names, values;
  std::string cell;
  for (std::istringstream h(header); std::getline(h, cell, ',');) names.push_back(cell);
  for (std::istringstream v(last); std::getline(v, cell, ',');) values.push_back(cell);
  for (std::size_t k = 0; k < names.size() && k < values.size(); ++k)
    if (names[k] == name) return std::stod(values[k]);
  ADD_FAILURE() << "no monitor column " << name;
  return std::nan("");
}

TEST(EsRuns, ChargingBedWithDipoleLongRangeContinuesBitIdentically) {
  const TempDir whole("es_restart_whole"), split("es_restart_split");
  whole.write("mfix.dat", std::string(kCase) + "TSTOP = 0.04\nRES_DT = 0.02\n");
  split.write("mfix.dat", std::string(kCase) + "TSTOP = 0.02\n");
  for (const auto* dir : {&whole, &split}) {
    const auto r = run_tribofix(dir->path(), {"-l", "WARNING"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  const auto more = run_tribofix(split.path(), {"RUN_TYPE=RESTART_1", "TSTOP=0.04", "-l", "WARNING"});
  ASSERT_EQ(more.exit_code, 0) << more.err;
  for (const char* group : {"particles", "modules"}) {
    const auto a = particle_arrays(whole.path() / "BED_RES.h5", group);
    const auto b = particle_arrays(split.path() / "BED_RES.h5", group);
    ASSERT_FALSE(a.empty()) << group;
    ASSERT_EQ(a.size(), b.size()) << group;
    for (std::size_t k = 0; k < a.size(); ++k) {
      EXPECT_EQ(a[k].first, b[k].first);
      EXPECT_TRUE(a[k].second == b[k].second) << a[k].first << " differs";
    }
  }
  const std::string monitor = tribofix::testing::read_file(whole.path() / "BED_monitor.csv");
  EXPECT_EQ(monitor, tribofix::testing::read_file(split.path() / "BED_monitor.csv"));
  // The particles charged negative against the lower-work-function walls, the walls positive,
  // and nothing was lost: particle + wall charge = 0 to round-off.
  const double particles = last_value(monitor, "charge_particles_total");
  const double wall = last_value(monitor, "charge_wall_total");
  EXPECT_LT(particles, 0.0);
  EXPECT_NEAR(particles + wall, 0.0, 1e-12 * std::fabs(particles));
  EXPECT_GT(last_value(monitor, "fes_over_weight_mean"), 0.0);
  EXPECT_GT(last_value(monitor, "fes_lr_mean"), 0.0);
  EXPECT_GT(last_value(monitor, "fes_sr_mean"), 0.0);
}

TEST(EsRuns, NoneSelectedAddsNoColumnsAndNoMonitors) {
  const TempDir dir("es_none");
  std::string plain = kCase;
  plain = plain.substr(0, plain.find("DES_TRIBOCHARGING"));
  dir.write("mfix.dat", plain + "TSTOP = 0.004\n");
  const auto r = run_tribofix(dir.path(), {"-l", "WARNING"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string monitor = tribofix::testing::read_file(dir.path() / "BED_monitor.csv");
  EXPECT_EQ(monitor.find("charge"), std::string::npos);
  for (const auto& [name, bytes] : particle_arrays(dir.path() / "BED_RES.h5"))
    if (name.rfind("/particles/real/", 0) == 0) {
      EXPECT_EQ(name.find("charge"), std::string::npos) << name;
    }
}

}  // namespace
