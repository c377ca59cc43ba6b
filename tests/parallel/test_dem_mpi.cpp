// The parallel DEM through the real executable (docs/parallel.md "The DEM on N ranks"): the pour
// of tests/parallel/cases/dem_pour run serially and under `mpirun -np N tribofix` on several
// decompositions must give the same particles (count, ids and total mass exactly; positions and
// velocities within a stated tolerance; so far they come out bit-identical); a restart written at
// 2 ranks continues at 1 rank to the end state of the uninterrupted 2-rank run; unsupported cases
// stop at 2 ranks with exit 1 and a message naming what is not parallel, without hanging.
#include <gtest/gtest.h>
#include <hdf5.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <numeric>
#include <sstream>
#include <string>
#include <vector>

#include "run_support.h"

namespace {

namespace fs = std::filesystem;
namespace runs = tribofix::testing::runs;
using runs::quote;
using runs::read_dataset;
using runs::run_case;
using runs::RunResult;
using runs::slurp;

const fs::path kCase = fs::path(TRIBOFIX_SOURCE_DIR) / "tests/parallel/cases/dem_pour/mfix.dat";
// Largest position difference accepted, m (a millionth of the 1 mm diameter), and velocity, m/s.
constexpr double kPositionTolerance = 1e-9;
constexpr double kVelocityTolerance = 1e-6;


fs::path fresh_dir(const std::string& name, const fs::path& deck = kCase) { return runs::fresh_dir("dem_mpi", name, deck); }

// The particles of a snapshot, sorted by id.
using Particles = runs::SnapshotParticles;
Particles read_snapshot(const fs::path& file) { return runs::read_snapshot_by_id(file); }

fs::path final_snapshot(const fs::path& dir) { return dir / "POUR_particles_000002.h5"; }  // t = 0.06 s

// Exact count, ids and mass; positions and velocities within the tolerances. Prints what it got.
void expect_same(const Particles& a, const Particles& b, const std::string& what) {
  runs::expect_same_particles(a, b, what);
  if (::testing::Test::HasFatalFailure()) return;
  double dx = 0.0, dv = 0.0;
  for (std::size_t i = 0; i < a.position.size(); ++i) {
    dx = std::max(dx, std::abs(a.position[i] - b.position[i]));
    dv = std::max(dv, std::abs(a.velocity[i] - b.velocity[i]));
  }
  std::cout << "[ compare  ] " << what << ": " << a.id.size() << " particles, max |dx| = " << dx
            << " m, max |dv| = " << dv << " m/s" << (a.position == b.position && a.velocity == b.velocity
                                                           ? " (bit-identical)" : "")
            << "\n";
  EXPECT_LE(dx, kPositionTolerance) << what;
  EXPECT_LE(dv, kVelocityTolerance) << what;
}

// The serial reference, once per process.
const Particles& serial_reference() {
  static const Particles reference = [] {
    const fs::path dir = fresh_dir("serial");
    const RunResult r = run_case(dir, 0, {});
    EXPECT_EQ(r.exit_code, 0) << r.output;
    Particles p = read_snapshot(final_snapshot(dir));
    fs::remove_all(dir);
    return p;
  }();
  return reference;
}

struct Layout {
  const char* name;
  int ranks;
  std::vector<std::string> overrides;
};

class DemMpiPour : public ::testing::TestWithParam<Layout> {};

TEST_P(DemMpiPour, SameParticlesAsTheSerialRun) {
  const Layout& layout = GetParam();
  const Particles& reference = serial_reference();
  const fs::path dir = fresh_dir(layout.name);
  const RunResult r = run_case(dir, layout.ranks, layout.overrides);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  if (layout.ranks > 1) {
    EXPECT_NE(r.output.find("parallel DEM: " + std::to_string(layout.ranks) + " ranks"), std::string::npos)
        << r.output;
    // Every cross-rank pair computed once (issue 7 item 3): the contacts the ranks evaluated in
    // the last substep add up to the distinct contacts, no more (twice per cross-rank pair, and
    // the ghosts' wall contacts, before).
    const std::string key = "last substep: ";
    const std::size_t at = r.output.rfind(key);
    ASSERT_NE(at, std::string::npos) << r.output;
    const double evaluated = std::stod(r.output.substr(at + key.size()));
    const std::size_t for_at = r.output.find(" for ", at);
    ASSERT_NE(for_at, std::string::npos) << r.output;
    const double contacts = std::stod(r.output.substr(for_at + 5));
    std::cout << "[ contacts ] " << layout.name << ": " << evaluated << " evaluated for " << contacts << "\n";
    EXPECT_GT(contacts, 1000.0);  // the settled bed of 2750
    const bool twice = std::find(layout.overrides.begin(), layout.overrides.end(), "DES_CROSS_RANK_PAIRS=TWICE") !=
                       layout.overrides.end();
    if (twice) {
      EXPECT_GT(evaluated, contacts);  // the cross-rank pairs on both ranks, the ghosts' walls
    } else {
      EXPECT_EQ(evaluated, contacts);
    }
  }
  expect_same(reference, read_snapshot(final_snapshot(dir)), layout.name);
  // The monitor is rank 0's, from global sums: the last row (count, energy, overlap, contacts)
  // as the serial run's to the printed digits is checked through the snapshot; here: one file.
  EXPECT_TRUE(fs::exists(dir / "POUR_monitor.csv"));
  fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(
    Layouts, DemMpiPour,
    // np2_slabs: JMAX = 5 (3.2 mm ownership cells) puts the rank boundary at y = 6.4 mm, inside
    // the settled bed, where contacts cross it all the time (with JMAX = 8 it lies between two
    // layers of the lattice and a halved ghost distance went unnoticed; with 5 it fails).
    ::testing::Values(Layout{"np1", 1, {}}, Layout{"np2_slabs", 2, {"JMAX=5"}},
                      Layout{"np4_blocks", 4, {"NODESI=2", "NODESJ=1", "NODESK=2"}},
                      Layout{"np2_metis", 2, {"DOMAIN_DECOMPOSITION=METIS"}},
                      Layout{"np2_slabs_twice", 2, {"JMAX=5", "DES_CROSS_RANK_PAIRS=TWICE"}}),
    [](const ::testing::TestParamInfo<Layout>& param) { return std::string(param.param.name); });

// The monitor's global sums: 2 ranks and the serial run give the same rows.
TEST(DemMpi, MonitorRowsMatchTheSerialRun) {
  const fs::path serial = fresh_dir("monitor_serial");
  const fs::path parallel = fresh_dir("monitor_np2");
  // A shorter run is enough for the monitor (TSTOP = 0.03 s; the bed is forming).
  ASSERT_EQ(run_case(serial, 0, {"TSTOP=0.03"}).exit_code, 0);
  const RunResult r = run_case(parallel, 2, {"TSTOP=0.03", "NODESI=2", "NODESJ=1"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // Counts exact; the energy is a sum in another order (per rank, then over ranks): 1e-12 relative.
  std::istringstream a(slurp(serial / "POUR_monitor.csv")), b(slurp(parallel / "POUR_monitor.csv"));
  // Except rank_imbalance (max / mean owned particles per rank): 1 serially, the log's figure at
  // the end of the 2-rank run.
  std::string line_a, line_b;
  std::size_t rows = 0, imbalance_column = 0;
  double imbalance = 0.0;
  while (std::getline(a, line_a)) {
    ASSERT_TRUE(std::getline(b, line_b)) << "the 2-rank monitor is shorter";
    if (line_a.empty() || !(std::isdigit(static_cast<unsigned char>(line_a[0])) || line_a[0] == '-')) {
      EXPECT_EQ(line_a, line_b);  // header and comments
      const std::size_t at = line_a.find(",rank_imbalance");
      if (at != std::string::npos)
        imbalance_column = static_cast<std::size_t>(std::count(line_a.begin(), line_a.begin() + at, ',')) + 1;
      continue;
    }
    ASSERT_GT(imbalance_column, 0u) << "no rank_imbalance column in the header";
    std::istringstream fa(line_a), fb(line_b);
    std::string va, vb;
    for (std::size_t column = 0; std::getline(fa, va, ','); ++column) {
      ASSERT_TRUE(std::getline(fb, vb, ',')) << line_b;
      const double x = std::stod(va), y = std::stod(vb);
      if (column == imbalance_column) {
        EXPECT_EQ(x, 1.0);
        EXPECT_GE(y, 1.0);
        EXPECT_LE(y, 2.0);
        imbalance = y;
        continue;
      }
      EXPECT_LE(std::abs(x - y), 1e-12 * std::abs(x)) << line_a << "\n" << line_b;
    }
    ++rows;
  }
  const std::size_t at = r.output.rfind("imbalance max/mean ");
  ASSERT_NE(at, std::string::npos) << r.output;
  EXPECT_NEAR(imbalance, std::stod(r.output.substr(at + 19)), 5e-4) << "the last row against the log's summary";
  EXPECT_FALSE(std::getline(b, line_b)) << "the 2-rank monitor is longer";
  EXPECT_GE(rows, 30u);
  fs::remove_all(serial);
  fs::remove_all(parallel);
}

// A restart written by 2 ranks (collectively), continued on 1 rank and on 4 ranks, ends where the
// uninterrupted 2-rank run ends.
TEST(DemMpi, RestartFromTwoRanksContinuesOnOne) {
  const fs::path whole = fresh_dir("restart_whole");
  const fs::path split = fresh_dir("restart_split");
  const fs::path split4 = fresh_dir("restart_split4");
  const RunResult a = run_case(whole, 2, {"NODESI=2", "NODESJ=1"});
  ASSERT_EQ(a.exit_code, 0) << a.output;
  const RunResult first = run_case(split, 2, {"NODESI=2", "NODESJ=1", "TSTOP=0.03"});
  ASSERT_EQ(first.exit_code, 0) << first.output;
  ASSERT_TRUE(fs::exists(split / "POUR_RES.h5"));
  // Written collectively (every rank its particles and pairs, no gather on rank 0).
  EXPECT_EQ(runs::collective_restart_problems(split, "POUR", 2), "");
  for (const fs::directory_entry& entry : fs::directory_iterator(split))
    fs::copy(entry.path(), split4 / entry.path().filename(), fs::copy_options::overwrite_existing);
  const RunResult second = run_case(split, 0, {"RUN_TYPE=RESTART_1"});
  ASSERT_EQ(second.exit_code, 0) << second.output;
  expect_same(read_snapshot(final_snapshot(whole)), read_snapshot(final_snapshot(split)), "restart 2 -> 1 ranks");
  // The same file continued on 4 ranks (blocks), which writes its final restart collectively.
  const RunResult four = run_case(split4, 4, {"RUN_TYPE=RESTART_1", "NODESI=2", "NODESJ=1", "NODESK=2"});
  ASSERT_EQ(four.exit_code, 0) << four.output;
  expect_same(read_snapshot(final_snapshot(whole)), read_snapshot(final_snapshot(split4)), "restart 2 -> 4 ranks");
  EXPECT_EQ(runs::collective_restart_problems(split4, "POUR", 4), "");
  fs::remove_all(whole);
  fs::remove_all(split);
  fs::remove_all(split4);
}

// A serial restart keeps the serial (list-order) history layout and continues on 2 ranks.
TEST(DemMpi, RestartFromOneRankContinuesOnTwo) {
  const fs::path whole = fresh_dir("restart12_whole");
  const fs::path split = fresh_dir("restart12_split");
  const RunResult a = run_case(whole, 2, {"NODESI=2", "NODESJ=1"});
  ASSERT_EQ(a.exit_code, 0) << a.output;
  const RunResult first = run_case(split, 0, {"TSTOP=0.03"});
  ASSERT_EQ(first.exit_code, 0) << first.output;
  EXPECT_EQ(runs::read_restart_particles(split / "POUR_RES.h5").history_layout, "list");
  EXPECT_EQ(slurp(split / "POUR.LOG").find("restart written collectively"), std::string::npos);
  // The check of the collective restart tells this (serial-format, rank-0) file from one.
  EXPECT_NE(runs::collective_restart_problems(split, "POUR", 2), "");
  const RunResult second = run_case(split, 2, {"RUN_TYPE=RESTART_1", "NODESI=2", "NODESJ=1"});
  ASSERT_EQ(second.exit_code, 0) << second.output;
  expect_same(read_snapshot(final_snapshot(whole)), read_snapshot(final_snapshot(split)), "restart 1 -> 2 ranks");
  fs::remove_all(whole);
  fs::remove_all(split);
}

// A 2-rank run killed inside its second restart write (TRIBOFIX_FAULT_INJECT: rank 0 SIGKILLs
// itself in the serial pass, mpirun ends rank 1) keeps the first restart (t = 0.02 s) whole,
// and continuing it on 2 ranks ends where the uninterrupted run ends.
TEST(DemMpi, RestartKilledWhileWritingKeepsThePreviousOne) {
  const fs::path whole = fresh_dir("restart_kill_whole");
  const fs::path killed = fresh_dir("restart_kill");
  const RunResult a = run_case(whole, 2, {"NODESI=2", "NODESJ=1"});
  ASSERT_EQ(a.exit_code, 0) << a.output;
  ::setenv("TRIBOFIX_FAULT_INJECT", "kill-during-restart-write:2", 1);
  const RunResult first = run_case(killed, 2, {"NODESI=2", "NODESJ=1", "RES_DT=0.02"});
  ::unsetenv("TRIBOFIX_FAULT_INJECT");
  ASSERT_NE(first.exit_code, 0) << first.output;
  bool temporary = false;
  for (const fs::directory_entry& entry : fs::directory_iterator(killed))
    temporary = temporary || entry.path().filename().string().rfind("POUR_RES.h5.tmp.", 0) == 0;
  EXPECT_TRUE(temporary) << "the kill did not hit the restart write";
  const hid_t h5 = H5Fopen((killed / "POUR_RES.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(h5, 0) << "the first restart was lost";
  double time = -1.0;
  const hid_t run = H5Gopen2(h5, "run", H5P_DEFAULT);
  const hid_t attr = H5Aopen(run, "time", H5P_DEFAULT);
  H5Aread(attr, H5T_NATIVE_DOUBLE, &time);
  H5Aclose(attr);
  H5Gclose(run);
  H5Fclose(h5);
  EXPECT_NEAR(time, 0.02, 1e-12);
  EXPECT_EQ(runs::collective_restart_problems(killed, "POUR", 2), "");
  const RunResult second = run_case(killed, 2, {"RUN_TYPE=RESTART_1", "NODESI=2", "NODESJ=1", "RES_DT=0.02"});
  ASSERT_EQ(second.exit_code, 0) << second.output;
  expect_same(read_snapshot(final_snapshot(whole)), read_snapshot(final_snapshot(killed)), "killed restart 2 -> 2");
  fs::remove_all(whole);
  fs::remove_all(killed);
}

// The snapshots of a parallel run are written collectively (every rank its owned rows, no
// gather) in the serial format: the XDMF index is the same text, every snapshot has the same
// datasets with the same shapes and attributes, xdmf/vertices is 0..n-1, and the particles are
// the serial run's (sorted by id: the file holds rank 0's rows, then rank 1's).
TEST(DemMpi, SnapshotsHaveTheSerialFormat) {
  const fs::path serial = fresh_dir("snapshot_serial");
  const fs::path parallel = fresh_dir("snapshot_np2");
  ASSERT_EQ(run_case(serial, 0, {"TSTOP=0.03", "PART_SNAPSHOT_DT=0.01"}).exit_code, 0);
  const RunResult r = run_case(parallel, 2, {"TSTOP=0.03", "PART_SNAPSHOT_DT=0.01", "NODESI=2", "NODESJ=1"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(slurp(serial / "POUR_particles.xmf"), slurp(parallel / "POUR_particles.xmf"));
  for (int number = 0; number <= 3; ++number) {
    char name[40];
    std::snprintf(name, sizeof name, "POUR_particles_%06d.h5", number);
    ASSERT_TRUE(fs::exists(parallel / name)) << name;
    const hid_t a = H5Fopen((serial / name).c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    const hid_t b = H5Fopen((parallel / name).c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    ASSERT_GE(a, 0);
    ASSERT_GE(b, 0);
    H5G_info_t info_a{}, info_b{};
    H5Gget_info(a, &info_a);
    H5Gget_info(b, &info_b);
    EXPECT_EQ(info_a.nlinks, info_b.nlinks) << name;
    for (hsize_t k = 0; k < info_a.nlinks; ++k) {
      char link[128] = {};
      H5Lget_name_by_idx(a, ".", H5_INDEX_NAME, H5_ITER_INC, k, link, sizeof link, H5P_DEFAULT);
      if (std::string(link) == "xdmf") continue;
      const hid_t da = H5Dopen2(a, link, H5P_DEFAULT), db = H5Dopen2(b, link, H5P_DEFAULT);
      ASSERT_GE(db, 0) << name << ": no dataset " << link;
      const hid_t sa = H5Dget_space(da), sb = H5Dget_space(db);
      hsize_t dims_a[2] = {0, 0}, dims_b[2] = {0, 0};
      EXPECT_EQ(H5Sget_simple_extent_dims(sa, dims_a, nullptr), H5Sget_simple_extent_dims(sb, dims_b, nullptr)) << link;
      EXPECT_EQ(dims_a[0], dims_b[0]) << link;
      EXPECT_EQ(dims_a[1], dims_b[1]) << link;
      H5Sclose(sa);
      H5Sclose(sb);
      H5Dclose(da);
      H5Dclose(db);
    }
    for (const char* attribute : {"count", "nstep", "format_version"}) {
      long long va = -1, vb = -2;
      const hid_t xa = H5Aopen(a, attribute, H5P_DEFAULT), xb = H5Aopen(b, attribute, H5P_DEFAULT);
      H5Aread(xa, H5T_NATIVE_LLONG, &va);
      H5Aread(xb, H5T_NATIVE_LLONG, &vb);
      H5Aclose(xa);
      H5Aclose(xb);
      EXPECT_EQ(va, vb) << name << ": " << attribute;
    }
    const auto vertices = read_dataset<long long>(b, "xdmf/vertices", H5T_NATIVE_LLONG);
    std::vector<long long> expected(vertices.size());
    std::iota(expected.begin(), expected.end(), 0LL);
    EXPECT_EQ(vertices, expected) << name;
    H5Fclose(a);
    H5Fclose(b);
    expect_same(read_snapshot(serial / name), read_snapshot(parallel / name), std::string("snapshot ") + name);
  }
  for (const fs::directory_entry& entry : fs::directory_iterator(parallel))  // renamed into place, none left
    EXPECT_EQ(entry.path().filename().string().find(".tmp"), std::string::npos) << entry.path();
  fs::remove_all(serial);
  fs::remove_all(parallel);
}

// Dynamic load balance (DLB_DT, DLB_IMBALANCE): the METIS map of the initial lattice (spread
// over the box) is out of balance once the bed has settled at the bottom; the check at 0.02 s
// re-partitions (logged with the imbalance before and after), and the trajectories are those
// of the serial run as for the fixed maps (the re-partition is a global rebuild onto a new map).
TEST(DemMpi, LoadBalanceRepartitionsAndKeepsTheTrajectories) {
  const Particles& reference = serial_reference();
  const fs::path dir = fresh_dir("np2_metis_dlb");
  const RunResult r = run_case(dir, 2, {"DOMAIN_DECOMPOSITION=METIS", "DLB_DT=0.01", "DLB_IMBALANCE=1.05"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string log = slurp(dir / "POUR.LOG");
  EXPECT_NE(log.find("load check at t = 1.000000E-02 s"), std::string::npos) << log;
  const std::size_t at = log.find("re-partitioned (METIS), now 2 ranks");
  ASSERT_NE(at, std::string::npos) << log;
  // The imbalance after the re-partition (the last figure of that line) is below the threshold.
  const std::string line = log.substr(at, log.find('\n', at) - at);
  const std::size_t figure = line.rfind("imbalance max/mean ");
  ASSERT_NE(figure, std::string::npos) << line;
  EXPECT_LT(std::stod(line.substr(figure + 19)), 1.05) << line;
  expect_same(reference, read_snapshot(final_snapshot(dir)), "np2_metis_dlb");
  fs::remove_all(dir);
}

// Particles leaving through an outlet (a PO hole in the floor): each owner removes its own (the
// ghosts are never checked), every rank rebuilds, and the run drains as the serial run does:
// the same particles remain, and the monitor's outflow count is the serial run's.
TEST(DemMpi, OutletDrainsAsTheSerialRun) {
  const std::vector<std::string> outlet = {"BC_TYPE(1)=PO",  "BC_X_W(1)=0.006", "BC_X_E(1)=0.014", "BC_Y_S(1)=0.0",
                                           "BC_Y_N(1)=0.0",  "BC_Z_B(1)=0.006", "BC_Z_T(1)=0.014"};
  const fs::path serial = fresh_dir("outlet_serial");
  ASSERT_EQ(run_case(serial, 0, outlet).exit_code, 0);
  const auto last_outflows = [](const fs::path& dir) {
    std::istringstream rows(slurp(dir / "POUR_monitor.csv"));
    std::string line, last;
    std::size_t column = 0;  // outflows, by the header
    while (std::getline(rows, line)) {
      if (line.starts_with("time,")) {
        const std::size_t at = line.find(",outflows");
        column = at == std::string::npos ? 0 : static_cast<std::size_t>(std::count(line.begin(), line.begin() + at, ',')) + 1;
      } else if (!line.empty()) {
        last = line;
      }
    }
    std::istringstream fields(last);
    std::string field;
    for (std::size_t c = 0; c <= column && std::getline(fields, field, ','); ++c) {
    }
    return column ? std::stod(field) : -1.0;
  };
  // The per-step outlet notes of every rank reach rank 0's log ("rank r: " for the others):
  // their counts add up to the outflows.
  const auto logged_outflows = [](const fs::path& dir) {
    std::istringstream lines(slurp(dir / "POUR.LOG"));
    std::string line;
    double sum = 0.0;
    while (std::getline(lines, line)) {
      const std::size_t at = line.find(" particle(s) left through outlet");
      if (at == std::string::npos) continue;
      const std::size_t from = line.find_last_of(' ', at == 0 ? 0 : at - 1);
      sum += std::stod(line.substr(from == std::string::npos ? 0 : from + 1, at));
    }
    return sum;
  };
  const double drained = last_outflows(serial);
  EXPECT_GT(drained, 100.0);  // the hole drains a good part of the 2750
  EXPECT_EQ(logged_outflows(serial), drained);
  const Particles reference = read_snapshot(final_snapshot(serial));
  for (const Layout& layout : {Layout{"outlet_np2_slabs", 2, {"JMAX=5"}},
                               Layout{"outlet_np4_blocks", 4, {"NODESI=2", "NODESJ=1", "NODESK=2"}}}) {
    std::vector<std::string> args = outlet;
    args.insert(args.end(), layout.overrides.begin(), layout.overrides.end());
    const fs::path dir = fresh_dir(layout.name);
    const RunResult r = run_case(dir, layout.ranks, args);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_EQ(last_outflows(dir), drained) << layout.name;
    EXPECT_EQ(logged_outflows(dir), drained) << layout.name;
    // 2 x 2 blocks around the hole's centre: every rank drains particles, rank 3's lines too.
    if (layout.ranks == 4) {
      EXPECT_NE(slurp(dir / "POUR.LOG").find("rank 3: "), std::string::npos) << layout.name;
    }
    expect_same(reference, read_snapshot(final_snapshot(dir)), layout.name);
    fs::remove_all(dir);
  }
  fs::remove_all(serial);
}

// Cases the parallel path does not support stop before work at 2 ranks: exit 1, a message.
TEST(DemMpi, UnsupportedCasesStopCleanly) {
  {
    const fs::path dir = fresh_dir("refuse_verlet");
    const RunResult r = run_case(dir, 2, {"DES_INTG_METHOD=VELOCITY_VERLET"});
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_NE(r.output.find("VELOCITY_VERLET' is not parallel yet"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(dir / "POUR_particles_000000.h5"));
    fs::remove_all(dir);
  }
  {
    // NODESI x NODESJ x NODESK must equal the rank count (MFIX's rule), on every rank alike.
    const fs::path dir = fresh_dir("refuse_nodes");
    const RunResult r = run_case(dir, 2, {"NODESI=3"});
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_NE(r.output.find("NODESI"), std::string::npos) << r.output;
    fs::remove_all(dir);
  }
  // A stop inside the substeps of one rank (the overlap limit, reached first where the bed lands
  // hardest) meets the others in a per-substep message, with the pairs once (two messages per
  // substep) and twice: every rank stops, with the failing rank's message, and none hangs.
  for (const char* pairs : {"DES_CROSS_RANK_PAIRS=ONCE", "DES_CROSS_RANK_PAIRS=TWICE"}) {
    const fs::path dir = fresh_dir("overlap_stop");
    const RunResult r = run_case(dir, 2, {"JMAX=5", "DES_OVERLAP_ABORT=0.02", pairs});
    EXPECT_EQ(r.exit_code, 1) << pairs << "\n" << r.output;
    EXPECT_NE(r.output.find("above the 2% at which the run stops (DES_OVERLAP_ABORT)"), std::string::npos)
        << pairs << "\n" << r.output;
    fs::remove_all(dir);
  }
}

}  // namespace
