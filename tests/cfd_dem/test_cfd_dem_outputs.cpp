// CFD-DEM outputs through the real executable: the gas fields go into the particle snapshots
// (group /gas of RUN_NAME_particles_NNNNNN.h5; the XDMF index lists each time as a spatial
// collection of the particles and the gas grid, so ParaView shows both from one file), with the
// solver's values: P_G and EP_G as in the restart file, the cell-centred velocity the mean of the
// restart's face velocities. VTK cell regions (WRITE_VTK_FILES, VTK_DATA = 'C') give .vtu files
// of the region's gas cells with the same values.
#include <gtest/gtest.h>
#include <hdf5.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <string>

#include "cli/cli_support.h"
#include "support/restart_arrays.h"

namespace fs = std::filesystem;
using tribofix::testing::particle_arrays;
using tribofix::testing::read_file;
using tribofix::testing::run_tribofix;
using tribofix::testing::TempDir;

namespace {

// Two particles falling through a 2 x 10 x 2-cell column of air, two-way coupled, 20 ms.
const char* const kCase = R"(RUN_NAME = 'OUT'
RUN_TYPE = 'NEW'
TIME = 0.0  TSTOP = 0.02  DT = 5.0E-4  DT_FAC = 1.0
X_MIN = 0.0  X_MAX = 0.002  Y_MIN = 0.0  Y_MAX = 0.01  Z_MIN = 0.0  Z_MAX = 0.002
IMAX = 2  JMAX = 10  KMAX = 2
RO_G0 = 1.204  MU_G0 = 1.81E-5
IC_X_W(1) = 0.0  IC_X_E(1) = 0.002  IC_Y_S(1) = 0.0  IC_Y_N(1) = 0.01  IC_Z_B(1) = 0.0  IC_Z_T(1) = 0.002
IC_EP_G(1) = 1.0  IC_U_G(1) = 0.0  IC_V_G(1) = 0.0  IC_W_G(1) = 0.0
BC_X_W(1) = 0.0  BC_X_E(1) = 0.002  BC_Y_S(1) = 0.01  BC_Y_N(1) = 0.01  BC_Z_B(1) = 0.0  BC_Z_T(1) = 0.002
BC_TYPE(1) = 'PO'  BC_P_G(1) = 0.0
MMAX = 1  SOLIDS_MODEL(1) = 'DEM'  D_P0(1) = 400.0E-6  RO_S0(1) = 960.0
PARTICLES = 2
DES_COLL_MODEL = 'LSD'  KN = 10.0  KN_W = 10.0  DES_EN_INPUT(1) = 0.9  DES_EN_WALL_INPUT(1) = 0.9
MEW = 0.0  MEW_W = 0.0
DRAG_TYPE = 'WEN_YU'
PART_SNAPSHOT_DT = 0.01
WRITE_VTK_FILES = .T.
VTK_DATA(1) = 'C'  VTK_FILEBASE(1) = 'GAS'  VTK_DT(1) = 0.01  VTK_Y_S(1) = 0.002  VTK_Y_N(1) = 0.008
VTK_EP_G(1) = .T.  VTK_P_G(1) = .T.  VTK_VEL_G(1) = .T.
)";

std::vector<double> doubles(const tribofix::testing::RestartArrays& arrays, const std::string& name) {
  for (const auto& [path, bytes] : arrays)
    if (path == name) {
      std::vector<double> v(bytes.size() / sizeof(double));
      std::memcpy(v.data(), bytes.data(), v.size() * sizeof(double));
      return v;
    }
  ADD_FAILURE() << "no " << name;
  return {};
}

double time_attribute(const fs::path& file) {
  double t = std::nan("");
  const hid_t h5 = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (h5 < 0) return t;
  const hid_t a = H5Aopen(h5, "time", H5P_DEFAULT);
  if (a >= 0) {
    H5Aread(a, H5T_NATIVE_DOUBLE, &t);
    H5Aclose(a);
  }
  H5Fclose(h5);
  return t;
}

TEST(CfdDemOutputs, GasFieldsAreInTheParticleSnapshotsWithTheSolversValues) {
  const TempDir dir("cfd_dem_outputs");
  dir.write("mfix.dat", kCase);
  dir.write("particle_input.csv", "x,y,z,phase_id,diameter\n0.0005,0.008,0.0005,1,400.0E-6\n0.0015,0.006,0.0015,1,400.0E-6\n");
  const auto r = run_tribofix(dir.path(), {"-l", "WARNING"});
  ASSERT_EQ(r.exit_code, 0) << r.err;

  // Snapshots at 0, 0.01, 0.02 s; the last is the final state, as the restart file.
  const fs::path last = dir.path() / "OUT_particles_000002.h5";
  ASSERT_TRUE(fs::exists(last));
  EXPECT_DOUBLE_EQ(time_attribute(last), 0.02);
  const auto gas = particle_arrays(last, "gas");
  const auto restart = particle_arrays(dir.path() / "OUT_RES.h5", "gas");
  const std::vector<double> p = doubles(gas, "/gas/P_G"), ep = doubles(gas, "/gas/EP_G"), v = doubles(gas, "/gas/V_G");
  const std::vector<double> fgs = doubles(gas, "/gas/F_GS");
  ASSERT_EQ(p.size(), 40u);
  EXPECT_EQ(p, doubles(restart, "/gas/P_G"));
  EXPECT_EQ(ep, doubles(restart, "/gas/EP_G"));
  const std::vector<double> faces = doubles(restart, "/gas/V_G");  // (2, 11, 2) faces, i fastest
  ASSERT_EQ(faces.size(), 44u);
  for (int k = 0; k < 2; ++k)
    for (int j = 0; j < 10; ++j)
      for (int i = 0; i < 2; ++i) {
        const std::size_t c = static_cast<std::size_t>(i + 2 * (j + 10 * k));
        const std::size_t below = static_cast<std::size_t>(i + 2 * (j + 11 * k)), above = below + 2;
        EXPECT_DOUBLE_EQ(v[c], 0.5 * (faces[below] + faces[above])) << "cell " << i << "," << j << "," << k;
      }
  // The particles are in the gas: eps < 1 and a drag coefficient in their cells, nowhere else.
  int with_particles = 0;
  for (std::size_t c = 0; c < ep.size(); ++c) {
    EXPECT_EQ(ep[c] < 1.0, fgs[c] > 0.0) << c;
    with_particles += ep[c] < 1.0;
  }
  EXPECT_GE(with_particles, 1);
  EXPECT_EQ(doubles(gas, "/gas/y").size(), 11u);
  EXPECT_DOUBLE_EQ(doubles(gas, "/gas/y").back(), 0.01);

  // The index: both grids at each time, the gas attributes pointing into the particle files.
  const std::string xmf = read_file(dir.path() / "OUT_particles.xmf");
  EXPECT_NE(xmf.find("CollectionType=\"Spatial\""), std::string::npos) << xmf;
  EXPECT_NE(xmf.find("3DRectMesh"), std::string::npos);
  EXPECT_NE(xmf.find("OUT_particles_000002.h5:/gas/EP_G"), std::string::npos);
  EXPECT_NE(xmf.find("Center=\"Cell\""), std::string::npos);
  // h5py reads what the XDMF names (what ParaView's reader does through the HDF5 library).
  const std::string check = "/usr/bin/python3 -c \"import h5py,sys; f=h5py.File(sys.argv[1]); "
                            "assert f['gas/EP_G'].shape==(2,10,2) and f['gas/x'].shape==(3,)\" " +
                            last.string() + " > /dev/null 2>&1";
  if (fs::exists("/usr/bin/python3")) {
    EXPECT_EQ(std::system(check.c_str()), 0);
  }
}

// The numbers of the DataArray named `name` of a VTK XML ASCII file.
std::vector<double> vtk_array(const std::string& xml, const std::string& name) {
  std::vector<double> values;
  const std::size_t at = xml.find("Name=\"" + name + "\"");
  if (at == std::string::npos) return values;
  const std::size_t begin = xml.find('>', at) + 1, end = xml.find("</DataArray>", begin);
  std::istringstream in(xml.substr(begin, end - begin));
  for (double v; in >> v;) values.push_back(v);
  return values;
}

TEST(CfdDemOutputs, VtkCellRegionWritesTheGasCellsOfTheRegion) {
  const TempDir dir("cfd_dem_vtu");
  dir.write("mfix.dat", kCase);
  dir.write("particle_input.csv", "x,y,z,phase_id,diameter\n0.0005,0.008,0.0005,1,400.0E-6\n0.0015,0.006,0.0015,1,400.0E-6\n");
  const auto r = run_tribofix(dir.path(), {"-l", "WARNING"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* f : {"GAS_0000.vtu", "GAS_0001.vtu", "GAS_0002.vtu", "GAS.pvd"}) EXPECT_TRUE(fs::exists(dir.path() / f)) << f;
  EXPECT_NE(read_file(dir.path() / "GAS.pvd").find("timestep=\"0.02"), std::string::npos);
  const std::string vtu = read_file(dir.path() / "GAS_0002.vtu");
  // Cells with centres in 2..8 mm: j = 2..7, all i, k: 2 x 6 x 2 = 24 voxels on 3 x 7 x 3 points.
  EXPECT_NE(vtu.find("NumberOfPoints=\"63\" NumberOfCells=\"24\""), std::string::npos);
  const std::vector<double> p = vtk_array(vtu, "P_G"), ep = vtk_array(vtu, "EP_G"), vel = vtk_array(vtu, "Gas_Velocity");
  const auto restart = particle_arrays(dir.path() / "OUT_RES.h5", "gas");
  const std::vector<double> p_restart = doubles(restart, "/gas/P_G"), ep_restart = doubles(restart, "/gas/EP_G");
  const std::vector<double> faces = doubles(restart, "/gas/V_G");
  ASSERT_EQ(p.size(), 24u);
  ASSERT_EQ(vel.size(), 72u);
  std::size_t n = 0;
  for (int k = 0; k < 2; ++k)
    for (int j = 2; j < 8; ++j)
      for (int i = 0; i < 2; ++i, ++n) {
        const std::size_t c = static_cast<std::size_t>(i + 2 * (j + 10 * k));
        const std::size_t below = static_cast<std::size_t>(i + 2 * (j + 11 * k));
        EXPECT_DOUBLE_EQ(p[n], p_restart[c]);  // %.17g text: exact
        EXPECT_DOUBLE_EQ(ep[n], ep_restart[c]);
        EXPECT_DOUBLE_EQ(vel[3 * n + 1], 0.5 * (faces[below] + faces[below + 2]));
      }
}

}  // namespace

namespace {

// A run killed after it wrote a gas frame but before its next restart: the continued run must
// not overwrite that frame; it moves it into RUN_NAME_superseded/ with a .pvd listing it.
TEST(CfdDemOutputs, ContinuedRunSetsAsideTheGasFramesAfterItsRestart) {
  const TempDir dir("cfd_dem_vtu_restart");
  dir.write("mfix.dat", kCase);
  dir.write("particle_input.csv", "x,y,z,phase_id,diameter\n0.0005,0.008,0.0005,1,400.0E-6\n0.0015,0.006,0.0015,1,400.0E-6\n");
  ASSERT_EQ(run_tribofix(dir.path(), {"-l", "WARNING", "TSTOP=0.01"}).exit_code, 0);
  fs::copy_file(dir.path() / "OUT_RES.h5", dir.path() / "restart_at_0.01.h5");
  const auto second = run_tribofix(dir.path(), {"-l", "WARNING", "RUN_TYPE=RESTART_1", "TSTOP=0.02"});
  ASSERT_EQ(second.exit_code, 0) << second.err;
  ASSERT_TRUE(fs::exists(dir.path() / "GAS_0002.vtu"));
  const std::string frame2 = read_file(dir.path() / "GAS_0002.vtu");
  // As if the second run had been killed before its restart at 0.02 replaced the one at 0.01.
  fs::copy_file(dir.path() / "restart_at_0.01.h5", dir.path() / "OUT_RES.h5", fs::copy_options::overwrite_existing);
  const auto third = run_tribofix(dir.path(), {"-l", "WARNING", "RUN_TYPE=RESTART_1", "TSTOP=0.02"});
  ASSERT_EQ(third.exit_code, 0) << third.err;
  const fs::path aside = dir.path() / "OUT_superseded";
  ASSERT_TRUE(fs::exists(aside / "GAS_0002.vtu"));
  EXPECT_EQ(read_file(aside / "GAS_0002.vtu"), frame2);
  EXPECT_NE(read_file(aside / "GAS.pvd").find("file=\"GAS_0002.vtu\""), std::string::npos);
  EXPECT_TRUE(fs::exists(dir.path() / "GAS_0002.vtu"));  // written again by the continued run
  const std::string pvd = read_file(dir.path() / "GAS.pvd");
  std::size_t listed = 0;
  for (std::size_t at = 0; (at = pvd.find("GAS_0002.vtu", at)) != std::string::npos; ++at) ++listed;
  EXPECT_EQ(listed, 1u) << pvd;
}

}  // namespace
