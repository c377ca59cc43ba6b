// Issue 8 item 5: cases that cannot fit in memory are refused before anything is allocated, with
// what they would need ("file:line: KEYWORD: would need N GiB (M GiB on this machine)"); the
// threshold itself is tested with a given machine size, the refusal of absurd sizes through the
// real executable, against the clock.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <iostream>
#include <string>

#include "cli/cli_support.h"
#include "model/input/mfix_parser.h"
#include "model/run/module_table.h"
#include "model/run/resource_limits.h"

namespace fs = std::filesystem;
using tribofix::testing::run_tribofix;
using tribofix::testing::TempDir;

namespace {

constexpr double kGiB = 1024.0 * 1024.0 * 1024.0;

const char* const kGas = R"(RUN_NAME = 'BIG'  RUN_TYPE = 'NEW'  TIME = 0.0  TSTOP = 1.0  DT = 1.0E-3
X_MIN = 0.0  X_MAX = 1.0  Y_MIN = 0.0  Y_MAX = 1.0  Z_MIN = 0.0  Z_MAX = 1.0
RO_G0 = 1.2  MU_G0 = 1.8E-5
)";

const char* const kSeeded = R"(RUN_NAME = 'BIG'  RUN_TYPE = 'NEW'  TIME = 0.0  TSTOP = 1.0  DT = 1.0E-3
X_MIN = 0.0  X_MAX = 1.0  Y_MIN = 0.0  Y_MAX = 1.0  Z_MIN = 0.0  Z_MAX = 1.0
RO_G0 = 0.0
MMAX = 1  SOLIDS_MODEL(1) = 'DEM'  D_P0(1) = 1.0E-3  RO_S0(1) = 1000.0
GENER_PART_CONFIG = .T.
IC_X_W(1) = 0.0  IC_X_E(1) = 1.0  IC_Y_S(1) = 0.0  IC_Y_N(1) = 1.0  IC_Z_B(1) = 0.0  IC_Z_T(1) = 1.0
IC_EP_G(1) = 0.9
)";

struct Checked {
  tribofix::input::KeywordRegistry registry = tribofix::run::build_registry();
  tribofix::input::Deck deck{registry};
  tribofix::input::Diagnostics diagnostics;
  std::string messages;
  Checked(const std::string& text, double machine_gib) {
    tribofix::input::parse_mfix_text(text, "case.dat", deck, diagnostics);
    EXPECT_FALSE(diagnostics.has_errors());
    tribofix::input::Diagnostics limits;
    tribofix::run::validate_resource_limits(deck, "case.dat", limits, machine_gib * kGiB);
    for (const auto& d : limits.all()) messages += d.format() + "\n";
  }
};

}  // namespace

TEST(InputLimits, GridIsRefusedOnlyWhenItDoesNotFit) {
  // 10^6 cells at 800 bytes: 0.75 GiB.
  const std::string grid = std::string(kGas) + "IMAX = 100\nJMAX = 100\nKMAX = 100\n";
  EXPECT_EQ(Checked(grid, 1.0).messages, "");
  const Checked small(grid, 0.5);
  EXPECT_NE(small.messages.find("case.dat:4: IMAX: would need 0.75 GiB (0.5 GiB on this machine): 1e+06 gas cells "
                                "(IMAX x JMAX x KMAX = 100 x 100 x 100)"),
            std::string::npos)
      << small.messages;
  // NO_K: KMAX does not count.
  EXPECT_EQ(Checked(grid + "NO_K = .T.\n", 0.5).messages, "");
}

TEST(InputLimits, SeededParticlesAreCountedPerRegion) {
  // 2 x 10^6 particles at 512 bytes: 0.95 GiB.
  const std::string seeded = std::string(kSeeded) + "IC_DES_NP(1,1) = 2000000\n";
  EXPECT_EQ(Checked(seeded, 1.0).messages, "");
  const Checked small(seeded, 0.5);
  EXPECT_NE(small.messages.find("case.dat:8: IC_DES_NP: would need 0.95 GiB (0.5 GiB on this machine): 2e+06 "
                                "particles seeded in the IC regions"),
            std::string::npos)
      << small.messages;
  // By volume fraction: 0.1 of 1 m^3 in 1 mm spheres is 1.9 x 10^8 particles, ~91 GiB.
  const Checked by_fraction(std::string(kSeeded) + "IC_EP_S(1,1) = 0.1\n", 16.0);
  EXPECT_NE(by_fraction.messages.find("IC_EP_S: would need 91 GiB (16 GiB on this machine)"), std::string::npos)
      << by_fraction.messages;
}

TEST(InputLimits, GridAndParticlesTogetherMustFit) {
  // 0.75 GiB of gas cells + 0.48 GiB of particles: each fits in 1 GiB, both do not.
  const std::string both = std::string(kGas) + "IMAX = 100\nJMAX = 100\nKMAX = 100\n" +
                           "MMAX = 1  SOLIDS_MODEL(1) = 'DEM'  D_P0(1) = 1.0E-3  RO_S0(1) = 1000.0\n"
                           "GENER_PART_CONFIG = .T.\n"
                           "IC_X_W(1) = 0.0  IC_X_E(1) = 1.0  IC_Y_S(1) = 0.0  IC_Y_N(1) = 1.0  IC_Z_B(1) = 0.0  IC_Z_T(1) = 1.0\n"
                           "IC_EP_G(1) = 0.9  IC_DES_NP(1,1) = 1000000\n";
  EXPECT_EQ(Checked(both, 2.0).messages, "");
  const Checked tight(both, 1.0);
  EXPECT_NE(tight.messages.find("IMAX: would need 1.2 GiB (1 GiB on this machine)"), std::string::npos) << tight.messages;
  EXPECT_NE(tight.messages.find(" and 1e+06 particles"), std::string::npos) << tight.messages;
}

TEST(InputLimits, MachineMemoryIsKnown) {
  const auto bytes = tribofix::run::machine_memory_bytes();
  ASSERT_TRUE(bytes.has_value());
  EXPECT_GT(*bytes, 64.0 * 1024 * 1024);
}

// Every input check of the executable, in this process and against the clock: the absurd case is
// refused in well under a second (had a check allocated the grid or the particles, it would take
// minutes or fail); then through the executable: the message, exit 1, nothing written.
void refused_fast(const std::string& name, const std::string& text, const std::string& wanted) {
  tribofix::input::KeywordRegistry registry = tribofix::run::build_registry();
  tribofix::input::Deck deck(registry);
  tribofix::input::Diagnostics diagnostics;
  const auto start = std::chrono::steady_clock::now();
  tribofix::input::parse_mfix_text(text, "mfix.dat", deck, diagnostics);
  for (const tribofix::input::Validator validate : tribofix::run::input_validators()) validate(deck, "mfix.dat", diagnostics);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_LT(seconds, 0.25) << "the input checks took " << seconds << " s";
  std::cout << name << ": input checks " << seconds << " s\n";

  const TempDir dir(name);
  dir.write("mfix.dat", text);
  const auto r = run_tribofix(dir.path(), {});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find(wanted), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(" GiB on this machine)"), std::string::npos) << r.err;
  for (const auto& entry : fs::directory_iterator(dir.path()))
    EXPECT_EQ(entry.path().filename(), "mfix.dat") << "the run wrote " << entry.path();
}

// IMAX, JMAX, KMAX are at most 5000 each (their registry range): 1.25 x 10^11 cells is the
// largest grid a deck can ask for.
TEST(InputLimits, TheLargestGridADeckCanAskForIsRefusedAtOnce) {
  refused_fast("limits_cells", std::string(kGas) + "IMAX = 5000\nJMAX = 5000\nKMAX = 5000\n",
               "mfix.dat:4: IMAX: would need 93132 GiB");
}

TEST(InputLimits, TenToTheTenParticlesAreRefusedAtOnce) {
  refused_fast("limits_particles", std::string(kSeeded) + "IC_DES_NP(1,1) = 10000000000\n",
               "mfix.dat:8: IC_DES_NP: would need 4768 GiB");
}

TEST(InputLimits, AParticleFileIsCountedByItsRows) {
  const TempDir dir("limits_file");
  std::string csv = "x,y,z,phase_id,diameter,density,u,v,w\n";
  for (int i = 0; i < 1000; ++i) csv += "0.5,0.5,0.5,1,1e-3,1000,0,0,0\n";
  dir.write("particle_input.csv", csv);
  tribofix::input::KeywordRegistry registry = tribofix::run::build_registry();
  tribofix::input::Deck deck(registry);
  tribofix::input::Diagnostics parse;
  tribofix::input::parse_mfix_text(std::string(kSeeded).replace(std::string(kSeeded).find("GENER_PART_CONFIG = .T."), 23,
                                                                "GENER_PART_CONFIG = .F."),
                                   (dir.path() / "mfix.dat").string(), deck, parse);
  // 1000 rows at 512 bytes: 0.5 MB.
  tribofix::input::Diagnostics fits, over;
  tribofix::run::validate_resource_limits(deck, (dir.path() / "mfix.dat").string(), fits, 1.0 * kGiB);
  tribofix::run::validate_resource_limits(deck, (dir.path() / "mfix.dat").string(), over, 400000.0);
  EXPECT_FALSE(fits.has_errors());
  ASSERT_TRUE(over.has_errors());
  EXPECT_NE(over.all().front().format().find("1000 particles of particle_input.csv"), std::string::npos)
      << over.all().front().format();
}
