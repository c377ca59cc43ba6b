// tutorials/two_particle_force: the seed's Fig. 1 produced by a real run of the solver.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "cli/cli_support.h"
#include "electrostatics/effective_dipole.h"

namespace tribofix::testing {
namespace {

namespace fs = std::filesystem;

struct Row {
  double separation, coulomb, dipole, exact;
};

std::vector<Row> read_curve(const fs::path& file, std::string& header) {
  std::ifstream in(file);
  std::getline(in, header);
  std::vector<Row> rows;
  std::string line;
  while (std::getline(in, line)) {
    Row r{};
    char c1, c2, c3;
    std::istringstream s(line);
    s >> r.separation >> c1 >> r.coulomb >> c2 >> r.dipole >> c3 >> r.exact;
    if (s) rows.push_back(r);
  }
  return rows;
}

TEST(TwoParticleTutorial, ChecksClean) {
  const Result r = run_tribofix(fs::path(TRIBOFIX_SOURCE_DIR) / "tutorials/two_particle_force", {"--check", "-f", "mfix.dat"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
}

TEST(TwoParticleTutorial, RunWritesTheSeedFigureOneCurveWithTheSignChangeAt224um) {
  TempDir dir("two_particle_tutorial");
  for (const char* name : {"mfix.dat", "particle_input.csv", "usr_force_curve.cpp", "plot_force_curve.py"})
    fs::copy_file(fs::path(TRIBOFIX_SOURCE_DIR) / "tutorials/two_particle_force" / name, dir.path() / name);
  const Result r = run_tribofix(dir.path(), {"-f", "mfix.dat"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::string header;
  const std::vector<Row> rows = read_curve(dir.path() / "force_curve.csv", header);
  EXPECT_EQ(header, "separation_m,coulomb_N,dipole_N,exact_N");
  ASSERT_EQ(rows.size(), 171u);
  EXPECT_NEAR(rows.front().separation, 1e-6, 1e-12);
  EXPECT_NEAR(rows.back().separation, 1e-3, 1e-9);
  // The solver's force is seed eq. 8 at every separation (the module, not a formula in the plugin).
  for (const Row& row : rows) {
    const double h = 250e-6 + row.separation;
    const double closed = electrostatics::effective_dipole_pair_force(0.5e-12, 5e-12, 200e-6, 50e-6, 3.0, 3.0, h);
    ASSERT_NEAR(row.dipole, closed, 1e-9 * std::fabs(closed) + 1e-24) << "separation " << row.separation;
    ASSERT_GT(row.coulomb, 0.0);
  }
  // The sign change of the dipole force: 224.25 +- 0.5 um (issue 5; seed: "below 225 um").
  double root = 0.0;
  for (std::size_t k = 1; k < rows.size(); ++k)
    if (rows[k - 1].dipole < 0.0 && rows[k].dipole >= 0.0)
      root = rows[k - 1].separation - rows[k - 1].dipole * (rows[k].separation - rows[k - 1].separation) /
                                          (rows[k].dipole - rows[k - 1].dipole);
  EXPECT_NEAR(root, 224.25e-6, 0.5e-6);
  // Far apart every model tends to Coulomb; at contact the like charges attract in the EDM and
  // the exact solution, more strongly than the Coulomb repulsion.
  EXPECT_NEAR(rows.back().dipole / rows.back().coulomb, 1.0, 0.1);
  EXPECT_NEAR(rows.back().exact / rows.back().coulomb, 1.0, 0.1);
  EXPECT_LT(rows.front().dipole, -rows.front().coulomb);
  EXPECT_LT(rows.front().exact, rows.front().dipole);
  EXPECT_TRUE(fs::exists(dir.path() / "force_curve.png")) << r.err;
  // A second run must not overwrite the curve.
  fs::remove(dir.path() / "TWO_PARTICLE_FORCE.LOG");
  fs::remove(dir.path() / "TWO_PARTICLE_FORCE_RES.h5");
  fs::remove(dir.path() / "TWO_PARTICLE_FORCE_monitor.csv");
  const Result again = run_tribofix(dir.path(), {"-f", "mfix.dat"});
  EXPECT_EQ(again.exit_code, 1);
  EXPECT_NE(again.err.find("force_curve.csv exists"), std::string::npos) << again.err;
}

}  // namespace
}  // namespace tribofix::testing
