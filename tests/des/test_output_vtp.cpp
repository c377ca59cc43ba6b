// MFIX-style .vtp/.pvd particle files: file structure, region selection, keywords, restart
// continuation, and the input rules of the VTK keywords.
#include <cstring>

#include "des/io/output_validation.h"
#include "des/io/vtp_writer.h"
#include "output_test_support.h"

using namespace tribofix;
using tribofix::testing::output::DeckFixture;
using tribofix::testing::output::make_store;
using tribofix::testing::output::parse_xml;
using tribofix::testing::output::read_file;
using tribofix::testing::output::ScratchDir;
using tribofix::testing::output::XmlElement;
namespace fs = std::filesystem;

namespace {

// The XML part of a .vtp (up to the raw data) and its appended bytes.
struct Vtp {
  std::unique_ptr<XmlElement> root;
  std::string raw;  // after the '_' marker
  std::string error;
  const XmlElement& piece() const { return *root->children.front()->all("Piece").front(); }
  const XmlElement* array(const std::string& name) const {
    for (const XmlElement* a : root->children.front()->all("DataArray"))
      if (a->attributes.at("Name") == name) return a;
    return nullptr;
  }
  std::vector<double> reals(const std::string& name) const {
    const XmlElement* a = array(name);
    if (!a) return {};
    const std::size_t offset = std::stoul(a->attributes.at("offset"));
    std::uint64_t bytes = 0;
    std::memcpy(&bytes, raw.data() + offset, sizeof bytes);
    std::vector<double> out(bytes / sizeof(double));
    std::memcpy(out.data(), raw.data() + offset + sizeof bytes, bytes);
    return out;
  }
  std::vector<std::int64_t> ints(const std::string& name) const {
    const XmlElement* a = array(name);
    if (!a) return {};
    const std::size_t offset = std::stoul(a->attributes.at("offset"));
    std::uint64_t bytes = 0;
    std::memcpy(&bytes, raw.data() + offset, sizeof bytes);
    std::vector<std::int64_t> out(bytes / sizeof(std::int64_t));
    std::memcpy(out.data(), raw.data() + offset + sizeof bytes, bytes);
    return out;
  }
};

Vtp read_vtp(const fs::path& path) {
  const std::string text = read_file(path);
  Vtp v;
  const std::size_t marker = text.find("<AppendedData encoding=\"raw\">");
  const std::size_t underscore = text.find('_', marker);
  const std::string tail = "\n  </AppendedData>\n</VTKFile>\n";
  if (marker == std::string::npos || underscore == std::string::npos || text.size() < tail.size() ||
      text.compare(text.size() - tail.size(), tail.size(), tail) != 0) {
    v.error = "no appended data section or wrong ending";
    return v;
  }
  v.raw = text.substr(underscore + 1, text.size() - tail.size() - underscore - 1);
  v.root = parse_xml(text.substr(0, underscore) + "</AppendedData></VTKFile>", v.error);
  return v;
}

class VtpFiles : public ScratchDir {};

TEST_F(VtpFiles, FileIsWellFormedWithTheRightCountsAndValues) {
  des::ParticleStore store = make_store(6, {"des_usr_var(1)"});
  const std::vector<std::uint32_t> selected{0, 2, 5};
  const std::vector<des::io::VtpField> fields{
      {"Diameter", des::io::VtpField::Kind::Diameter, {}},
      {"Velocity", des::io::VtpField::Kind::Vector, {"vx", "vy", "vz"}},
      {"User Defined Var 1", des::io::VtpField::Kind::Real, {"des_usr_var(1)"}},
      {"Particle_ID", des::io::VtpField::Kind::Integer, {"id"}}};
  const fs::path file = dir_ / "P_0000.vtp";
  des::io::write_vtp_file(file, store, selected, fields, 0.5);
  ASSERT_EQ(read_file(file).rfind("<?xml version=\"1.0\"?>", 0), 0u);
  const Vtp v = read_vtp(file);
  ASSERT_TRUE(v.root) << v.error;
  const XmlElement& top = *v.root->children.front();
  EXPECT_EQ(top.attributes.at("type"), "PolyData");
  EXPECT_EQ(v.piece().attributes.at("NumberOfPoints"), "3");
  EXPECT_EQ(v.piece().attributes.at("NumberOfVerts"), "3");
  const std::vector<double> xyz = v.reals("coordinates");
  ASSERT_EQ(xyz.size(), 9u);
  const std::vector<double> d = v.reals("Diameter");
  const std::vector<double> vel = v.reals("Velocity");
  const std::vector<double> usr = v.reals("User Defined Var 1");
  const std::vector<std::int64_t> ids = v.ints("Particle_ID");
  for (std::size_t k = 0; k < 3; ++k) {
    const std::size_t i = selected[k];
    EXPECT_EQ(xyz[3 * k], store.real(des::Real::X)[i]);
    EXPECT_EQ(xyz[3 * k + 2], store.real(des::Real::Z)[i]);
    EXPECT_EQ(d[k], 2.0 * store.real(des::Real::Radius)[i]);
    EXPECT_EQ(vel[3 * k + 1], store.real(des::Real::VY)[i]);
    EXPECT_EQ(usr[k], store.column(*store.find_column("des_usr_var(1)"))[i]);
    EXPECT_EQ(ids[k], store.integer(des::Int::Id)[i]);
  }
  EXPECT_EQ(v.ints("connectivity"), (std::vector<std::int64_t>{0, 1, 2}));
  EXPECT_EQ(v.ints("offsets"), (std::vector<std::int64_t>{1, 2, 3}));
  // The last array ends where the raw data ends.
  const XmlElement* last = v.array("offsets");
  EXPECT_EQ(std::stoul(last->attributes.at("offset")) + 8 + 3 * 8, v.raw.size());
}

TEST_F(VtpFiles, EmptySelectionStillMakesAValidFile) {
  const fs::path file = dir_ / "E.vtp";
  des::io::write_vtp_file(file, make_store(3), {}, std::vector<des::io::VtpField>{}, 0.0);
  const Vtp v = read_vtp(file);
  ASSERT_TRUE(v.root) << v.error;
  EXPECT_EQ(v.piece().attributes.at("NumberOfPoints"), "0");
}

TEST_F(VtpFiles, RegionSelection) {
  des::ParticleStore store;
  // x = 0.1, 0.2, ..., 0.5, radius 0.02; phases 1, 2, 1, 2, 1.
  for (int i = 1; i <= 5; ++i) store.add(0.1 * i, 0.0, 0.0, 0.02, 1000.0, 1 + (i + 1) % 2);
  des::io::VtpSeriesSettings region;
  region.bounds[0] = 0.19;  // west
  region.bounds[1] = 0.41;  // east
  region.select_mode = 'C';
  EXPECT_EQ(des::io::select_particles(store, region), (std::vector<std::uint32_t>{1, 2, 3}));
  region.select_mode = 'P';  // whole particle inside: 0.2 - 0.02 < 0.19 is not
  EXPECT_EQ(des::io::select_particles(store, region), (std::vector<std::uint32_t>{2}));
  region.select_mode = 'I';  // touching: 0.1 + 0.02 < 0.19 is not, 0.5 - 0.02 > 0.41 is not
  EXPECT_EQ(des::io::select_particles(store, region), (std::vector<std::uint32_t>{1, 2, 3}));
  region.bounds[0] = 0.09;
  region.bounds[1] = 0.51;
  EXPECT_EQ(des::io::select_particles(store, region), (std::vector<std::uint32_t>{0, 1, 2, 3, 4}));
  region.phases = {true, false};  // phase 2 left out
  region.select_mode = 'C';
  EXPECT_EQ(des::io::select_particles(store, region), (std::vector<std::uint32_t>{0, 2, 4}));
}

const char* kTwoRegions =
    "RUN_NAME = 'RUN'\n"
    "WRITE_VTK_FILES = .T.\n"
    "VTK_DATA(1) = 'P'  VTK_FILEBASE(1) = 'ALL'  VTK_DT(1) = 0.1\n"
    "VTK_PART_DIAMETER(1) = .T.  VTK_PART_VEL(1) = .T.  VTK_PART_ID(1) = .T.  VTK_PART_PHASE_ID(1) = .T.\n"
    "VTK_PART_ANGULAR_VEL(1) = .T.  VTK_PART_DENSITY(1) = .T.\n"
    "VTK_DATA(2) = 'P'  VTK_FILEBASE(2) = 'LEFT'  VTK_DT(2) = 0.2\n"
    "VTK_X_W(2) = 0.0  VTK_X_E(2) = 0.025\n"
    "VTK_PART_VEL(2) = .T.\n";

TEST_F(VtpFiles, KeywordsMakeMfixNamedSeries) {
  DeckFixture input(kTwoRegions);
  ASSERT_FALSE(input.diagnostics.has_errors()) << input.messages();
  des::io::validate_particle_output(input.deck, "case.dat", input.diagnostics);
  ASSERT_FALSE(input.diagnostics.has_errors()) << input.messages();
  des::io::VtpOutput output(des::io::vtp_series_from_deck(input.deck, "RUN"), dir_);
  ASSERT_EQ(output.series().size(), 2u);
  output.start(0.0, 0.05, false);
  const des::ParticleStore store = make_store(6);  // x = 0.001 + 0.01 k
  int written = 0;
  for (int step = 0; step <= 4; ++step) written += output.maybe_write(store, 0.05 * step, 0.05);
  EXPECT_EQ(written, 3 + 2);  // ALL at 0, 0.1, 0.2; LEFT at 0, 0.2
  for (const char* name : {"ALL_0000.vtp", "ALL_0001.vtp", "ALL_0002.vtp", "ALL.pvd", "LEFT_0000.vtp",
                           "LEFT_0001.vtp", "LEFT.pvd"})
    EXPECT_TRUE(fs::exists(dir_ / name)) << name;
  const Vtp all = read_vtp(dir_ / "ALL_0001.vtp");
  ASSERT_TRUE(all.root) << all.error;
  EXPECT_EQ(all.piece().attributes.at("NumberOfPoints"), "6");
  for (const char* name : {"Diameter", "Velocity", "Angular_velocity", "Density", "Particle_ID", "Particle_Phase_ID"})
    EXPECT_TRUE(all.array(name)) << name;
  EXPECT_NEAR(all.reals("Density")[0], 2500.0, 1e-9);
  const Vtp left = read_vtp(dir_ / "LEFT_0001.vtp");
  ASSERT_TRUE(left.root) << left.error;
  EXPECT_EQ(left.piece().attributes.at("NumberOfPoints"), "3");  // x = 0.001, 0.011, 0.021
  EXPECT_FALSE(left.array("Diameter"));

  std::string error;
  const auto pvd = parse_xml(read_file(dir_ / "ALL.pvd"), error);
  ASSERT_TRUE(pvd) << error;
  const auto sets = pvd->children.front()->all("DataSet");
  ASSERT_EQ(sets.size(), 3u);
  EXPECT_EQ(sets[2]->attributes.at("file"), "ALL_0002.vtp");
  EXPECT_NEAR(std::stod(sets[2]->attributes.at("timestep")), 0.2, 1e-15);
}

TEST_F(VtpFiles, RestartKeepsEarlierFramesAndNumbersOn) {
  DeckFixture input(kTwoRegions);
  const des::ParticleStore store = make_store(2);
  {
    des::io::VtpOutput output(des::io::vtp_series_from_deck(input.deck, "RUN"), dir_);
    output.start(0.0, 0.05, false);
    for (int step = 0; step <= 6; ++step) output.maybe_write(store, 0.05 * step, 0.05);  // ALL 0..0.3
  }
  des::io::VtpOutput again(des::io::vtp_series_from_deck(input.deck, "RUN"), dir_);
  EXPECT_THROW(again.start(0.0, 0.05, false), std::runtime_error) << "a NEW run refuses existing VTK files";
  des::io::VtpOutput resumed(des::io::vtp_series_from_deck(input.deck, "RUN"), dir_);
  resumed.start(0.1, 0.05, true);  // restart at t = 0.1
  des::io::VtpSeries& all = resumed.series()[0];
  ASSERT_EQ(all.entries().size(), 2u);  // frames at 0 and 0.1 kept
  resumed.maybe_write(store, 0.15, 0.05);
  resumed.maybe_write(store, 0.2, 0.05);
  ASSERT_EQ(all.entries().size(), 3u);
  EXPECT_EQ(all.entries().back().file, "ALL_0002.vtp");
  EXPECT_EQ(resumed.series()[1].entries().back().file, "LEFT_0001.vtp");
}

TEST_F(VtpFiles, LegacyPrintDesData) {
  DeckFixture input("RUN_NAME = 'RUN'\nPRINT_DES_DATA = .T.\nSPX_DT(1) = 0.5\nVTP_DIR = 'vtp'  ! upper-cased as every string value without TFX_KW_KEEP_CASE\n");
  ASSERT_FALSE(input.diagnostics.has_errors()) << input.messages();
  des::io::validate_particle_output(input.deck, "case.dat", input.diagnostics);
  EXPECT_FALSE(input.diagnostics.has_errors()) << input.messages();
  des::io::VtpOutput output(des::io::vtp_series_from_deck(input.deck, "RUN"), dir_);
  ASSERT_EQ(output.series().size(), 1u);
  output.start(0.0, 0.25, false);
  const des::ParticleStore store = make_store(4, {"charge"});
  for (int step = 0; step <= 2; ++step) output.maybe_write(store, 0.25 * step, 0.25);
  EXPECT_TRUE(fs::exists(dir_ / "VTP" / "RUN_DES_00000.vtp"));
  EXPECT_TRUE(fs::exists(dir_ / "VTP" / "RUN_DES_00001.vtp"));
  const std::string pvd = read_file(dir_ / "RUN_DES.pvd");
  EXPECT_NE(pvd.find("file=\"VTP/RUN_DES_00001.vtp\""), std::string::npos) << pvd;
  const Vtp v = read_vtp(dir_ / "VTP" / "RUN_DES_00001.vtp");
  ASSERT_TRUE(v.root) << v.error;
  EXPECT_TRUE(v.array("charge")) << "the legacy files carry every runtime column";
  EXPECT_TRUE(v.array("Particle_ID"));
}

TEST_F(VtpFiles, FixedFileNameWhenNotTimeDependent) {
  DeckFixture input(std::string(kTwoRegions) + "TIME_DEPENDENT_FILENAME = .F.\n");
  des::io::VtpOutput output(des::io::vtp_series_from_deck(input.deck, "RUN"), dir_);
  output.start(0.0, 0.1, false);
  const des::ParticleStore store = make_store(2);
  for (int step = 0; step <= 2; ++step) output.maybe_write(store, 0.1 * step, 0.1);
  EXPECT_TRUE(fs::exists(dir_ / "ALL.vtp"));
  EXPECT_FALSE(fs::exists(dir_ / "ALL_0000.vtp"));
  EXPECT_EQ(output.series()[0].entries().size(), 1u);
}

// ---- input rules ----

std::string validate(const std::string& text) {
  DeckFixture input(text);
  EXPECT_FALSE(input.diagnostics.has_errors()) << input.messages();
  input::Diagnostics found;
  des::io::validate_particle_output(input.deck, "case.dat", found);
  std::string all;
  for (const auto& d : found.all()) all += d.format() + "\n";
  return all;
}

TEST(VtkRules, WriteVtkFilesWithoutRegionIsAnError) {
  const std::string m = validate("WRITE_VTK_FILES = .T.\n");
  EXPECT_NE(m.find("case.dat:1: WRITE_VTK_FILES: WRITE_VTK_FILES = .T. but no VTK region"), std::string::npos) << m;
}

TEST(VtkRules, CellRegionIsNotImplemented) {
  const std::string m = validate("WRITE_VTK_FILES = .T.\nVTK_DATA(3) = 'C'\nVTK_DT(3) = 0.1\n");
  EXPECT_NE(m.find("case.dat:2: VTK_DATA: VTK region 3 has VTK_DATA(3) = 'C'"), std::string::npos) << m;
  const std::string d = validate("WRITE_VTK_FILES = .T.\nVTK_DT(2) = 0.1\n");
  EXPECT_NE(d.find("VTK_DATA(2) = 'C' (the default)"), std::string::npos) << d;
}

TEST(VtkRules, ParticleRegionNeedsIntervalAndFileBase) {
  const std::string m = validate("WRITE_VTK_FILES = .T.\nVTK_DATA(1) = 'P'\n");
  EXPECT_NE(m.find("give VTK_DT(1)"), std::string::npos) << m;
  EXPECT_NE(m.find("give VTK_FILEBASE(1)"), std::string::npos) << m;
}

TEST(VtkRules, BadOrDuplicateFileBaseAndBounds) {
  const std::string m = validate(
      "WRITE_VTK_FILES = .T.\n"
      "VTK_DATA(1) = 'P' VTK_DT(1) = 0.1 VTK_FILEBASE(1) = 'A'\n"
      "VTK_DATA(2) = 'P' VTK_DT(2) = 0.1 VTK_FILEBASE(2) = 'A'\n"
      "VTK_DATA(3) = 'P' VTK_DT(3) = 0.1 VTK_FILEBASE(3) = 'sub/dir'\n"
      "VTK_X_W(1) = 0.5 VTK_X_E(1) = 0.1\n"
      "VTK_PART_USR_VAR(1,2) = .T.\n");
  EXPECT_NE(m.find("VTK regions 1 and 2 both write 'A'"), std::string::npos) << m;
  EXPECT_NE(m.find("'SUB/DIR' cannot name output files"), std::string::npos) << m;
  EXPECT_NE(m.find("VTK_X_E(1) = 0.1 is below VTK_X_W(1) = 0.5"), std::string::npos) << m;
  EXPECT_NE(m.find("DES_USR_VAR_SIZE = 0"), std::string::npos) << m;
}

TEST(VtkRules, RegionsWithoutWriteVtkFilesWarn) {
  const std::string m = validate("VTK_DATA(1) = 'P'\n");
  EXPECT_NE(m.find("warning: VTK_DATA: VTK region 1 is given but WRITE_VTK_FILES = .F."), std::string::npos) << m;
}

TEST(VtkRules, PrintDesDataNeedsSpxDtAndParaview) {
  std::string m = validate("PRINT_DES_DATA = .T.\n");
  EXPECT_NE(m.find("PRINT_DES_DATA: PRINT_DES_DATA = .T. writes the particle files every SPX_DT(1)"), std::string::npos)
      << m;
  m = validate("PRINT_DES_DATA = .T.\nSPX_DT(1) = 0.1\nDES_OUTPUT_TYPE = 'TECPLOT'\n");
  EXPECT_NE(m.find("DES_OUTPUT_TYPE: DES_OUTPUT_TYPE = 'TECPLOT' (Tecplot files) is not implemented"), std::string::npos)
      << m;
  m = validate("SPX_DT = 11*0.1\n");
  EXPECT_NE(m.find("warning: SPX_DT: SPX_DT(1), SPX_DT(2)"), std::string::npos) << m;
  EXPECT_EQ(std::count(m.begin(), m.end(), '\n'), 1) << "one warning for all of them: " << m;
}

}  // namespace
