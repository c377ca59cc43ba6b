#include "model/fluid/krylov_solver.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include <nvector/nvector_parallel.h>
#include <sunlinsol/sunlinsol_pcg.h>
#include <sunlinsol/sunlinsol_spbcgs.h>
#include <sunlinsol/sunlinsol_spgmr.h>

namespace tribofix::fluid {
namespace {

// The Krylov solvers' inner products with four partial sums: SUNDIALS' serial N_VDotProd is one
// dependent chain of additions (latency-bound, it took 16-22 % of a gas step by perf, more than the
// matrix products). Results differ from it by round-off only.
double local_dot(const realtype* a, const realtype* b, sunindextype n) {
  realtype s0 = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0;
  sunindextype i = 0;
  for (; i + 4 <= n; i += 4) {
    s0 += a[i] * b[i];
    s1 += a[i + 1] * b[i + 1];
    s2 += a[i + 2] * b[i + 2];
    s3 += a[i + 3] * b[i + 3];
  }
  for (; i < n; ++i) s0 += a[i] * b[i];
  return (s0 + s1) + (s2 + s3);
}

realtype dot_product(N_Vector x, N_Vector y) {
  return local_dot(N_VGetArrayPointer(x), N_VGetArrayPointer(y), N_VGetLength_Serial(x));
}

// Several ranks: the local sum, then the parts added in rank order on every rank (one
// MPI_Allgather of a double, the cost of the MPI_Allreduce that NVECTOR_PARALLEL would make, but
// the same bits on every rank whatever the MPI library's reduction order).
realtype dot_product_parallel(N_Vector x, N_Vector y) {
  double local = local_dot(N_VGetArrayPointer(x), N_VGetArrayPointer(y), N_VGetLocalLength_Parallel(x));
  MPI_Comm comm = NV_COMM_P(x);
  int ranks = 1;
  MPI_Comm_size(comm, &ranks);
  thread_local std::vector<double> parts;
  parts.resize(static_cast<std::size_t>(ranks));
  MPI_Allgather(&local, 1, MPI_DOUBLE, parts.data(), 1, MPI_DOUBLE, comm);
  double total = 0.0;
  for (const double part : parts) total += part;
  return total;
}

}  // namespace

const char* linear_method_name(LinearMethod method) {
  switch (method) {
    case LinearMethod::CG: return "PCG";
    case LinearMethod::BiCGStab: return "SPBCGS";
    case LinearMethod::GMRES: return "SPGMR";
  }
  return "?";
}

SundialsContext::SundialsContext() {
  if (SUNContext_Create(nullptr, &context_) != 0) throw std::runtime_error("SUNContext_Create failed");
}
SundialsContext::~SundialsContext() {
  if (context_) SUNContext_Free(&context_);
}

KrylovSolver::KrylovSolver(const LinearSettings& settings, std::size_t size, const SundialsContext& context)
    : settings_(settings), size_(size), scratch_(size) {
  const auto length = static_cast<sunindextype>(size);
  x_ = N_VNew_Serial(length, context.get());
  b_ = N_VNew_Serial(length, context.get());
  if (!x_ || !b_) throw std::runtime_error("N_VNew_Serial failed");
  // Before the solver clones x_ for its work vectors (clones copy the operation table).
  x_->ops->nvdotprod = &dot_product;
  b_->ops->nvdotprod = &dot_product;
  create_solver(context);
}

KrylovSolver::KrylovSolver(const LinearSettings& settings, std::array<int, 3> counts, const SundialsContext& context,
                           const SlabPartition& partition)
    : settings_(settings), counts_(counts), matrix_counts_(counts), partition_(&partition) {
  const int slab = partition.slab_axis();
  std::size_t plane = 1, total = 1;
  for (int a = 0; a < 3; ++a) {
    total *= static_cast<std::size_t>(counts[static_cast<std::size_t>(a)]);
    if (a < slab) plane *= static_cast<std::size_t>(counts[static_cast<std::size_t>(a)]);
    else if (a > slab && counts[static_cast<std::size_t>(a)] != 1)
      throw std::logic_error("KrylovSolver: the slab axis must be the slowest axis with more than one row");
  }
  const auto [begin, end] = partition.rows(partition.rank(), plane, counts[static_cast<std::size_t>(slab)]);
  begin_ = begin;
  size_ = end - begin;
  counts_[static_cast<std::size_t>(slab)] = static_cast<int>(size_ / plane);
  scratch_.assign(size_, 0.0);
  halo_.assign(size_ + 2 * plane, 0.0);
  x_ = N_VNew_Parallel(partition.comm(), static_cast<sunindextype>(size_), static_cast<sunindextype>(total),
                       context.get());
  b_ = N_VNew_Parallel(partition.comm(), static_cast<sunindextype>(size_), static_cast<sunindextype>(total),
                       context.get());
  if (!x_ || !b_) throw std::runtime_error("N_VNew_Parallel failed");
  x_->ops->nvdotprod = &dot_product_parallel;
  b_->ops->nvdotprod = &dot_product_parallel;
  create_solver(context);
}

void KrylovSolver::create_solver(const SundialsContext& context) {
  const int pretype = settings_.preconditioner == Preconditioner::None ? SUN_PREC_NONE : SUN_PREC_RIGHT;
  const int maxl = std::max(1, settings_.max_iterations);
  switch (settings_.method) {
    case LinearMethod::CG:
      // PCG treats any pretype but NONE as symmetric preconditioning.
      solver_ = SUNLinSol_PCG(x_, pretype == SUN_PREC_NONE ? SUN_PREC_NONE : SUN_PREC_LEFT, maxl, context.get());
      break;
    case LinearMethod::BiCGStab: solver_ = SUNLinSol_SPBCGS(x_, pretype, maxl, context.get()); break;
    case LinearMethod::GMRES: solver_ = SUNLinSol_SPGMR(x_, pretype, maxl, context.get()); break;
  }
  if (!solver_) throw std::runtime_error("creating the SUNDIALS linear solver failed");
  if (SUNLinSolSetATimes(solver_, this, &KrylovSolver::times) != 0 ||
      (pretype != SUN_PREC_NONE &&
       SUNLinSolSetPreconditioner(solver_, this, &KrylovSolver::precondition_setup,
                                  &KrylovSolver::precondition_solve) != 0) ||
      SUNLinSolInitialize(solver_) != 0)
    throw std::runtime_error("initialising the SUNDIALS linear solver failed");
}

KrylovSolver::~KrylovSolver() {
  if (solver_) SUNLinSolFree(solver_);
  if (x_) N_VDestroy(x_);
  if (b_) N_VDestroy(b_);
}

int KrylovSolver::times(void* data, N_Vector v, N_Vector z) {
  auto* self = static_cast<KrylovSolver*>(data);
  self->multiply(N_VGetArrayPointer(v), N_VGetArrayPointer(z));
  return 0;
}

void KrylovSolver::multiply(const double* x, double* y) {
  if (!partition_) {
    matrix_->multiply(std::span<const double>(x, size_), std::span<double>(y, size_));
    return;
  }
  // halo_ = [layer below | x | layer above]; row begin_ + l reads halo_[plane + l + offset].
  const std::size_t plane = stride(partition_->slab_axis());
  std::copy_n(x, size_, halo_.data() + plane);
  partition_->exchange_halo(halo_, plane);
  const double* centre = halo_.data() + plane;
  for (std::size_t l = 0; l < size_; ++l) y[l] = matrix_->diagonal(begin_ + l) * centre[l];
  // Offsets up to one layer (plane) either way stay inside halo_; a neighbour outside the box has
  // a zero coefficient (the ghost layers beyond the box edge hold zeros).
  // The operations in StencilMatrix::multiply's order, so one rank gives its bits.
  for (int axis = 0; axis < 3; ++axis) {
    if (counts_[static_cast<std::size_t>(axis)] <= 1 && axis != partition_->slab_axis()) continue;
    const std::size_t s = stride(axis);
    for (std::size_t l = 0; l < size_; ++l) y[l] -= matrix_->neighbour(2 * axis, begin_ + l) * halo_[plane + l - s];
    for (std::size_t l = 0; l < size_; ++l) y[l] -= matrix_->neighbour(2 * axis + 1, begin_ + l) * centre[l + s];
  }
}

std::size_t KrylovSolver::stride(int axis) const {
  return axis == 0 ? 1
                   : (axis == 1 ? static_cast<std::size_t>(counts_[0])
                                : static_cast<std::size_t>(counts_[0]) * static_cast<std::size_t>(counts_[1]));
}

int KrylovSolver::precondition_setup(void*) { return 0; }  // factored in solve(), per matrix

int KrylovSolver::precondition_solve(void* data, N_Vector r, N_Vector z, double, int) {
  const auto* self = static_cast<KrylovSolver*>(data);
  self->apply_preconditioner(N_VGetArrayPointer(r), N_VGetArrayPointer(z));
  return 0;
}

void KrylovSolver::factor_lines() {
  const std::array<int, 3>& n = counts_;
  line_axis_ = 0;
  for (int a = 1; a < 3; ++a)
    if (n[static_cast<std::size_t>(a)] > n[static_cast<std::size_t>(line_axis_)]) line_axis_ = a;
  line_c_.assign(size_, 0.0);
  line_inverse_.assign(size_, 0.0);
  const std::size_t s = stride(line_axis_);
  const int length = n[static_cast<std::size_t>(line_axis_)];
  for (std::size_t r0 = 0; r0 < size_; ++r0) {
    if ((r0 / s) % static_cast<std::size_t>(length) != 0) continue;  // r0 starts a line
    double previous_c = 0.0;
    for (int m = 0; m < length; ++m) {
      const std::size_t r = r0 + static_cast<std::size_t>(m) * s;
      const std::size_t row = begin_ + r;  // the matrix row (r counts this solver's rows)
      const double lower = m > 0 ? -matrix_->neighbour(2 * line_axis_, row) : 0.0;
      const double upper = m + 1 < length ? -matrix_->neighbour(2 * line_axis_ + 1, row) : 0.0;
      const double denominator = matrix_->diagonal(row) - lower * previous_c;
      const double inverse = denominator != 0.0 ? 1.0 / denominator : 0.0;
      line_inverse_[r] = inverse;
      line_c_[r] = upper * inverse;
      previous_c = line_c_[r];
    }
  }
}

void KrylovSolver::apply_preconditioner(const double* r, double* z) const {
  if (settings_.preconditioner == Preconditioner::Diagonal) {
    for (std::size_t i = 0; i < size_; ++i) {
      const double d = matrix_->diagonal(begin_ + i);
      z[i] = d != 0.0 ? r[i] / d : r[i];
    }
    return;
  }
  // LINE: forward elimination and back substitution along every line (Thomas algorithm).
  const std::size_t s = stride(line_axis_);
  const int length = counts_[static_cast<std::size_t>(line_axis_)];
  for (std::size_t r0 = 0; r0 < size_; ++r0) {
    if ((r0 / s) % static_cast<std::size_t>(length) != 0) continue;
    double previous = 0.0;
    for (int m = 0; m < length; ++m) {
      const std::size_t row = r0 + static_cast<std::size_t>(m) * s;
      const double lower = m > 0 ? -matrix_->neighbour(2 * line_axis_, begin_ + row) : 0.0;
      previous = (r[row] - lower * previous) * line_inverse_[row];
      z[row] = previous;
    }
    for (int m = length - 2; m >= 0; --m) {
      const std::size_t row = r0 + static_cast<std::size_t>(m) * s;
      z[row] -= line_c_[row] * z[row + s];
    }
  }
}

LinearSolveStats KrylovSolver::solve(const StencilMatrix& matrix, std::span<double> x, std::span<const double> b) {
  if ((partition_ ? matrix.counts() != matrix_counts_ : matrix.size() != size_) || x.size() != size_ ||
      b.size() != size_)
    throw std::logic_error("KrylovSolver::solve: sizes differ");
  matrix_ = &matrix;
  if (!partition_) counts_ = matrix.counts();
  if (settings_.preconditioner == Preconditioner::Line) factor_lines();
  LinearSolveStats stats;
  // Solve for the change from the initial guess, A dx = b - A x0, from a zero guess (SUNDIALS 6
  // BiCGSTAB with right preconditioning accepts only a zero initial guess).
  multiply(x.data(), scratch_.data());
  double* xd = N_VGetArrayPointer(x_);
  double* rd = N_VGetArrayPointer(b_);
  double norm = 0.0;
  for (std::size_t i = 0; i < size_; ++i) {
    rd[i] = b[i] - scratch_[i];
    norm += rd[i] * rd[i];
    xd[i] = 0.0;
  }
  if (partition_) norm = partition_->sum(norm);  // every rank takes the same early return below
  stats.initial_residual = std::sqrt(norm);
  if (!(stats.initial_residual > 0.0)) {
    stats.failed = !std::isfinite(stats.initial_residual);
    return stats;  // x solves it already
  }
  if (SUNLinSolSetup(solver_, nullptr) != 0 || SUNLinSolSetZeroGuess(solver_, SUNTRUE) != 0) {
    stats.failed = true;
    return stats;
  }
  const int flag = SUNLinSolSolve(solver_, nullptr, x_, b_, settings_.tolerance * stats.initial_residual);
  stats.iterations = SUNLinSolNumIters(solver_);
  stats.final_residual = SUNLinSolResNorm(solver_);
  // Reaching LEQ_IT without the tolerance is normal inside outer iterations (MFIX continues too);
  // negative flags are unrecoverable.
  stats.failed = flag < 0;
  if (!stats.failed)
    for (std::size_t i = 0; i < size_; ++i) x[i] += xd[i];
  return stats;
}

}  // namespace tribofix::fluid
