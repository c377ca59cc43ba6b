// BC regions as DEM walls and outlets (issue 3 item 3): region parsing and its errors
// (model/geometry/boundary_regions.h), walls with holes, outflows against escapes, and the
// particle bookkeeping in = remaining + outflows + escapes.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "des/contact/collision_time.h"
#include "des/dem_setup.h"
#include "des/dem_solver.h"
#include "des/io/output_keywords.h"
#include "model/geometry/boundary_regions.h"
#include "model/input/core_keywords.h"
#include "model/input/mfix_parser.h"
#include "model/run/module_table.h"

using namespace tribofix;
using namespace tribofix::des;

namespace {

// run::build_registry() with the BC region keywords marked implemented: the registry rows in
// model/input/keywords/boundary_conditions.cpp still say "not implemented", which the parser
// refuses before any region rule is checked. With the rows switched this changes nothing.
const input::KeywordRegistry& registry() {
  static const std::vector<tfx_keyword_spec> bc_rows = [] {
    const auto table = input::boundary_condition_keywords();
    std::vector<tfx_keyword_spec> rows(table.begin(), table.end());
    for (tfx_keyword_spec& row : rows)
      for (const char* name : {"BC_TYPE", "BC_X_W", "BC_X_E", "BC_Y_S", "BC_Y_N", "BC_Z_B", "BC_Z_T", "BC_EP_G",
                               "BC_EP_S", "BC_PO_APPLY_TO_DES"})
        if (std::string(row.name) == name) row.status = TFX_KW_IMPLEMENTED;
    return rows;
  }();
  static const input::KeywordRegistry built = [] {
    input::KeywordRegistry r;
    for (auto table : {input::run_control_keywords(), input::physics_keywords(), input::geometry_keywords(),
                       input::gas_keywords(), input::solids_keywords(), input::des_keywords(),
                       input::initial_condition_keywords(), input::numerics_keywords(), input::output_keywords(),
                       input::parallel_keywords(), input::deprecated_keywords()})
      r.add(table, "core");
    r.add(bc_rows, "core");
    r.add(des::dem_keywords(), "des");
    r.add(des::io::des_output_keywords(), "des");
    for (const usr::ModuleEntry& module : run::builtin_modules()) r.add(module.keywords, module.name);
    return r;
  }();
  return built;
}

constexpr const char* kBox =
    "X_MIN = 0.0  X_MAX = 0.1\n"
    "Y_MIN = 0.0  Y_MAX = 0.1\n"
    "Z_MIN = 0.0  Z_MAX = 0.1\n";  // lines 1-3

struct Parsed {
  input::Deck deck{registry()};
  input::Diagnostics diagnostics;
  Domain domain;
  explicit Parsed(const std::string& bc_lines) {
    input::parse_mfix_text(std::string(kBox) + bc_lines, "mfix.dat", deck, diagnostics);
    EXPECT_FALSE(diagnostics.has_errors()) << all();  // the parser itself has nothing to say
    domain = Domain::from_deck(deck, "mfix.dat", diagnostics);
  }
  std::string all() const {
    std::string text;
    for (const auto& d : diagnostics.all()) text += d.format() + "\n";
    return text;
  }
  bool reported(const std::string& start) const {
    for (const auto& d : diagnostics.all())
      if (d.format().rfind(start, 0) == 0) return true;
    return false;
  }
};

std::vector<geometry::BoundaryRegion> regions_of(const std::string& bc_lines, input::Diagnostics& diagnostics) {
  input::Deck deck{registry()};
  input::parse_mfix_text(std::string(kBox) + bc_lines, "mfix.dat", deck, diagnostics);
  return geometry::boundary_regions_from_deck(deck, {{0, 0, 0}, {0.1, 0.1, 0.1}}, "mfix.dat", diagnostics);
}

class NoHooks final : public DesHooks {
 public:
  bool call(DesCallPoint, double, double) override { return true; }
  bool wants_contact_events() const override { return false; }
  bool contact_events(std::span<const tfx_contact_event>) override { return true; }
};

constexpr double kRadius = 0.005;
constexpr double kDensity = 2500.0;
constexpr double kG = 9.81;
constexpr double kRestitution = 0.9;

// Particles with their bottoms h0 above the z- face at the given (x, y); z is up.
DemSolver drop(Domain domain, const std::vector<std::array<double, 2>>& at, double h0) {
  ParticleStore store;
  for (const auto& xy : at) store.add(xy[0], xy[1], h0 + kRadius, kRadius, kDensity, 1);
  const contact::PairContact p = contact::make_lsd(1.0e5, 2.0 / 7.0, 0.5, kRestitution, 0.0, 0.0);
  DemSettings settings;
  settings.collision_time = contact::lsd_collision_time(p, store.real(Real::Mass)[0]);
  settings.dtsolid = settings.collision_time / 100.0;
  settings.skin = 0.2 * kRadius;
  return DemSolver(std::move(store), std::move(domain), contact::ContactTable(1, {p}, {p}), settings);
}

geometry::BoundaryRegion bottom_region(int bc, geometry::BcType type, double x_lo, double x_hi) {
  geometry::BoundaryRegion r;
  r.index = bc;
  r.type = type;
  r.lo = {x_lo, 0.0, 0.0};
  r.hi = {x_hi, 0.1, 0.0};
  r.face = geometry::BoxFace::Bottom;
  return r;
}

// Runs until t_end in steps of 20 substeps; returns the largest height of the bottom of the
// particle with the given id after its first upward velocity (its rebound apex), or -1.
double run_and_apex(DemSolver& dem, double t_end, std::int64_t id) {
  NoHooks hooks;
  dem.prepare(false);
  double t = 0.0, apex = -1.0;
  bool rising = false;
  const double step = 20 * dem.settings().dtsolid;
  while (t < t_end) {
    EXPECT_TRUE(dem.advance(t, step, {0.0, 0.0, -kG}, hooks)) << dem.failure();
    t += step;
    const ParticleStore& p = dem.particles();
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (p.integer(Int::Id)[i] != id) continue;
      if (p.real(Real::VZ)[i] > 0.0) rising = true;
      if (rising) apex = std::max(apex, p.real(Real::Z)[i] - kRadius);
    }
  }
  return apex;
}

}  // namespace

// ---------------------------------------------------------------- region parsing

TEST(BoundaryRegions, PlanesOnFacesAndVolumes) {
  input::Diagnostics d;
  const auto regions = regions_of(
      "BC_TYPE(2) = 'PO'  BC_X_W(2) = 0.0  BC_X_E(2) = 0.05  BC_Y_S(2) = 0.0  BC_Y_N(2) = 0.1\n"
      "BC_Z_B(2) = 0.0  BC_Z_T(2) = 0.0\n"
      "BC_TYPE(1) = 'NSW'  BC_X_W(1) = 0.1  BC_X_E(1) = 0.1  BC_Y_S(1) = 0.0  BC_Y_N(1) = 0.1\n"
      "BC_Z_B(1) = 0.0  BC_Z_T(1) = 0.1\n"
      "BC_TYPE(7) = 'FSW'  BC_X_W(7) = 0.02  BC_X_E(7) = 0.04  BC_Y_S(7) = 0.0  BC_Y_N(7) = 0.1\n"
      "BC_Z_B(7) = 0.0  BC_Z_T(7) = 0.01\n"
      "BC_TYPE(9) = 'DUMMY'  BC_X_W(9) = 5.0\n",
      d);
  ASSERT_FALSE(d.has_errors());
  ASSERT_EQ(regions.size(), 3u);  // in index order, DUMMY left out
  EXPECT_EQ(regions[0].index, 1);
  EXPECT_EQ(regions[0].type, geometry::BcType::NoSlipWall);
  EXPECT_EQ(regions[0].face, geometry::BoxFace::East);
  EXPECT_EQ(regions[1].index, 2);
  EXPECT_EQ(regions[1].type, geometry::BcType::PressureOutflow);
  EXPECT_EQ(regions[1].face, geometry::BoxFace::Bottom);
  EXPECT_TRUE(regions[1].is_plane());
  EXPECT_EQ(regions[1].where.line, 4);
  EXPECT_TRUE(regions[1].covers(0.05, 0.1, 123.0));   // closed bounds, the normal axis is not tested
  EXPECT_FALSE(regions[1].covers(0.0500001, 0.05, 0.0));
  EXPECT_EQ(regions[2].face, geometry::BoxFace::Internal);
  EXPECT_TRUE(regions[2].is_volume());
}

TEST(BoundaryRegions, RoundOffIsSnappedOntoTheFace) {
  input::Diagnostics d;
  const auto regions = regions_of(
      "BC_TYPE(1) = 'MO'  BC_X_W(1) = 0.0  BC_X_E(1) = 0.1  BC_Y_S(1) = @(0.3/3)  BC_Y_N(1) = 0.1\n"
      "BC_Z_B(1) = 0.0  BC_Z_T(1) = 0.1\n",
      d);
  ASSERT_FALSE(d.has_errors());
  ASSERT_EQ(regions.size(), 1u);
  EXPECT_EQ(regions[0].face, geometry::BoxFace::North);
  EXPECT_EQ(regions[0].lo[1], 0.1);
}

TEST(BoundaryRegions, ErrorsNameLineKeywordAndWhatWasExpected) {
  struct Bad {
    const char* lines;
    const char* start;  // file:line: KEYWORD:
    const char* words;  // in the message
  };
  const Bad cases[] = {
      {"BC_TYPE(1) = 'NSW'\nBC_X_W(1) = 0.0  BC_X_E(1) = 0.2\nBC_Y_S(1) = 0.0  BC_Y_N(1) = 0.1\n"
       "BC_Z_B(1) = 0.0  BC_Z_T(1) = 0.0\n",
       "mfix.dat:5: BC_X_E: ", "outside the domain; expected X_MIN <= BC_X_E <= X_MAX"},
      {"BC_TYPE(1) = 'NSW'\nBC_X_W(1) = 0.08\nBC_X_E(1) = 0.02\nBC_Y_S(1) = 0.0  BC_Y_N(1) = 0.1\n"
       "BC_Z_B(1) = 0.0  BC_Z_T(1) = 0.0\n",
       "mfix.dat:6: BC_X_E: ", "is less than BC_X_W(1) = 0.08; expected BC_X_W <= BC_X_E"},
      {"BC_TYPE(3) = 'PO'\nBC_X_W(3) = 0.0  BC_X_E(3) = 0.1\nBC_Y_S(3) = 0.0  BC_Y_N(3) = 0.1\n"
       "BC_Z_B(3) = 0.0  BC_Z_T(3) = 0.02\n",
       "mfix.dat:4: BC_TYPE: ", "is a volume; a flow BC must be a plane"},
      {"BC_TYPE(3) = 'MI'\nBC_X_W(3) = 0.0  BC_X_E(3) = 0.1\nBC_Y_S(3) = 0.0  BC_Y_N(3) = 0.1\n"
       "BC_Z_B(3) = 0.05\nBC_Z_T(3) = 0.05\n",
       "mfix.dat:7: BC_Z_B: ", "is a plane inside the box at z = 0.05; expected a flow BC on the domain boundary"},
      {"BC_X_W(4) = 0.0  BC_X_E(4) = 0.1  BC_Y_S(4) = 0.0  BC_Y_N(4) = 0.1  BC_Z_B(4) = 0.0  BC_Z_T(4) = 0.0\n",
       "mfix.dat:4: BC_X_W: ", "has coordinates but no BC_TYPE; expected BC_TYPE(4) ="},
      {"BC_TYPE(5) = 'NSW'  BC_X_W(5) = 0.0  BC_X_E(5) = 0.1  BC_Y_S(5) = 0.0  BC_Y_N(5) = 0.1  BC_Z_B(5) = 0.0\n",
       "mfix.dat: BC_Z_T: ", "has no BC_Z_T(5)"},
      {"BC_TYPE(6) = 'NSW'  BC_X_W(6) = 0.0  BC_X_E(6) = 0.0  BC_Y_S(6) = 0.0  BC_Y_N(6) = 0.0\n"
       "BC_Z_B(6) = 0.0  BC_Z_T(6) = 0.1\n",
       "mfix.dat:4: BC_TYPE: ", "is a line or a point"},
      {"BC_TYPE(1) = 'CG_NSW'  BC_X_W(1) = 0.0\n", "mfix.dat:4: BC_TYPE: ", "is a cut-cell BC"},
      {"BC_TYPE(1) = 'PO'  BC_X_W(1) = 0.0  BC_X_E(1) = 0.06  BC_Y_S(1) = 0.0  BC_Y_N(1) = 0.1\n"
       "BC_Z_B(1) = 0.0  BC_Z_T(1) = 0.0\n"
       "BC_TYPE(2) = 'NSW'  BC_X_W(2) = 0.05  BC_X_E(2) = 0.1  BC_Y_S(2) = 0.0  BC_Y_N(2) = 0.1\n"
       "BC_Z_B(2) = 0.0  BC_Z_T(2) = 0.0\n",
       "mfix.dat:6: BC_TYPE: ", "BC region 2 (NO_SLIP_WALL) overlaps BC region 1 (P_OUTFLOW) on the z- face"},
  };
  for (const Bad& c : cases) {
    input::Diagnostics d;
    (void)regions_of(c.lines, d);
    bool found = false;
    for (const auto& diag : d.all())
      found = found || (diag.format().rfind(c.start, 0) == 0 && diag.format().find(c.words) != std::string::npos);
    std::string all;
    for (const auto& diag : d.all()) all += diag.format() + "\n";
    EXPECT_TRUE(found) << "expected '" << c.start << "... " << c.words << "' in\n" << all;
  }
}

TEST(BoundaryRegions, TypeWithoutCoordinatesIsIgnoredWithAWarning) {
  input::Diagnostics d;
  const auto regions = regions_of("BC_TYPE(8) = 'PO'\n", d);
  EXPECT_TRUE(regions.empty());
  EXPECT_FALSE(d.has_errors());
  ASSERT_EQ(d.all().size(), 1u);
  EXPECT_EQ(d.all()[0].severity, input::Severity::Warning);
  EXPECT_NE(d.all()[0].format().find("mfix.dat:4: warning: BC_TYPE: "), std::string::npos) << d.all()[0].format();
}

// ---------------------------------------------------------------- what the particles see

constexpr const char* kBottomOutlet =
    "BC_TYPE(2) = 'PO'  BC_X_W(2) = 0.0  BC_X_E(2) = 0.05  BC_Y_S(2) = 0.0  BC_Y_N(2) = 0.1\n"
    "BC_Z_B(2) = 0.0  BC_Z_T(2) = 0.0\n";

TEST(WallRegions, OutletIsAHoleInTheDefaultWall) {
  Parsed p(kBottomOutlet);
  ASSERT_FALSE(p.diagnostics.has_errors()) << p.all();
  ASSERT_EQ(p.domain.walls.size(), 6u);
  ASSERT_EQ(p.domain.outlets.size(), 1u);
  const Wall& bottom = p.domain.walls[4];
  EXPECT_EQ(bottom.number, 5);
  EXPECT_FALSE(bottom.covers(0.025, 0.05, 0.0));  // over the outlet
  EXPECT_TRUE(bottom.covers(0.075, 0.05, 0.0));   // over the rest of the face
  EXPECT_TRUE(p.domain.walls[0].covers(0.0, 0.05, 0.05));  // other faces untouched
  EXPECT_EQ(p.domain.outlets[0].bc, 2);
  EXPECT_TRUE(p.domain.outlets[0].passed(0.025, 0.05, -1e-6));
  EXPECT_FALSE(p.domain.outlets[0].passed(0.025, 0.05, 1e-6));   // still inside
  EXPECT_FALSE(p.domain.outlets[0].passed(0.075, 0.05, -1e-6));  // through the wall part: an escape
}

TEST(WallRegions, ParticleBouncesOnTheWallAndFallsThroughTheOutlet) {
  const double h0 = 0.02;
  Parsed parsed(kBottomOutlet);
  ASSERT_FALSE(parsed.diagnostics.has_errors()) << parsed.all();
  // Particle 1 over the wall part, particle 2 over the outlet (its whole body inside it).
  DemSolver dem = drop(parsed.domain, {{{0.075, 0.05}}, {{0.025, 0.05}}}, h0);
  const double m = dem.particles().real(Real::Mass)[1];
  // Until particle 1 is near its apex: impact after t_f = sqrt(2 h0 / g), apex e t_f later.
  const double t_fall = std::sqrt(2.0 * h0 / kG);
  const double apex = run_and_apex(dem, t_fall * (1.0 + kRestitution), 1);
  // Bounce: apex e^2 h0 (DEM01, 2 % for the time step).
  EXPECT_NEAR(apex, kRestitution * kRestitution * h0, 0.02 * kRestitution * kRestitution * h0);
  // Fall-through: particle 2 left through BC 2 as an outflow, not an escape.
  ASSERT_EQ(dem.particles().size(), 1u);
  EXPECT_EQ(dem.particles().integer(Int::Id)[0], 1);
  EXPECT_EQ(dem.stats().outflows, 1);
  EXPECT_EQ(dem.stats().escapes, 0);
  ASSERT_EQ(dem.stats().outflows_by_outlet.size(), 1u);
  EXPECT_EQ(dem.stats().outflows_by_outlet[0], 1);
  EXPECT_DOUBLE_EQ(dem.stats().outflow_mass, m);
  EXPECT_TRUE(dem.take_warnings().empty());  // an outflow is no problem
}

TEST(WallRegions, OutflowIsReportedAsANoteWithTheBc) {
  Parsed parsed(kBottomOutlet);
  DemSolver dem = drop(parsed.domain, {{{0.025, 0.05}}}, 0.0);
  NoHooks hooks;
  dem.prepare(false);
  std::vector<std::string> notes;
  double t = 0.0;
  const double dt = 100 * dem.settings().dtsolid;
  for (int k = 0; k < 2000 && dem.particles().size() > 0; ++k, t += dt) {
    ASSERT_TRUE(dem.advance(t, dt, {0.0, 0.0, -kG}, hooks));
    for (auto& n : dem.take_notes()) notes.push_back(n);
  }
  ASSERT_EQ(notes.size(), 1u);
  EXPECT_NE(notes[0].find("1 particle(s) left through outlet BC 2 (P_OUTFLOW, wall 5)"), std::string::npos) << notes[0];
}

TEST(WallRegions, WithoutDefaultWallsOnlyWallRegionsStopParticles) {
  // BC_DEFAULT_WALLS = .F.: the bottom is a wall only for x >= 0.05 (NSW region); a particle over
  // the open half falls out as an escape.
  Parsed parsed(
      "BC_DEFAULT_WALLS = .F.\n"
      "BC_TYPE(1) = 'NSW'  BC_X_W(1) = 0.05  BC_X_E(1) = 0.1  BC_Y_S(1) = 0.0  BC_Y_N(1) = 0.1\n"
      "BC_Z_B(1) = 0.0  BC_Z_T(1) = 0.0\n");
  ASSERT_FALSE(parsed.diagnostics.has_errors()) << parsed.all();
  ASSERT_EQ(parsed.domain.walls.size(), 1u);  // the other five faces are open
  EXPECT_TRUE(parsed.domain.outlets.empty());
  const double h0 = 0.02;
  DemSolver dem = drop(parsed.domain, {{{0.075, 0.05}}, {{0.025, 0.05}}}, h0);
  const double apex = run_and_apex(dem, std::sqrt(2.0 * h0 / kG) * (1.0 + kRestitution), 1);
  EXPECT_NEAR(apex, kRestitution * kRestitution * h0, 0.02 * kRestitution * kRestitution * h0);
  EXPECT_EQ(dem.particles().size(), 1u);
  EXPECT_EQ(dem.stats().escapes, 1);
  EXPECT_EQ(dem.stats().outflows, 0);
}

TEST(WallRegions, MassInflowWithoutParticlesIsAWall) {
  // MI with gas that is not pure (BC_EP_G < 1) and no DEM solids: a wall for the particles (MFIX
  // makes STL facets of every non-cut-cell BC region and only drains through gas-only MIs).
  Parsed parsed(
      "BC_TYPE(3) = 'MI'  BC_X_W(3) = 0.0  BC_X_E(3) = 0.05  BC_Y_S(3) = 0.0  BC_Y_N(3) = 0.1\n"
      "BC_Z_B(3) = 0.0  BC_Z_T(3) = 0.0  BC_EP_G(3) = 0.9\n");
  ASSERT_FALSE(parsed.diagnostics.has_errors()) << parsed.all();
  EXPECT_TRUE(parsed.domain.outlets.empty());
  EXPECT_TRUE(parsed.domain.walls[4].covers(0.025, 0.05, 0.0));
  const double h0 = 0.02;
  DemSolver dem = drop(parsed.domain, {{{0.025, 0.05}}}, h0);
  const double apex = run_and_apex(dem, std::sqrt(2.0 * h0 / kG) * (1.0 + kRestitution), 1);
  EXPECT_NEAR(apex, kRestitution * kRestitution * h0, 0.02 * kRestitution * kRestitution * h0);
  EXPECT_EQ(dem.stats().outflows + dem.stats().escapes, 0);
}

TEST(WallRegions, GasOnlyMassInflowDrainsParticles) {
  // MFiX 25.2.1 check_bc_dem.f: an MI with BC_EP_G = 1 (and BC_PO_APPLY_TO_DES, default .T.)
  // is a DEM outlet, "to drain a fixed bed from the bottom even if there is gas inlet".
  Parsed parsed(
      "BC_TYPE(3) = 'MI'  BC_X_W(3) = 0.0  BC_X_E(3) = 0.05  BC_Y_S(3) = 0.0  BC_Y_N(3) = 0.1\n"
      "BC_Z_B(3) = 0.0  BC_Z_T(3) = 0.0  BC_EP_G(3) = 1.0\n");
  ASSERT_FALSE(parsed.diagnostics.has_errors()) << parsed.all();
  ASSERT_EQ(parsed.domain.outlets.size(), 1u);
  EXPECT_EQ(parsed.domain.outlets[0].type, "MASS_INFLOW");
  DemSolver dem = drop(parsed.domain, {{{0.025, 0.05}}}, 0.01);
  (void)run_and_apex(dem, 0.1, 1);
  EXPECT_EQ(dem.stats().outflows, 1);
  EXPECT_EQ(dem.stats().escapes, 0);
}

TEST(WallRegions, OutletSwitchedOffForParticlesIsAWall) {
  Parsed parsed(std::string(kBottomOutlet) + "BC_PO_APPLY_TO_DES(2) = .F.\n");
  ASSERT_FALSE(parsed.diagnostics.has_errors()) << parsed.all();
  EXPECT_TRUE(parsed.domain.outlets.empty());
  EXPECT_TRUE(parsed.domain.walls[4].covers(0.025, 0.05, 0.0));
}

TEST(WallRegions, RefusedForParticles) {
  Parsed pi("BC_TYPE(1) = 'PI'  BC_X_W(1) = 0.0  BC_X_E(1) = 0.1  BC_Y_S(1) = 0.1  BC_Y_N(1) = 0.1\n"
            "BC_Z_B(1) = 0.0  BC_Z_T(1) = 0.1\n");
  EXPECT_TRUE(pi.reported("mfix.dat:4: BC_TYPE: BC region 1 (P_INFLOW) is not supported with DEM particles")) << pi.all();
  Parsed inlet("BC_TYPE(1) = 'MI'  BC_X_W(1) = 0.0  BC_X_E(1) = 0.1  BC_Y_S(1) = 0.1  BC_Y_N(1) = 0.1\n"
               "BC_Z_B(1) = 0.0  BC_Z_T(1) = 0.1  BC_EP_S(1,1) = 0.3\n");
  EXPECT_TRUE(inlet.reported("mfix.dat:4: BC_TYPE: BC region 1 (MASS_INFLOW) brings in DEM solids")) << inlet.all();
  Parsed block("BC_TYPE(12) = 'NSW'  BC_X_W(12) = 0.02  BC_X_E(12) = 0.04  BC_Y_S(12) = 0.0  BC_Y_N(12) = 0.1\n"
               "BC_Z_B(12) = 0.0  BC_Z_T(12) = 0.03\n");
  EXPECT_TRUE(block.reported("mfix.dat:4: BC_TYPE: BC region 12 (NO_SLIP_WALL) lies inside the box (a blocked volume)"))
      << block.all();
}

TEST(WallRegions, EveryParticleIsRemainingOutflowOrEscape) {
  // BC_DEFAULT_WALLS = .F.; bottom: PO for x < 0.05, NSW for x > 0.05; nothing else. Five
  // particles over the outlet fall out (outflows), four over the wall stay, and three thrown
  // sideways through the open x+ face escape.
  const std::vector<ParticleBc> regions = {
      {bottom_region(1, geometry::BcType::PressureOutflow, 0.0, 0.05), ParticleBoundary::Outlet},
      {bottom_region(2, geometry::BcType::NoSlipWall, 0.05, 0.1), ParticleBoundary::Wall}};
  const Domain domain = Domain::with_regions({0, 0, 0}, {0.1, 0.1, 0.1}, false, regions);
  std::vector<std::array<double, 2>> at;
  for (int k = 0; k < 5; ++k) at.push_back({0.006 + 0.0105 * k, 0.02});  // outlet (centres up to x = 0.048)
  for (int k = 0; k < 4; ++k) at.push_back({0.06 + 0.0105 * k, 0.02});   // wall
  for (int k = 0; k < 3; ++k) at.push_back({0.07, 0.05 + 0.015 * k});    // thrown
  DemSolver dem = drop(domain, at, 0.01);
  double mass_in = 0.0;
  for (std::size_t i = 0; i < dem.particles().size(); ++i) mass_in += dem.particles().real(Real::Mass)[i];
  for (std::size_t i = 9; i < 12; ++i) dem.particles().real(Real::VX)[i] = 5.0;  // 0.03 m to go: out in 6 ms
  (void)run_and_apex(dem, 0.15, 1);
  const DemStats& s = dem.stats();
  EXPECT_EQ(s.outflows, 5);
  EXPECT_EQ(s.escapes, 3);
  EXPECT_EQ(dem.particles().size(), 4u);
  EXPECT_EQ(static_cast<long>(dem.particles().size()) + s.outflows + s.escapes, 12);
  double remaining = 0.0;
  for (std::size_t i = 0; i < dem.particles().size(); ++i) remaining += dem.particles().real(Real::Mass)[i];
  EXPECT_NEAR(remaining + s.outflow_mass + s.escaped_mass, mass_in, 1e-12 * mass_in);
  EXPECT_NEAR(s.outflow_mass, 5.0 / 12.0 * mass_in, 1e-12 * mass_in);  // equal particles
}

// The bad-input files tests/input/bad/bc_*.dat through the run's validators with the BC keywords
// enabled: each reports its "! expect: LINE KEYWORD", and nothing outside the BC rules fails
// (so that each file tests the rule it is named after). Through the executable they are
// refused by the parser for now (BC rows "not implemented") at the same lines.
TEST(WallRegions, BadInputFilesReportTheirExpectedLineAndKeyword) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(TRIBOFIX_SOURCE_DIR) / "tests" / "input" / "bad";
  int files = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind("bc_", 0) != 0 || entry.path().extension() != ".dat") continue;
    ++files;
    std::ifstream in(entry.path());
    std::stringstream text;
    text << in.rdbuf();
    input::Deck deck{registry()};
    input::Diagnostics d;
    input::parse_mfix_text(text.str(), name, deck, d);
    for (const input::Validator validate : run::input_validators()) validate(deck, name, d);
    std::string all;
    for (const auto& diag : d.all()) all += diag.format() + "\n";
    std::istringstream lines(text.str());
    std::string line;
    int expectations = 0;
    while (std::getline(lines, line)) {
      std::istringstream words(line);
      std::string bang, tag, keyword;
      int at = 0;
      words >> bang >> tag >> at >> keyword;
      if (bang != "!" || tag != "expect:") continue;
      ++expectations;
      const std::string wanted = name + ":" + std::to_string(at) + ": " + keyword + ": ";
      EXPECT_NE(all.find(wanted), std::string::npos) << "expected '" << wanted << "' in\n" << all;
    }
    EXPECT_EQ(expectations, 1) << name;
    for (const auto& diag : d.all()) {
      if (diag.severity != input::Severity::Error) continue;
      EXPECT_EQ(diag.keyword.rfind("BC_", 0), 0u) << name << ": an error outside the BC rules: " << diag.format();
    }
  }
  EXPECT_GE(files, 9);
}
