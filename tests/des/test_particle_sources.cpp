// Particle sources (issue 3 item 1): particle_input.csv / .dat (Versions 1.0 and 2.0), seeding of
// IC regions (GENER_PART_CONFIG), load_particles and validate_particle_sources.
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <set>
#include <string>

#include "des/particle_input.h"
#include "des/particle_seeding.h"
#include "des/particle_source.h"
#include "model/input/mfix_parser.h"
#include "model/run/module_table.h"

namespace fs = std::filesystem;
using namespace tribofix;
using des::Int;
using des::Real;

namespace {

// A fresh folder under the system temp folder, removed with everything in it.
class TempDir {
 public:
  TempDir() {
    static std::atomic<int> counter{0};
    path_ = fs::temp_directory_path() /
            ("tfx_particle_sources_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const fs::path& path() const { return path_; }
  fs::path write(const std::string& name, const std::string& text) const {
    std::ofstream(path_ / name, std::ios::binary) << text;
    return path_ / name;
  }

 private:
  fs::path path_;
};

std::string all_messages(const input::Diagnostics& diagnostics) {
  std::string text;
  for (const input::Diagnostic& d : diagnostics.all()) text += d.format() + "\n";
  return text;
}

bool has_message(const input::Diagnostics& diagnostics, const std::string& text) {
  return all_messages(diagnostics).find(text) != std::string::npos;
}

// Two phases: 1 mm glass and 2 mm plastic.
des::ParticleFileSetup two_phases(int usr_vars = 0) {
  des::ParticleFileSetup setup;
  setup.phase_count = 2;
  setup.diameter = {1.0e-3, 2.0e-3};
  setup.density = {2500.0, 1000.0};
  setup.usr_var_count = usr_vars;
  return setup;
}

des::ParticleStore store_with(int usr_vars) {
  des::ParticleStore store;
  for (int i = 1; i <= usr_vars; ++i) store.add_column(des::usr_var_column(i));
  return store;
}

double density_of(const des::ParticleStore& s, std::size_t i) {
  const double r = s.real(Real::Radius)[i];
  return s.real(Real::Mass)[i] / (4.0 / 3.0 * std::numbers::pi * r * r * r);
}

// Reads `text` as `name` in a temp folder.
struct Read {
  TempDir dir;
  des::ParticleStore store;
  input::Diagnostics diagnostics;
  std::size_t added = 0;
  Read(const std::string& name, const std::string& text, const des::ParticleFileSetup& setup)
      : store(store_with(setup.usr_var_count)) {
    const fs::path file = dir.write(name, text);
    added = des::read_particle_file(file, name, setup, store, diagnostics);
  }
};

// A Version 2.0 header (lines 1-34) with the given option lines 24-31.
std::string v2_header(int dimension, long particles, const std::string& options) {
  std::string text = "Version 2.0\n";
  for (int line = 2; line <= 18; ++line) text += "instructions\n";
  text += "Dimension:    " + std::to_string(dimension) + "\n";
  text += "Particles:    " + std::to_string(particles) + "\n";
  text += "====\nVariable      Read(T/F)     Default value (when Read=F)\n====\n";
  text += options;
  text += "====\n    X (m)           Y (m)           Z (m)       Diameter (m)\n====\n";
  return text;
}

const std::string kFaqOptions =  // the FAQ example: x y z diameter are read
    "Coordinates:     T          Must always be T\n"
    "Phase_ID:        F          1\n"
    "Diameter:        T\n"
    "Density:         F          2500.0\n"
    "Velocity:        F          0.0 0.0 0.0\n"
    "Temperature:     T          (Ignored if energy eq. is not solved)\n"
    "Species:         T          (Ignored if species eq. are not solved)\n"
    "User_Scalar:     T          (Ignored if no user scalars are defined)\n";

// Known particles to round-trip: both phases, velocities, user variables.
des::ParticleStore known_particles(int usr_vars) {
  des::ParticleStore store = store_with(usr_vars);
  for (int p = 0; p < 6; ++p) {
    const int phase = 1 + p % 2;
    const double d = phase == 1 ? 1.0e-3 : 2.0e-3;
    const std::size_t i = store.add(0.01 + 0.003 * p, 0.02 + 1.0e-4 / 3.0 * p, 0.005 * (p + 1), 0.5 * d,
                                    phase == 1 ? 2500.0 : 1000.0, phase);
    store.real(Real::VX)[i] = 0.1 * p;
    store.real(Real::VY)[i] = -1.0 / 3.0;
    store.real(Real::VZ)[i] = 2.0e-7 * p;
    for (int u = 1; u <= usr_vars; ++u) store.column(*store.find_column(des::usr_var_column(u)))[i] = u * 10.0 + p;
  }
  return store;
}

void expect_same_particles(const des::ParticleStore& a, const des::ParticleStore& b, int usr_vars) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    for (Real c : {Real::X, Real::Y, Real::Z, Real::VX, Real::VY, Real::VZ, Real::Radius})
      EXPECT_DOUBLE_EQ(a.real(c)[i], b.real(c)[i]) << des::column_name(c) << " of particle " << i;
    EXPECT_NEAR(density_of(a, i), density_of(b, i), 1e-9 * density_of(a, i));
    EXPECT_EQ(a.integer(Int::Phase)[i], b.integer(Int::Phase)[i]);
    for (int u = 1; u <= usr_vars; ++u)
      EXPECT_DOUBLE_EQ(a.column(*a.find_column(des::usr_var_column(u)))[i],
                       b.column(*b.find_column(des::usr_var_column(u)))[i]);
  }
}

}  // namespace

// ---------------------------------------------------------------- file formats round-trip

TEST(ParticleFiles, CsvRoundTripsKnownParticles) {
  TempDir dir;
  const des::ParticleStore original = known_particles(2);
  des::write_particle_csv(dir.path() / "particle_input.csv", original, 3, 2);
  des::ParticleStore back = store_with(2);
  input::Diagnostics diagnostics;
  EXPECT_EQ(des::read_particle_file(dir.path() / "particle_input.csv", "particle_input.csv", two_phases(2), back,
                                    diagnostics),
            6u);
  EXPECT_TRUE(diagnostics.all().empty()) << all_messages(diagnostics);
  expect_same_particles(original, back, 2);
}

TEST(ParticleFiles, DatVersion2RoundTripsKnownParticles) {
  TempDir dir;
  const des::ParticleStore original = known_particles(1);
  des::write_particle_dat(dir.path() / "particle_input.dat", original, 3, 1);
  des::ParticleStore back = store_with(1);
  input::Diagnostics diagnostics;
  EXPECT_EQ(des::read_particle_file(dir.path() / "particle_input.dat", "particle_input.dat", two_phases(1), back,
                                    diagnostics),
            6u);
  EXPECT_TRUE(diagnostics.all().empty()) << all_messages(diagnostics);
  expect_same_particles(original, back, 1);
}

TEST(ParticleFiles, CsvWithMfixHeaderAndDefaults) {
  // MFIX's own header, mixed case; no velocity, no density: 0 and RO_S0 of the phase. Fortran
  // D exponents are read. Without usr_var columns the user variables are 1.0 (MFIX's rule).
  Read r("particle_input.csv",
         "X,Y,Z,Phase_ID,Diameter\n"
         "0.1, 0.2, 0.3, 1, 1.0D-03\n"
         "\n"
         "4.0E-1,5.0e-1,6.0d-1,2,2.0E-03\n",
         two_phases(1));
  ASSERT_EQ(r.added, 2u) << all_messages(r.diagnostics);
  EXPECT_DOUBLE_EQ(r.store.real(Real::X)[1], 0.4);
  EXPECT_DOUBLE_EQ(r.store.real(Real::Z)[1], 0.6);
  EXPECT_DOUBLE_EQ(r.store.real(Real::Radius)[0], 0.5e-3);
  EXPECT_NEAR(density_of(r.store, 1), 1000.0, 1e-9);
  EXPECT_EQ(r.store.integer(Int::Phase)[1], 2);
  EXPECT_DOUBLE_EQ(r.store.real(Real::VY)[0], 0.0);
  EXPECT_DOUBLE_EQ(r.store.column(*r.store.find_column("des_usr_var(1)"))[0], 1.0);
}

TEST(ParticleFiles, CsvUserVariablesByName) {
  Read r("particle_input.csv",
         "x,y,z,diameter,density,usr_var2,usr_var1\n"
         "0.1,0.2,0.3,0.001,2500,22,11\n",
         [] {
           des::ParticleFileSetup s = two_phases(2);
           s.phase_count = 1;
           return s;
         }());
  ASSERT_EQ(r.added, 1u) << all_messages(r.diagnostics);
  EXPECT_DOUBLE_EQ(r.store.column(*r.store.find_column("des_usr_var(1)"))[0], 11.0);
  EXPECT_DOUBLE_EQ(r.store.column(*r.store.find_column("des_usr_var(2)"))[0], 22.0);
}

TEST(ParticleFiles, DatVersion1PhasesFromDiameterAndDensity) {
  // The FAQ's 3-D example: x y z radius density u v w; phase from D_P0 / RO_S0.
  des::ParticleFileSetup setup;
  setup.phase_count = 2;
  setup.diameter = {1.0e-4, 2.0e-4};
  setup.density = {1800.0, 1800.0};
  Read r("particle_input.dat",
         "    0.2000D-03  0.2000D-03  0.1000D-01  0.5000D-04  0.1800D+04  0.0000D+00  0.0000D+00  0.0000D+00\n"
         "    0.6000D-03  0.2000D-03  0.1000D-01  1.0000D-04  0.1800D+04  1.0000D+00  0.0000D+00  -2.0D+00\n"
         "    0.1000D-02  0.2000D-03  0.1000D-01  0.5000001D-04  0.1800D+04  0.0000D+00  0.0000D+00  0.0000D+00\n",
         setup);
  ASSERT_EQ(r.added, 3u) << all_messages(r.diagnostics);
  EXPECT_EQ(r.store.integer(Int::Phase)[0], 1);
  EXPECT_EQ(r.store.integer(Int::Phase)[1], 2);
  EXPECT_EQ(r.store.integer(Int::Phase)[2], 1);  // within MFIX's 1e-4 relative tolerance
  EXPECT_DOUBLE_EQ(r.store.real(Real::VX)[1], 1.0);
  EXPECT_DOUBLE_EQ(r.store.real(Real::VZ)[1], -2.0);
  EXPECT_DOUBLE_EQ(r.store.real(Real::Radius)[1], 1.0e-4);
}

TEST(ParticleFiles, DatVersion1TwoDimensional) {
  des::ParticleFileSetup setup;
  setup.dimension = 2;
  setup.diameter = {1.0e-4};
  setup.density = {1800.0};
  Read r("particle_input.dat",
         "0.2000D-03  0.2000D-03  0.5000D-04  0.1800D+04  0.5D+00  0.0000D+00\n"
         "0.6000D-03  0.2000D-03  0.5000D-04  0.1800D+04  0.0000D+00  0.0000D+00\n",
         setup);
  ASSERT_EQ(r.added, 2u) << all_messages(r.diagnostics);
  EXPECT_DOUBLE_EQ(r.store.real(Real::Z)[0], 0.0);
  EXPECT_DOUBLE_EQ(r.store.real(Real::VX)[0], 0.5);
}

TEST(ParticleFiles, DatVersion2FaqExampleWithDefaults) {
  // Only x y z diameter are columns; phase 1, density 2500 and zero velocity for all.
  // Temperature/Species/User_Scalar say T but do not exist in this run.
  Read r("particle_input.dat",
         v2_header(3, 3, kFaqOptions) +
             "-5.07749E-02    -7.98147E-01    -2.00612E-01    9.71052E-03\n"
             "-4.86164E-02    -8.16202E-01    -2.25035E-01    8.34185E-03\n"
             "-3.16460E-02    -8.13702E-01    -2.19164E-01    1.09747E-02\n",
         two_phases());
  ASSERT_EQ(r.added, 3u) << all_messages(r.diagnostics);
  EXPECT_DOUBLE_EQ(r.store.real(Real::Y)[1], -8.16202E-01);
  EXPECT_DOUBLE_EQ(r.store.real(Real::Radius)[2], 0.5 * 1.09747E-02);
  EXPECT_NEAR(density_of(r.store, 0), 2500.0, 1e-9);
  EXPECT_EQ(r.store.integer(Int::Phase)[0], 1);
}

// ---------------------------------------------------------------- PARTICLES

TEST(ParticleFiles, ParticlesUndefinedReadsAllRowsAndLimitsRows) {
  const std::string csv = "x,y,z,diameter,density\n0,0,0,1e-3,2500\n1,1,1,1e-3,2500\n2,2,2,1e-3,2500\n";
  des::ParticleFileSetup setup = two_phases();
  setup.phase_count = 1;
  EXPECT_EQ(Read("particle_input.csv", csv, setup).added, 3u);
  setup.particles = 2;
  EXPECT_EQ(Read("particle_input.csv", csv, setup).added, 2u);
  setup.particles = 0;
  EXPECT_EQ(Read("particle_input.csv", csv, setup).added, 0u);
  setup.particles = 5;
  setup.particles_where = {"mfix.dat", 12};
  Read too_many("particle_input.csv", csv, setup);
  EXPECT_EQ(too_many.added, 0u);
  EXPECT_TRUE(has_message(too_many.diagnostics,
                          "mfix.dat:12: PARTICLES: PARTICLES = 5 but particle_input.csv has only 3 particle rows"))
      << all_messages(too_many.diagnostics);
}

TEST(ParticleFiles, DatVersion2ParticlesFromHeader) {
  const std::string rows = "0 0 0 1e-3\n1 1 1 1e-3\n2 2 2 1e-3\n";
  // Header says 2: read 2, warn about the third line.
  Read fewer("particle_input.dat", v2_header(3, 2, kFaqOptions) + rows, two_phases());
  EXPECT_EQ(fewer.added, 2u);
  EXPECT_TRUE(has_message(fewer.diagnostics, "particle_input.dat:20: warning: the file has 3 data lines"));
  // Header says 5: not there.
  Read more("particle_input.dat", v2_header(3, 5, kFaqOptions) + rows, two_phases());
  EXPECT_EQ(more.added, 0u);
  EXPECT_TRUE(has_message(more.diagnostics, "particle_input.dat:20: Particles: 5 but the file has only 3 data lines"));
  // PARTICLES wins over the header.
  des::ParticleFileSetup setup = two_phases();
  setup.particles = 3;
  EXPECT_EQ(Read("particle_input.dat", v2_header(3, 1, kFaqOptions) + rows, setup).added, 3u);
}

// ---------------------------------------------------------------- malformed rows

struct BadRow {
  const char* name;
  const char* file;
  std::string text;
  std::string expected;  // a piece of the formatted diagnostic, with file:line
};

class MalformedFile : public ::testing::TestWithParam<BadRow> {};

TEST_P(MalformedFile, GivesFileLineMessageAndNoParticles) {
  const BadRow& bad = GetParam();
  des::ParticleFileSetup setup = two_phases();
  setup.domain = des::BoxRegion{{0.0, 0.0, 0.0}, {1.0, 1.0, 1.0}};
  Read r(bad.file, bad.text, setup);
  EXPECT_EQ(r.added, 0u);
  EXPECT_EQ(r.store.size(), 0u);
  EXPECT_TRUE(r.diagnostics.has_errors());
  EXPECT_TRUE(has_message(r.diagnostics, bad.expected)) << "got:\n" << all_messages(r.diagnostics);
}

const std::string kCsvHead = "x,y,z,phase_id,diameter,density,u,v,w\n";
const std::string kCsvGood = "0.5,0.5,0.5,1,1e-3,2500,0,0,0\n";
const std::string kV1Good = "0.5 0.5 0.5 0.5e-3 2500 0 0 0\n";

INSTANTIATE_TEST_SUITE_P(
    EveryKind, MalformedFile,
    ::testing::Values(
        BadRow{"csv_not_a_number", "particle_input.csv", kCsvHead + kCsvGood + "0.5,abc,0.5,1,1e-3,2500,0,0,0\n",
               "particle_input.csv:3: y = 'abc' is not a number"},
        BadRow{"csv_nan", "particle_input.csv", kCsvHead + "0.5,0.5,NaN,1,1e-3,2500,0,0,0\n",
               "particle_input.csv:2: z = NaN is not a finite number"},
        BadRow{"csv_inf", "particle_input.csv", kCsvHead + "0.5,0.5,0.5,1,1e-3,2500,-inf,0,0\n",
               "particle_input.csv:2: u = -inf is not a finite number"},
        BadRow{"csv_overflow", "particle_input.csv", kCsvHead + "0.5,0.5,0.5,1,1e-3,1e999,0,0,0\n",
               "particle_input.csv:2: density = 1e999 is not a finite number"},
        BadRow{"csv_negative_diameter", "particle_input.csv", kCsvHead + "0.5,0.5,0.5,1,-1e-3,2500,0,0,0\n",
               "particle_input.csv:2: diameter -0.001 must be positive"},
        BadRow{"csv_zero_density", "particle_input.csv", kCsvHead + "0.5,0.5,0.5,1,1e-3,0,0,0,0\n",
               "particle_input.csv:2: density 0 must be positive"},
        BadRow{"csv_unknown_phase", "particle_input.csv",
               kCsvHead + kCsvGood + kCsvGood + "0.5,0.5,0.5,3,1e-3,2500,0,0,0\n",
               "particle_input.csv:4: unknown phase id 3: MMAX = 2, so phases are 1..2"},
        BadRow{"csv_fractional_phase", "particle_input.csv", kCsvHead + "0.5,0.5,0.5,1.5,1e-3,2500,0,0,0\n",
               "particle_input.csv:2: phase_id 1.5 is not a whole number"},
        BadRow{"csv_short_row", "particle_input.csv", kCsvHead + "0.5,0.5,0.5,1,1e-3,2500,0,0\n",
               "particle_input.csv:2: expected 9 comma-separated values (one per header column), found 8"},
        BadRow{"csv_empty_field", "particle_input.csv", kCsvHead + "0.5,,0.5,1,1e-3,2500,0,0,0\n",
               "particle_input.csv:2: the y value is empty"},
        BadRow{"csv_outside_domain", "particle_input.csv", kCsvHead + "0.5,1.5,0.5,1,1e-3,2500,0,0,0\n",
               "particle_input.csv:2: particle centre y = 1.5 is outside the domain (0 to 1 m in y)"},
        BadRow{"csv_unknown_column", "particle_input.csv", "x,y,z,phase_id,colour\n0,0,0,1,3\n",
               "particle_input.csv:1: unknown column 'colour' in the header"},
        BadRow{"csv_missing_z", "particle_input.csv", "x,y,phase_id\n0,0,1\n",
               "particle_input.csv:1: the header has no 'z' column"},
        BadRow{"csv_missing_phase", "particle_input.csv", "x,y,z\n0,0,0\n",
               "particle_input.csv:1: the header has no phase_id column but MMAX = 2"},
        BadRow{"csv_velocity_incomplete", "particle_input.csv", "x,y,z,phase_id,u,v\n0,0,0,1,0,0\n",
               "particle_input.csv:1: velocity columns must come together: U,V,W"},
        BadRow{"csv_duplicate_column", "particle_input.csv", "x,y,z,x,phase_id\n0,0,0,0,1\n",
               "particle_input.csv:1: column 'x' appears twice in the header"},
        BadRow{"v1_negative_radius", "particle_input.dat", kV1Good + "0.5 0.5 0.5 -0.5e-3 2500 0 0 0\n",
               "particle_input.dat:2: radius -0.0005 must be positive"},
        BadRow{"v1_two_d_file_in_three_d", "particle_input.dat", "0.5 0.5 0.5e-3 2500 0 0\n",
               "particle_input.dat:1: expected 8 values (x y z radius density u v w, Version 1.0 format), found 6; "
               "this looks like a 2-D file"},
        BadRow{"v1_nan", "particle_input.dat", kV1Good + kV1Good + "0.5 nan 0.5 0.5e-3 2500 0 0 0\n",
               "particle_input.dat:3: y = nan is not a finite number"},
        BadRow{"v1_no_matching_phase", "particle_input.dat", "0.5 0.5 0.5 0.7e-3 2500 0 0 0\n",
               "particle_input.dat:1: diameter 0.0014 (radius 0.0007) and density 2500 match no solids phase"},
        BadRow{"v1_comment_line", "particle_input.dat", kV1Good + "# a comment\n",
               "particle_input.dat:2: expected 8 values"},
        BadRow{"v2_bad_option", "particle_input.dat",
               v2_header(3, 1,
                         "Coordinates: T\nPhase_ID: maybe\nDiameter: T\nDensity: F 2500\nVelocity: F 0 0 0\n"
                         "Temperature: F\nSpecies: F\nUser_Scalar: F\n") +
                   "0 0 0 1e-3\n",
               "particle_input.dat:25: Phase_ID: expected T (read from the file) or F"},
        BadRow{"v2_missing_default", "particle_input.dat",
               v2_header(3, 1,
                         "Coordinates: T\nPhase_ID: F\nDiameter: T\nDensity: F 2500\nVelocity: F 0 0 0\n"
                         "Temperature: F\nSpecies: F\nUser_Scalar: F\n") +
                   "0 0 0 1e-3\n",
               "particle_input.dat:25: Phase_ID: F needs 1 default value(s) after it"},
        BadRow{"v2_shifted_header", "particle_input.dat",
               v2_header(3, 1,
                         "Coordinates: T\nDiameter: T\nPhase_ID: F 1\nDensity: F 2500\nVelocity: F 0 0 0\n"
                         "Temperature: F\nSpecies: F\nUser_Scalar: F\n") +
                   "0 0 0 1e-3\n",
               "particle_input.dat:25: expected the 'Phase_ID:' line of the Version 2.0 header here"},
        BadRow{"v2_wrong_dimension", "particle_input.dat", v2_header(2, 1, kFaqOptions) + "0 0 1e-3\n",
               "particle_input.dat:19: Dimension: 2 does not match the case, which is 3-D"},
        BadRow{"v2_coordinates_not_read", "particle_input.dat",
               v2_header(3, 1,
                         "Coordinates: F 0 0 0\nPhase_ID: F 1\nDiameter: T\nDensity: F 2500\nVelocity: F 0 0 0\n"
                         "Temperature: F\nSpecies: F\nUser_Scalar: F\n") +
                   "1e-3\n",
               "particle_input.dat:24: Coordinates must be T"},
        BadRow{"v2_extra_temperature_column", "particle_input.dat", v2_header(3, 1, kFaqOptions) + "0 0 0 1e-3 300\n",
               "particle_input.dat:35: expected 4 values (coordinates (3), diameter, as the header's T lines say), "
               "found 5; Temperature, Species, User_Scalar say T but have no columns here"},
        BadRow{"v2_bad_phase_default", "particle_input.dat",
               v2_header(3, 1,
                         "Coordinates: T\nPhase_ID: F 7\nDiameter: T\nDensity: F 2500\nVelocity: F 0 0 0\n"
                         "Temperature: F\nSpecies: F\nUser_Scalar: F\n") +
                   "0.5 0.5 0.5 1e-3\n",
               "particle_input.dat:35: unknown phase id 7"},
        BadRow{"v2_truncated_header", "particle_input.dat", "Version 2.0\nDimension: 3\n",
               "particle_input.dat:2: a Version 2.0 file has a 34-line header"},
        BadRow{"v3_superquadric", "particle_input.dat", "Version 3.0\n",
               "particle_input.dat:1: 'Version 3.0' is not a particle_input.dat version TriboFIX reads"}),
    [](const ::testing::TestParamInfo<BadRow>& row) { return std::string(row.param.name); });

TEST(ParticleFiles, ManyBadRowsAreCapped) {
  std::string text = kCsvHead;
  for (int i = 0; i < 100; ++i) text += "0.5,0.5,0.5,1,-1e-3,2500,0,0,0\n";
  Read r("particle_input.csv", text, two_phases());
  EXPECT_EQ(r.added, 0u);
  EXPECT_EQ(r.diagnostics.error_count(), 26);
  EXPECT_TRUE(has_message(r.diagnostics, "75 more problems in this file are not shown (100 in all)"));
}

TEST(ParticleFiles, CsvWithoutDiameterNeedsD_P0) {
  des::ParticleFileSetup setup = two_phases();
  setup.diameter = {1.0e-3, std::nullopt};
  Read r("particle_input.csv", "x,y,z,phase_id\n0,0,0,1\n0,0,0,2\n1,1,1,2\n", setup);
  EXPECT_EQ(r.added, 0u);
  EXPECT_TRUE(has_message(r.diagnostics, "particle_input.csv:3: there is no diameter column and D_P0(2) is undefined"));
  EXPECT_EQ(r.diagnostics.error_count(), 1);  // once per phase, not per row
}

// ---------------------------------------------------------------- seeding

namespace {

des::SeedPhase glass(des::Lattice lattice, long count) {
  des::SeedPhase p;
  p.phase = 1;
  p.diameter = 1.0e-3;
  p.density = 2500.0;
  p.amount = des::SeedPhase::Amount::Count;
  p.count = count;
  p.amount_keyword = "IC_DES_NP";
  p.amount_where = {"mfix.dat", 30};
  p.lattice = lattice;
  return p;
}

des::SeedRegion cube(int ic, double edge, std::vector<des::SeedPhase> phases, double x0 = 0.0) {
  des::SeedRegion region;
  region.ic = ic;
  region.box = des::BoxRegion{{x0, 0.0, 0.0}, {x0 + edge, edge, edge}};
  region.phases = std::move(phases);
  return region;
}

// Every particle inside its region (radius included) and no two overlapping.
void expect_clean(const des::ParticleStore& s, const std::vector<des::SeedRegion>& regions) {
  EXPECT_TRUE(des::find_overlaps(s, 0, 1).empty());
  for (std::size_t i = 0; i < s.size(); ++i) {
    const double c[3] = {s.real(Real::X)[i], s.real(Real::Y)[i], s.real(Real::Z)[i]};
    const double r = s.real(Real::Radius)[i];
    bool inside_one = false;
    for (const des::SeedRegion& region : regions) {
      bool inside = true;
      for (std::size_t a = 0; a < 3; ++a)
        inside = inside && c[a] - r >= region.box.lo[a] - 1e-12 && c[a] + r <= region.box.hi[a] + 1e-12;
      inside_one = inside_one || inside;
    }
    EXPECT_TRUE(inside_one) << "particle " << i << " crosses its region's faces";
  }
}

}  // namespace

TEST(Seeding, CubicLatticeCapacityAndCount) {
  // 10 d edge, pitch 1.05 d: 9 sites along each axis.
  const des::SeedRegion region = cube(1, 10.0e-3, {glass(des::Lattice::Cubic, 500)});
  EXPECT_EQ(des::lattice_capacity(region.box, 0.0, region.phases[0]), 729u);
  des::ParticleStore store;
  input::Diagnostics diagnostics;
  EXPECT_EQ(des::seed_regions({&region, 1}, store, diagnostics), 500u);
  EXPECT_TRUE(diagnostics.all().empty()) << all_messages(diagnostics);
  expect_clean(store, {region});
  // Filled bottom up: 81 a layer, so 7 layers (6 full, 1 partial).
  std::set<double> layers(store.real(Real::Y), store.real(Real::Y) + store.size());
  EXPECT_EQ(layers.size(), 7u);
  EXPECT_NEAR(*layers.begin(), 0.525e-3, 1e-12);
}

TEST(Seeding, VolumeFractionWithinOneLatticeRow) {
  des::SeedPhase phase = glass(des::Lattice::Hexa, 0);
  phase.amount = des::SeedPhase::Amount::VolumeFraction;
  phase.volume_fraction = 0.3;
  phase.amount_keyword = "IC_EP_S";
  const des::SeedRegion region = cube(1, 12.0e-3, {phase});
  des::ParticleStore store;
  input::Diagnostics diagnostics;
  const std::size_t n = des::seed_regions({&region, 1}, store, diagnostics);
  const double vp = std::numbers::pi / 6.0 * 1e-9;
  const double volume = region.box.volume();
  EXPECT_EQ(static_cast<long>(n), static_cast<long>(std::floor(0.3 * volume / vp)));
  const double eps = static_cast<double>(n) * vp / volume;
  // One lattice row holds at most 12 particles of this region.
  EXPECT_NEAR(eps, 0.3, 12.0 * vp / volume);
  expect_clean(store, {region});
}

TEST(Seeding, MassAskedGivesTheParticlesOfThatMass) {
  des::SeedPhase phase = glass(des::Lattice::Cubic, 0);
  phase.amount = des::SeedPhase::Amount::Mass;
  const double mp = 2500.0 * std::numbers::pi / 6.0 * 1e-9;
  phase.mass = 100.5 * mp;
  const des::SeedRegion region = cube(1, 10.0e-3, {phase});
  EXPECT_EQ(des::requested_count(region, phase), 100);
}

TEST(Seeding, HexaPacksDenserThanCubic) {
  const des::SeedRegion cubic = cube(1, 20.0e-3, {glass(des::Lattice::Cubic, 1)});
  const des::SeedRegion hexa = cube(1, 20.0e-3, {glass(des::Lattice::Hexa, 1)});
  const std::size_t n_cubic = des::lattice_capacity(cubic.box, 0.0, cubic.phases[0]);
  const std::size_t n_hexa = des::lattice_capacity(hexa.box, 0.0, hexa.phases[0]);
  EXPECT_EQ(n_cubic, 19u * 19u * 19u);
  EXPECT_GT(static_cast<double>(n_hexa), 1.25 * static_cast<double>(n_cubic));
  // Filled to capacity, still clean.
  const des::SeedRegion full = cube(1, 20.0e-3, {glass(des::Lattice::Hexa, static_cast<long>(n_hexa))});
  des::ParticleStore store;
  input::Diagnostics diagnostics;
  EXPECT_EQ(des::seed_regions({&full, 1}, store, diagnostics), n_hexa) << all_messages(diagnostics);
  expect_clean(store, {full});
  // Neighbours at d (1 + spacing): the closest pair.
  double closest = 1.0;
  for (std::size_t i = 1; i < 200; ++i) {
    const double dx = store.real(Real::X)[i] - store.real(Real::X)[0];
    const double dy = store.real(Real::Y)[i] - store.real(Real::Y)[0];
    const double dz = store.real(Real::Z)[i] - store.real(Real::Z)[0];
    closest = std::min(closest, std::sqrt(dx * dx + dy * dy + dz * dz));
  }
  EXPECT_NEAR(closest, 1.05e-3, 1e-12);
}

TEST(Seeding, ThinRegionUsesATriangularLayer) {
  des::SeedRegion slab = cube(1, 20.0e-3, {glass(des::Lattice::Hexa, 1)});
  slab.box.hi[2] = 1.2e-3;  // one particle deep
  const std::size_t n = des::lattice_capacity(slab.box, 0.0, slab.phases[0]);
  EXPECT_GT(n, 19u * 19u);  // denser than a square layer
  slab.phases[0].count = static_cast<long>(n);
  des::ParticleStore store;
  input::Diagnostics diagnostics;
  EXPECT_EQ(des::seed_regions({&slab, 1}, store, diagnostics), n);
  expect_clean(store, {slab});
  EXPECT_DOUBLE_EQ(store.real(Real::Z)[0], 0.6e-3);
}

TEST(Seeding, PseudoTwoDimensionalCubicSlab) {
  // One diameter deep: no room for the half gaps, so one row at mid z, touching both faces.
  des::SeedRegion slab = cube(1, 10.0e-3, {glass(des::Lattice::Cubic, 81)});
  slab.box.hi[2] = 1.0e-3;
  EXPECT_EQ(des::lattice_capacity(slab.box, 0.0, slab.phases[0]), 81u);
  des::ParticleStore store;
  input::Diagnostics diagnostics;
  EXPECT_EQ(des::seed_regions({&slab, 1}, store, diagnostics), 81u) << all_messages(diagnostics);
  expect_clean(store, {slab});
  EXPECT_DOUBLE_EQ(store.real(Real::Z)[80], 0.5e-3);
}

TEST(Seeding, RandomDisplacementIsReproducibleAndClean) {
  for (des::Lattice lattice : {des::Lattice::Cubic, des::Lattice::Hexa}) {
    des::SeedPhase phase = glass(lattice, 600);
    phase.spacing = 0.3;
    phase.rand = 1.0;
    const des::SeedRegion region = cube(1, 12.0e-3, {phase});
    des::ParticleStore a, b, still, other_seed;
    input::Diagnostics diagnostics;
    des::seed_regions({&region, 1}, a, diagnostics);
    des::seed_regions({&region, 1}, b, diagnostics);
    des::seed_regions({&region, 1}, other_seed, diagnostics, 7);
    des::SeedRegion calm = region;
    calm.phases[0].rand = 0.0;
    des::seed_regions({&calm, 1}, still, diagnostics);
    EXPECT_TRUE(diagnostics.all().empty()) << all_messages(diagnostics);
    ASSERT_EQ(a.size(), 600u);
    ASSERT_EQ(still.size(), 600u);
    double moved = 0.0, differs = 0.0;
    for (std::size_t i = 0; i < a.size(); ++i)
      for (Real c : {Real::X, Real::Y, Real::Z}) {
        EXPECT_EQ(a.real(c)[i], b.real(c)[i]);
        moved = std::max(moved, std::abs(a.real(c)[i] - still.real(c)[i]));
        differs = std::max(differs, std::abs(a.real(c)[i] - other_seed.real(c)[i]));
      }
    EXPECT_GT(moved, 0.01e-3) << des::lattice_name(lattice);
    EXPECT_LE(moved, 0.5 * 0.3e-3 + 1e-15);
    EXPECT_GT(differs, 0.0);
    expect_clean(a, {region});
  }
}

TEST(Seeding, ImpossibleRegionGivesTheClearError) {
  const des::SeedRegion region = cube(1, 10.0e-3, {glass(des::Lattice::Cubic, 10000)});
  des::ParticleStore store;
  input::Diagnostics diagnostics;
  EXPECT_EQ(des::seed_regions({&region, 1}, store, diagnostics), 0u);
  EXPECT_EQ(store.size(), 0u);
  ASSERT_EQ(diagnostics.error_count(), 1);
  const std::string message = diagnostics.all()[0].format();
  EXPECT_EQ(message.rfind("mfix.dat:30: IC_DES_NP: IC 1 asks for 10000 particles of phase 1 (IC_DES_NP(1,1) = 10000, "
                          "d = 0.001 m) but the region holds at most 729 on a CUBIC lattice with spacing "
                          "IC_DES_SPACING(1,1) = 0.05 d",
                          0),
            0u)
      << message;
  EXPECT_NE(
      message.find("enlarge the region, lower IC_DES_NP(1,1) or the spacing, or use IC_DES_LATTICE(1,1) = 'HEXA'"),
      std::string::npos)
      << message;
  EXPECT_TRUE(des::check_seeding({&region, 1}, diagnostics) == false);
}

TEST(Seeding, AbsurdRequestIsAnErrorNotACrash) {
  des::SeedPhase dust = glass(des::Lattice::Hexa, 0);
  dust.diameter = 1.0e-6;
  dust.amount = des::SeedPhase::Amount::VolumeFraction;
  dust.volume_fraction = 0.5;
  dust.amount_keyword = "IC_EP_S";
  const des::SeedRegion region = cube(1, 1.0, {dust});
  des::ParticleStore store;
  input::Diagnostics diagnostics;
  EXPECT_EQ(des::seed_regions({&region, 1}, store, diagnostics), 0u);
  EXPECT_TRUE(has_message(diagnostics, "more than one run can hold")) << all_messages(diagnostics);
}

TEST(Seeding, AbortOffSeedsWhatFitsWithAWarning) {
  des::SeedRegion region = cube(1, 10.0e-3, {glass(des::Lattice::Cubic, 10000)});
  region.phases[0].abort_on_failure = false;
  des::ParticleStore store;
  input::Diagnostics diagnostics;
  EXPECT_EQ(des::seed_regions({&region, 1}, store, diagnostics), 729u);
  EXPECT_FALSE(diagnostics.has_errors());
  EXPECT_TRUE(has_message(diagnostics, "warning: IC_DES_NP: IC 1 asks for 10000"));
  EXPECT_TRUE(has_message(diagnostics, "seeding 729 as IC_DES_ABORT_ON_FAILED_SEEDING(1,1) = .F."));
  expect_clean(store, {region});
}

TEST(Seeding, PhasesStackBottomUpAndRegionsAreSeparate) {
  des::SeedPhase small = glass(des::Lattice::Hexa, 300);
  des::SeedPhase big = glass(des::Lattice::Cubic, 40);
  big.phase = 2;
  big.diameter = 2.0e-3;
  big.density = 1000.0;
  big.velocity = {0.0, -1.5, 0.25};
  const std::vector<des::SeedRegion> regions = {cube(1, 12.0e-3, {small, big}),
                                                cube(2, 12.0e-3, {glass(des::Lattice::Cubic, 100)}, 12.0e-3)};
  des::ParticleStore store;
  input::Diagnostics diagnostics;
  EXPECT_EQ(des::seed_regions(regions, store, diagnostics), 440u) << all_messages(diagnostics);
  expect_clean(store, regions);
  double top_small = 0.0, bottom_big = 1.0;
  for (std::size_t i = 0; i < 340; ++i) {
    const double y = store.real(Real::Y)[i];
    const double r = store.real(Real::Radius)[i];
    if (store.integer(Int::Phase)[i] == 1)
      top_small = std::max(top_small, y + r);
    else
      bottom_big = std::min(bottom_big, y - r);
  }
  EXPECT_LE(top_small, bottom_big);
  EXPECT_DOUBLE_EQ(store.real(Real::VY)[300], -1.5);
  EXPECT_DOUBLE_EQ(store.real(Real::VZ)[339], 0.25);
  EXPECT_GE(store.real(Real::X)[340], 12.0e-3);  // region 2
  // Stacked above phase 1, phase 2 has less room: the message says so.
  des::SeedRegion crowded = regions[0];
  crowded.phases[1].count = 200;
  input::Diagnostics more;
  des::ParticleStore none;
  des::seed_regions({&crowded, 1}, none, more);
  EXPECT_TRUE(has_message(more, "above the 300 particles of phase 1")) << all_messages(more);
}

TEST(Seeding, OverlapCheckFindsOverlaps) {
  des::ParticleStore store;
  store.add(0.0, 0.0, 0.0, 1.0e-3, 2500.0, 1);
  store.add(2.0e-3, 0.0, 0.0, 1.0e-3, 2500.0, 1);  // touching: fine
  store.add(0.0, 1.9e-3, 0.0, 1.0e-3, 2500.0, 1);  // overlaps the first
  store.add(50.0, 50.0, 50.0, 1.0e-3, 2500.0, 1);
  const std::vector<des::Overlap> found = des::find_overlaps(store);
  ASSERT_EQ(found.size(), 1u);
  EXPECT_EQ(found[0].a, 0u);
  EXPECT_EQ(found[0].b, 2u);
  EXPECT_NEAR(found[0].distance, 1.9e-3, 1e-15);
}

// ---------------------------------------------------------------- the deck, end to end

namespace {

struct Case {
  input::KeywordRegistry registry = run::build_registry();
  input::Deck deck{registry};
  input::Diagnostics parse;
  TempDir dir;
  std::string input_file;

  explicit Case(const std::string& text) : input_file((dir.path() / "mfix.dat").string()) {
    dir.write("mfix.dat", text);
    input::parse_mfix_text(text, input_file, deck, parse);
  }
  input::Diagnostics validate() const {
    input::Diagnostics d;
    des::validate_particle_sources(deck, input_file, d);
    return d;
  }
  void set(const char* name, const input::Index& index, input::Value value) {
    deck.set(*registry.find(name), index, std::move(value), {input_file, 99});
  }
};

const std::string kSeededBed =
    "RUN_NAME = 'BED'\n"
    "MMAX = 1\n"
    "SOLIDS_MODEL(1) = 'DEM'\n"
    "D_P0(1) = 1.0E-3\n"
    "RO_S0(1) = 2500.0\n"
    "DES_USR_VAR_SIZE = 2\n"
    "GENER_PART_CONFIG = .T.\n"
    "IC_X_W(1) = 0.0\n"
    "IC_X_E(1) = 0.01\n"
    "IC_Y_S(1) = 0.0\n"
    "IC_Y_N(1) = 0.02\n"
    "IC_Z_B(1) = 0.0\n"
    "IC_Z_T(1) = 0.01\n"
    "IC_EP_G(1) = 0.7\n"
    "IC_EP_S(1,1) = 0.3\n"
    "IC_DES_LATTICE(1,1) = 'CUBIC'\n"
    "IC_V_S(1,1) = -0.5\n";

}  // namespace

TEST(ParticleSources, SeededBedFromTheDeck) {
  Case c(kSeededBed);
  ASSERT_FALSE(c.parse.has_errors()) << all_messages(c.parse);
  const input::Diagnostics checks = c.validate();
  EXPECT_TRUE(checks.all().empty()) << all_messages(checks);
  input::Diagnostics diagnostics;
  const des::ParticleStore store = des::load_particles(c.deck, c.dir.path(), c.input_file, diagnostics);
  EXPECT_TRUE(diagnostics.all().empty()) << all_messages(diagnostics);
  const double vp = std::numbers::pi / 6.0 * 1e-9;
  EXPECT_EQ(static_cast<long>(store.size()), static_cast<long>(std::floor(0.3 * 2.0e-6 / vp)));
  EXPECT_TRUE(store.find_column("des_usr_var(1)"));
  EXPECT_TRUE(store.find_column("des_usr_var(2)"));
  EXPECT_DOUBLE_EQ(store.real(Real::VY)[0], -0.5);
  EXPECT_DOUBLE_EQ(store.real(Real::Radius)[0], 0.5e-3);
  EXPECT_TRUE(des::find_overlaps(store).empty());
}

TEST(ParticleSources, GuiBackgroundRegionWithoutSolids) {
  // MFIX GUI files: IC 1 is the whole box with IC_EP_G = 1.0 and IC_EP_S(1,1) = 0.0; the bed is an
  // IC region inside it.
  Case c(kSeededBed +
         "IC_X_W(2) = 0.0\nIC_X_E(2) = 0.01\nIC_Y_S(2) = 0.0\nIC_Y_N(2) = 0.1\nIC_Z_B(2) = 0.0\nIC_Z_T(2) = 0.01\n"
         "IC_EP_G(2) = 1.0\nIC_EP_S(2,1) = 0.0\nIC_DES_NP(2,1) = 0\nIC_PSD_TYPE(2,1) = 'MONO'\n");
  ASSERT_FALSE(c.parse.has_errors()) << all_messages(c.parse);
  EXPECT_TRUE(c.validate().all().empty()) << all_messages(c.validate());
  input::Diagnostics diagnostics;
  EXPECT_GT(des::load_particles(c.deck, c.dir.path(), c.input_file, diagnostics).size(), 1000u);
  EXPECT_TRUE(diagnostics.all().empty()) << all_messages(diagnostics);
}

TEST(ParticleSources, ParticleFileFromTheDeck) {
  Case c("RUN_NAME = 'FILE'\nSOLIDS_MODEL(1) = 'DEM'\nD_P0(1) = 1.0E-3\nRO_S0(1) = 2500.0\nPARTICLES = 2\n");
  ASSERT_FALSE(c.parse.has_errors()) << all_messages(c.parse);
  c.dir.write("particle_input.dat",
              "0.1 0.1 0.1 0.5E-3 2500 0 0 0\n0.2 0.2 0.2 0.5D-3 2.5D3 1 0 0\n"
              "0.3 0.3 0.3 0.5D-3 2.5D3 1 0 0\n");
  EXPECT_TRUE(c.validate().all().empty()) << all_messages(c.validate());
  input::Diagnostics diagnostics;
  const des::ParticleStore store = des::load_particles(c.deck, c.dir.path(), c.input_file, diagnostics);
  EXPECT_TRUE(diagnostics.all().empty()) << all_messages(diagnostics);
  EXPECT_EQ(store.size(), 2u);
  // The csv is read first when both are there.
  c.dir.write("particle_input.csv", "x,y,z,diameter,density\n0.5,0.5,0.5,1e-3,2500\n0.6,0.6,0.6,1e-3,2500\n");
  input::Diagnostics again;
  EXPECT_DOUBLE_EQ(des::load_particles(c.deck, c.dir.path(), c.input_file, again).real(Real::X)[0], 0.5);
}

TEST(ParticleSources, FileErrorsNameTheFileAndLeaveNoParticles) {
  Case c("SOLIDS_MODEL(1) = 'DEM'\nD_P0(1) = 1.0E-3\nRO_S0(1) = 2500.0\n");
  c.dir.write("particle_input.csv", "x,y,z\n0,0,0\n0,zero,0\n");
  input::Diagnostics diagnostics;
  const des::ParticleStore store = des::load_particles(c.deck, c.dir.path(), c.input_file, diagnostics);
  EXPECT_EQ(store.size(), 0u);
  EXPECT_TRUE(
      has_message(diagnostics, (c.dir.path() / "particle_input.csv").string() + ":3: y = 'zero' is not a number"))
      << all_messages(diagnostics);
}

TEST(ParticleSources, DeckWithoutSolidsHasNoParticlesAndNoChecks) {
  Case c("RUN_NAME = 'HOOKS'\nTSTOP = 1.0\nDT = 0.01\n");
  EXPECT_TRUE(c.validate().all().empty());
  input::Diagnostics diagnostics;
  EXPECT_EQ(des::load_particles(c.deck, c.dir.path(), c.input_file, diagnostics).size(), 0u);
  EXPECT_TRUE(diagnostics.all().empty());
}

TEST(ParticleSources, SolidsModelMustBeDem) {
  {
    Case c("D_P0(1) = 1.0E-3\nRO_S0(1) = 2500.0\nPARTICLES = 0\n");
    EXPECT_TRUE(has_message(c.validate(),
                            "SOLIDS_MODEL: SOLIDS_MODEL(1) is not given, and MFIX's default for it is "
                            "'TFM'"))
        << all_messages(c.validate());
  }
  {
    Case c("MMAX = 2\nSOLIDS_MODEL(1) = 'DEM'\nSOLIDS_MODEL(2) = 'PIC'\nPARTICLES = 0\n");
    EXPECT_TRUE(has_message(c.validate(),
                            "mfix.dat:3: SOLIDS_MODEL: SOLIDS_MODEL(2) = 'PIC': MP-PIC parcels are not "
                            "implemented"))
        << all_messages(c.validate());
    EXPECT_EQ(c.validate().error_count(), 1);
  }
  {
    Case c("SOLIDS_MODEL(1) = 'DEM'\nD_P0(2) = 1.0E-3\nPARTICLES = 0\n");
    EXPECT_TRUE(has_message(c.validate(), "mfix.dat:2: D_P0: D_P0(2) is given but MMAX = 1"));
  }
}

TEST(ParticleSources, ValidatorRulesOfSeeding) {
  {
    Case c("SOLIDS_MODEL(1) = 'DEM'\nD_P0(1) = 1.0E-3\nRO_S0(1) = 2500.0\nGENER_PART_CONFIG = .T.\n");
    EXPECT_TRUE(has_message(c.validate(),
                            "mfix.dat:4: GENER_PART_CONFIG: GENER_PART_CONFIG = .T. but no IC region "
                            "has solids to seed"))
        << all_messages(c.validate());
  }
  {
    Case c(kSeededBed + "IC_DES_NP(1,1) = 100\n");
    EXPECT_TRUE(has_message(c.validate(),
                            "mfix.dat:18: IC_DES_NP: conflicting keywords: IC_EP_S(1,1) and "
                            "IC_DES_NP(1,1) both say how many particles of phase 1 to seed in IC 1"))
        << all_messages(c.validate());
  }
  {
    Case c(kSeededBed);
    c.set("XLENGTH", {}, 0.005);  // not parsable yet (geometry), but a rule when given
    c.set("YLENGTH", {}, 0.1);
    EXPECT_TRUE(has_message(c.validate(),
                            "mfix.dat:9: IC_X_E: IC region 1 reaches x = 0.01, outside the domain (0 to "
                            "0.005 m in x)"))
        << all_messages(c.validate());
  }
  {
    Case c(kSeededBed +
           "IC_X_W(2) = 0.005\nIC_X_E(2) = 0.02\nIC_Y_S(2) = 0.0\nIC_Y_N(2) = 0.02\nIC_Z_B(2) = 0.0\n"
           "IC_Z_T(2) = 0.01\nIC_DES_NP(2,1) = 10\n");
    EXPECT_TRUE(has_message(c.validate(), "IC regions 1 and 2 overlap and both have solids to seed"))
        << all_messages(c.validate());
  }
  {
    Case c(kSeededBed + "IC_DES_NP(3,1) = 10\nIC_Z_T(2) = 0.5\n");
    EXPECT_TRUE(has_message(c.validate(),
                            "mfix.dat:18: IC_DES_NP: IC_DES_NP(3,1) is given but IC region 3 has no "
                            "coordinates"))
        << all_messages(c.validate());
    EXPECT_TRUE(has_message(c.validate(), "IC region 2 has solids") == false);  // no solids in region 2
  }
  {
    Case c(kSeededBed + "IC_EP_S(1,1) = 0.9\n");  // overwrites 0.3: more than any lattice holds
    const input::Diagnostics d = c.validate();
    EXPECT_TRUE(has_message(d, "IC_EP_S: IC 1 asks for")) << all_messages(d);
    EXPECT_TRUE(has_message(d, "lower IC_EP_S(1,1) or the spacing")) << all_messages(d);
  }
  {
    Case c(kSeededBed + "IC_PSD_TYPE(1,1) = 'NORMAL'\n");
    EXPECT_TRUE(has_message(c.validate(),
                            "IC_PSD_TYPE(1,1) = 'NORMAL': particle size distributions are not "
                            "implemented"));
  }
  {
    Case c(kSeededBed + "PARTICLES = 10\n");
    c.dir.write("particle_input.csv", "x,y,z\n");
    const input::Diagnostics d = c.validate();
    EXPECT_FALSE(d.has_errors()) << all_messages(d);
    EXPECT_TRUE(has_message(d, "warning: GENER_PART_CONFIG: " + (c.dir.path() / "particle_input.csv").string() +
                                   " is not read: GENER_PART_CONFIG = .T. seeds the IC regions instead"))
        << all_messages(d);
    EXPECT_TRUE(has_message(d, "warning: PARTICLES: PARTICLES has no effect with GENER_PART_CONFIG = .T."));
  }
}

TEST(ParticleSources, ValidatorWantsAParticleFile) {
  Case c("SOLIDS_MODEL(1) = 'DEM'\nD_P0(1) = 1.0E-3\nRO_S0(1) = 2500.0\n");
  EXPECT_TRUE(has_message(c.validate(), "GENER_PART_CONFIG: no particle source"));
  Case empty_start("SOLIDS_MODEL(1) = 'DEM'\nPARTICLES = 0\n");
  EXPECT_TRUE(empty_start.validate().all().empty());
  input::Diagnostics diagnostics;
  EXPECT_EQ(des::load_particles(empty_start.deck, empty_start.dir.path(), empty_start.input_file, diagnostics).size(),
            0u);
  EXPECT_TRUE(diagnostics.all().empty());
}

TEST(ParticleSources, BulkDensityAndMassAskForTheSameBed) {
  const auto count_with = [](const std::string& amount) {
    std::string text = kSeededBed;
    text.replace(text.find("IC_EP_S(1,1) = 0.3\n"), std::string("IC_EP_S(1,1) = 0.3\n").size(), amount);
    Case c(text);
    EXPECT_FALSE(c.parse.has_errors()) << all_messages(c.parse);
    EXPECT_TRUE(c.validate().all().empty()) << all_messages(c.validate());
    input::Diagnostics diagnostics;
    return des::load_particles(c.deck, c.dir.path(), c.input_file, diagnostics).size();
  };
  const std::size_t by_fraction = count_with("IC_EP_S(1,1) = 0.3\n");
  EXPECT_EQ(count_with("IC_ROP_S(1,1) = 750.0\n"), by_fraction);
  const double mp = 2500.0 * std::numbers::pi / 6.0 * 1e-9;
  EXPECT_EQ(count_with("IC_DES_SM(1,1) = " + std::to_string((static_cast<double>(by_fraction) + 0.5) * mp) + "\n"),
            by_fraction);
  EXPECT_EQ(count_with("IC_DES_NP(1,1) = 77\n"), 77u);
}

TEST(ParticleSources, SeedingNeedsDiameterAndDensity) {
  std::string text = kSeededBed;
  text.erase(text.find("D_P0(1) = 1.0E-3\n"), std::string("D_P0(1) = 1.0E-3\n").size());
  Case c(text);
  EXPECT_TRUE(
      has_message(c.validate(), "D_P0: D_P0(1) is undefined but IC 1 seeds particles of phase 1 (IC_EP_S(1,1))"))
      << all_messages(c.validate());
  input::Diagnostics diagnostics;
  EXPECT_EQ(des::load_particles(c.deck, c.dir.path(), c.input_file, diagnostics).size(), 0u);
  EXPECT_TRUE(diagnostics.has_errors());
}

TEST(ParticleSources, OneGasFractionGivesTheSolidsFraction) {
  // MMAX = 1 and only IC_EP_G: the solids take the rest.
  std::string text = kSeededBed;
  text.erase(text.find("IC_EP_S(1,1) = 0.3\n"), std::string("IC_EP_S(1,1) = 0.3\n").size());
  Case c(text);
  input::Diagnostics diagnostics;
  const des::ParticleStore store = des::load_particles(c.deck, c.dir.path(), c.input_file, diagnostics);
  const double vp = std::numbers::pi / 6.0 * 1e-9;
  EXPECT_EQ(static_cast<long>(store.size()), static_cast<long>(std::floor((1.0 - 0.7) * 2.0e-6 / vp)))
      << all_messages(diagnostics);
}
