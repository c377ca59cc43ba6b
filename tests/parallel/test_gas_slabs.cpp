// The gas solve in slabs on 1, 2 and 4 ranks (model/fluid/slab_partition.h, GasSolver::distribute;
// docs/parallel.md "The gas solve on N ranks"). The partition's pieces: the layer split, the
// rank-order sum with the same bits everywhere, the gather and the one-layer halo. The solver: on
// every rank a serial GasSolver of the same deck is the reference (an independent run of the
// serial code path); the distributed solver must give the serial fields to round-off, the same
// bits on every rank, and (Poiseuille) the analytic profile:
//  - a closed 3-D box (incompressible, gravity, a drag source pushing the gas up in one corner
//    column: recirculation), 4 k layers, so at 4 ranks every rank has one layer and the
//    pressure pin's rows (cell 0 and its k neighbour) sit on two ranks; the LINE lines run along
//    j, whole on every rank as in the serial solve;
//  - the PI/PO Poiseuille channel (2-D, slabs of j), whose LINE lines run along j too and are cut
//    at the rank boundaries (block Jacobi): same solution to the linear tolerances.
#include <gtest/gtest.h>
#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "gas/gas_test_support.h"
#include "model/fluid/slab_partition.h"
#include "model/parallel/replicated_grid.h"
#include "parallel/mpi_test_support.h"

namespace tribofix::fluid {
namespace {

using testing::advance;
using testing::everywhere;
using testing::make_gas_case;
using testing::world_rank;
using testing::world_size;

TEST(SlabPartition, SplitsTheLayersAndTheRowsOfCellAndFaceFields) {
  const SlabPartition slabs(MPI_COMM_WORLD, 2, 7);
  EXPECT_EQ(slabs.ranks(), world_size());
  int covered = 0;
  for (int r = 0; r < slabs.ranks(); ++r) {
    EXPECT_EQ(slabs.first_layer(r), covered);
    EXPECT_GE(slabs.end_layer(r) - slabs.first_layer(r), 7 / slabs.ranks());
    covered = slabs.end_layer(r);
  }
  EXPECT_EQ(covered, 7);
  // Faces normal to the slab axis: 8 layers, the last rank takes the top one.
  const auto [begin, end] = slabs.rows(slabs.ranks() - 1, 12, 8);
  EXPECT_EQ(begin, 12u * static_cast<std::size_t>(slabs.first_layer(slabs.ranks() - 1)));
  EXPECT_EQ(end, 12u * 8u);
  EXPECT_THROW(SlabPartition(MPI_COMM_WORLD, 2, world_size() - 1), std::invalid_argument);
}

TEST(SlabPartition, SumIsTheRankOrderSumWithTheSameBitsEverywhere) {
  const SlabPartition slabs(MPI_COMM_WORLD, 2, 4);
  // Parts that round differently in another order: 1, then 1e-16 on every other rank.
  const auto part = [](int r) { return r == 0 ? 1.0 : 1e-16 * (r % 2 ? 1.0 : -0.7); };
  double expected = 0.0;
  for (int r = 0; r < world_size(); ++r) expected += part(r);
  const double got = slabs.sum(part(world_rank()));
  EXPECT_EQ(got, expected);
  double low = 0.0, high = 0.0;
  MPI_Allreduce(&got, &low, 1, MPI_DOUBLE, MPI_MIN, MPI_COMM_WORLD);
  MPI_Allreduce(&got, &high, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
  EXPECT_EQ(low, high);
}

TEST(SlabPartition, GatherAndHaloBringTheNeighboursRows) {
  const int layers = 2 * world_size() + 1;
  const std::size_t plane = 3;
  const SlabPartition slabs(MPI_COMM_WORLD, 1, layers);
  const auto value = [](std::size_t row) { return 1000.0 + static_cast<double>(row); };
  // A face field with one more layer; each rank fills only its rows, gather fills the rest.
  std::vector<double> field(plane * static_cast<std::size_t>(layers + 1), -1.0);
  const auto [begin, end] = slabs.rows(slabs.rank(), plane, layers + 1);
  for (std::size_t row = begin; row < end; ++row) field[row] = value(row);
  slabs.gather(field, plane, layers + 1);
  for (std::size_t row = 0; row < field.size(); ++row) EXPECT_EQ(field[row], value(row)) << "row " << row;
  // Halo of the cell field: the layer below and above from the neighbours, zeros at the box edges.
  const auto [cb, ce] = slabs.rows(slabs.rank(), plane, layers);
  std::vector<double> local(ce - cb + 2 * plane, -1.0);
  for (std::size_t row = cb; row < ce; ++row) local[plane + row - cb] = value(row);
  slabs.exchange_halo(local, plane);
  for (std::size_t i = 0; i < plane; ++i) {
    EXPECT_EQ(local[i], cb > 0 ? value(cb - plane + i) : 0.0);
    EXPECT_EQ(local[local.size() - plane + i], ce < plane * static_cast<std::size_t>(layers) ? value(ce + i) : 0.0);
  }
}

// The fields of a solver, concatenated (P_G, U, V, W).
std::vector<double> fields_of(GasSolver& s) {
  std::vector<double> all(s.pressure_field().begin(), s.pressure_field().end());
  for (int a = 0; a < 3; ++a) all.insert(all.end(), s.face_velocities(a).begin(), s.face_velocities(a).end());
  return all;
}

// max |a - b| / max |a| per field block is enough here: one scale for the whole vector.
double relative_difference(const std::vector<double>& a, const std::vector<double>& b) {
  double scale = 1e-300, worst = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    scale = std::max(scale, std::fabs(a[i]));
    worst = std::max(worst, std::fabs(a[i] - b[i]));
  }
  return worst / scale;
}

bool same_bits_on_every_rank(const std::vector<double>& values) {
  const parallel::ReplicatedGrid check(MPI_COMM_WORLD);
  return check.same_on_every_rank(parallel::fingerprint(values));
}

void distribute(GasSolver& solver) {
  const int slab = solver.grid().active_axes() - 1;
  solver.distribute(std::make_shared<SlabPartition>(MPI_COMM_WORLD, slab, solver.grid().cells(slab)));
}

const char* kClosedBox =
    "RUN_NAME = 'BOX'  RUN_TYPE = 'NEW'  TIME = 0.0  TSTOP = 1.0  DT = 1.0E-3\n"
    "X_MIN = 0.0  X_MAX = 0.005  Y_MIN = 0.0  Y_MAX = 0.008  Z_MIN = 0.0  Z_MAX = 0.004\n"
    "IMAX = 5  JMAX = 8  KMAX = 4\n"
    "RO_G0 = 1.2  MU_G0 = 1.8E-5\n"
    "IC_X_W(1) = 0.0  IC_X_E(1) = 0.005  IC_Y_S(1) = 0.0  IC_Y_N(1) = 0.008  IC_Z_B(1) = 0.0  IC_Z_T(1) = 0.004\n"
    "IC_EP_G(1) = 1.0  IC_U_G(1) = 0.0  IC_V_G(1) = 0.0  IC_W_G(1) = 0.0\n";

// A drag source in the corner column i = 0, k = 0 (particles rising at 0.2 m/s): the gas rises
// there and comes down elsewhere.
void push_corner_column(GasSolver& s) {
  const grid::CartesianGrid& g = s.grid();
  for (int j = 0; j < g.cells(1); ++j) {
    const std::size_t c = g.cell(0, j, 0);
    s.drag_coefficient()[c] = 500.0;
    s.drag_source(1)[c] = 500.0 * 0.2;
  }
}

TEST(GasSlabs, ClosedBoxRecirculationIsTheSerialSolution) {
  auto serial = make_gas_case(kClosedBox);
  auto sliced = make_gas_case(kClosedBox);
  ASSERT_TRUE(everywhere(serial->solver && sliced->solver));
  distribute(*sliced->solver);
  for (GasSolver* s : {serial->solver.get(), sliced->solver.get()}) {
    push_corner_column(*s);
    s->finish_initialisation();
  }
  const int a = advance(*serial->solver, 1e-3, 5), b = advance(*sliced->solver, 1e-3, 5);
  ASSERT_TRUE(everywhere(a > 0 && b > 0)) << "outer iterations of the last step: serial " << a << ", slabs " << b;
  const std::vector<double> x = fields_of(*serial->solver), y = fields_of(*sliced->solver);
  double peak = 0.0;
  for (double v : serial->solver->face_velocities(1)) peak = std::max(peak, std::fabs(v));
  const double difference = relative_difference(x, y);
  if (world_rank() == 0)
    std::printf("closed box on %d ranks: peak |v| %.4e m/s, max relative difference to serial %.3e, outer its %d / %d\n",
                world_size(), peak, difference, a, b);
  EXPECT_GT(peak, 1e-3);  // the gas does move
  // The serial and the slab solve differ only in the order of the dot products' additions.
  EXPECT_LT(difference, 1e-10);
  if (world_size() == 1) {
    EXPECT_EQ(x, y);  // one slab: the serial operations in the same order, the same bits
  }
  EXPECT_TRUE(same_bits_on_every_rank(y));
  EXPECT_TRUE(same_bits_on_every_rank(x));
}

TEST(GasSlabs, PoiseuilleChannelWithCutLinesIsTheSerialSolutionAndTheAnalyticProfile) {
  const std::string deck =
      "RUN_NAME = 'CHANNEL'  RUN_TYPE = 'NEW'  TIME = 0.0  TSTOP = 1.0  DT = 1.0E-2\n"
      "X_MIN = 0.0  X_MAX = 0.05  Y_MIN = 0.0  Y_MAX = 0.01  Z_MIN = 0.0  Z_MAX = 0.01\n"
      "IMAX = 10  JMAX = 20  NO_K = .T.\n"
      "RO_G0 = 1.0  MU_G0 = 0.01  GRAVITY = 0.0\n"
      "LEQ_IT(1) = 100  LEQ_TOL(1) = 1.0E-9  LEQ_IT(3) = 100  LEQ_TOL(3) = 1.0E-9\n"
      "LEQ_IT(4) = 100  LEQ_TOL(4) = 1.0E-9  TOL_RESID = 1.0E-6  MAX_NIT = 2000\n"
      "IC_X_W(1) = 0.0  IC_X_E(1) = 0.05  IC_Y_S(1) = 0.0  IC_Y_N(1) = 0.01\n"
      "IC_EP_G(1) = 1.0  IC_U_G(1) = 0.0  IC_V_G(1) = 0.0  IC_P_G(1) = 0.0\n"
      "BC_TYPE(1) = 'PI'  BC_X_W(1) = 0.0  BC_X_E(1) = 0.0  BC_Y_S(1) = 0.0  BC_Y_N(1) = 0.01  BC_P_G(1) = 4.0\n"
      "BC_TYPE(2) = 'PO'  BC_X_W(2) = 0.05  BC_X_E(2) = 0.05  BC_Y_S(2) = 0.0  BC_Y_N(2) = 0.01  BC_P_G(2) = 0.0\n";
  auto serial = make_gas_case(deck);
  auto sliced = make_gas_case(deck);
  ASSERT_TRUE(everywhere(serial->solver && sliced->solver));
  distribute(*sliced->solver);
  const int a = advance(*serial->solver, 2e-2, 4), b = advance(*sliced->solver, 2e-2, 4);
  ASSERT_TRUE(everywhere(a > 0 && b > 0));
  const double worst = testing::poiseuille_error(*sliced->solver, 4.0, 0.05, 0.01, 0.01).worst;
  const std::vector<double> x = fields_of(*serial->solver), y = fields_of(*sliced->solver);
  const double difference = relative_difference(x, y);
  if (world_rank() == 0)
    std::printf("Poiseuille on %d ranks: max |u - u_exact| / u_max %.3e, max relative difference to serial %.3e\n",
                world_size(), worst, difference);
  EXPECT_LT(worst, 0.01);
  // Cut lines change the preconditioner, not the converged solution: within the tolerances.
  EXPECT_LT(difference, 1e-6);
  EXPECT_TRUE(same_bits_on_every_rank(y));
}

}  // namespace
}  // namespace tribofix::fluid

