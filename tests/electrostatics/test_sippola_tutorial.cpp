// tutorials/sippola_column: the flagship case's files pass --check, and a tiny version (10^4
// particles, 2 ms) runs through the batch command over the three models with the tutorial's plot
// script: every scenario folder, the summary and every figure exist and hold finite data, and the
// charging run keeps particle + wall charge at zero to round-off (issue 5).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "cli/cli_support.h"

namespace fs = std::filesystem;

namespace tribofix::testing {
namespace {

const fs::path kTutorial = fs::path(TRIBOFIX_SOURCE_DIR) / "tutorials" / "sippola_column";

TEST(SippolaTutorial, ChecksClean) {
  const Result r = run_tribofix(kTutorial, {"--check", "-f", "mfix.dat"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("DES_ES_MODEL"), std::string::npos);
}

TEST(SippolaTutorial, TinyBatchOfTheThreeModelsWithItsFigures) {
  TempDir dir("sippola_tiny");
  fs::copy_file(kTutorial / "mfix.dat", dir.path() / "mfix.dat");
  const Result r = run_tribofix(dir.path(), {"batch", "-f", "mfix.dat", "--vary", "DES_ES_MODEL=COULOMB,DIPOLE,DIPOLE_LR",
                                             "--jobs", "2", "--no-plots", "IC_DES_NP(2,1)=10000", "TSTOP=0.002",
                                             "RES_DT=0.002", "PART_SNAPSHOT_DT=0.001", "DES_TC_ACCELERATION=50.0"});
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  for (const char* model : {"COULOMB", "DIPOLE", "DIPOLE_LR"}) {
    const fs::path folder = dir.path() / "batch" / (std::string("DES_ES_MODEL=") + model);
    EXPECT_TRUE(fs::exists(folder / "SIPPOLA_monitor.csv")) << folder;
    EXPECT_TRUE(fs::exists(folder / "SIPPOLA_gas_monitor.csv")) << folder;
    EXPECT_TRUE(fs::exists(folder / "SIPPOLA_particles_000002.h5")) << folder;
  }
  EXPECT_TRUE(fs::exists(dir.path() / "batch" / "comparison" / "summary.csv"));
  const std::string command = "/usr/bin/python3 " + shell_quote((kTutorial / "plot_sippola.py").string()) + " " +
                              shell_quote((dir.path() / "batch").string()) + " > " +
                              shell_quote((dir.path() / "plot.out").string()) + " 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0) << read_file(dir.path() / "plot.out");
  for (const char* png : {"charge_vs_time.png", "fes_over_weight.png", "short_vs_long.png", "snapshots.png",
                          "wall_layer.png", "pressure_drop.png"}) {
    const fs::path file = dir.path() / "batch" / "comparison" / png;
    ASSERT_TRUE(fs::exists(file)) << png;
    EXPECT_EQ(read_file(file).substr(1, 3), "PNG") << png;
  }
  // The summary: one row per model, every number finite, charging under way (negative: the
  // particles' work function is above the walls').
  std::ifstream summary(dir.path() / "batch" / "comparison" / "sippola_summary.csv");
  std::string line;
  std::getline(summary, line);
  int rows = 0;
  while (std::getline(summary, line)) {
    ++rows;
    std::istringstream cells(line);
    std::string cell;
    std::getline(cells, cell, ',');  // the model
    int column = 0;
    while (std::getline(cells, cell, ',')) {
      ++column;
      if (column == 7 || column == 9) continue;  // held fractions: need 50 and 10 ms of snapshots
      EXPECT_TRUE(std::isfinite(std::stod(cell))) << line;
      if (column == 2) {
        EXPECT_LT(std::stod(cell), 0.0) << "mean charge: " << line;
      }
    }
  }
  EXPECT_EQ(rows, 3);
  // The claims table: a header, a rule and one row per model, no NaN in the charge, F_es/W and
  // wall-layer columns (the long-/short-range ratio is "-" for the models without a far field).
  std::istringstream claims(read_file(dir.path() / "batch" / "comparison" / "claims.md"));
  std::vector<std::string> claim_rows;
  for (std::string row; std::getline(claims, row);)
    if (!row.empty()) claim_rows.push_back(row);
  ASSERT_EQ(claim_rows.size(), 5u) << read_file(dir.path() / "batch" / "comparison" / "claims.md");
  for (std::size_t k = 2; k < claim_rows.size(); ++k) {
    EXPECT_EQ(claim_rows[k].find("nan"), std::string::npos) << claim_rows[k];
    const bool far = claim_rows[k].rfind("| DIPOLE_LR |", 0) == 0;
    EXPECT_EQ(claim_rows[k].find("| - |") == std::string::npos, far) << claim_rows[k];
  }
  // Charge conservation: what the particles lost, the walls gained (the monitor's last row).
  for (const char* model : {"COULOMB", "DIPOLE", "DIPOLE_LR"}) {
    std::istringstream monitor(read_file(dir.path() / "batch" / (std::string("DES_ES_MODEL=") + model) / "SIPPOLA_monitor.csv"));
    std::string header, row, last;
    std::getline(monitor, header);
    while (std::getline(monitor, row))
      if (!row.empty()) last = row;
    std::vector<std::string> names, values;
    std::string cell;
    for (std::istringstream h(header); std::getline(h, cell, ',');) names.push_back(cell);
    for (std::istringstream v(last); std::getline(v, cell, ',');) values.push_back(cell);
    double particles = std::nan(""), walls = std::nan("");
    for (std::size_t k = 0; k < names.size() && k < values.size(); ++k) {
      if (names[k] == "charge_particles_total") particles = std::stod(values[k]);
      if (names[k] == "charge_wall_total") walls = std::stod(values[k]);
    }
    EXPECT_LT(particles, 0.0) << model;
    EXPECT_NEAR(particles + walls, 0.0, 1e-12 * std::fabs(particles)) << model;
  }
}

}  // namespace
}  // namespace tribofix::testing
