#include "model/fluid/krylov_solver.h"

#include <cmath>
#include <stdexcept>

#include <sunlinsol/sunlinsol_pcg.h>
#include <sunlinsol/sunlinsol_spbcgs.h>
#include <sunlinsol/sunlinsol_spgmr.h>

namespace tribofix::fluid {
namespace {

// The Krylov solvers' inner products with four partial sums: SUNDIALS' serial N_VDotProd is one
// dependent chain of additions (latency-bound, it took 16-22 % of a gas step by perf, more than the
// matrix products). Results differ from it by round-off only.
realtype dot_product(N_Vector x, N_Vector y) {
  const sunindextype n = N_VGetLength_Serial(x);
  const realtype* a = N_VGetArrayPointer(x);
  const realtype* b = N_VGetArrayPointer(y);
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
  self->matrix_->multiply(std::span<const double>(N_VGetArrayPointer(v), self->size_),
                          std::span<double>(N_VGetArrayPointer(z), self->size_));
  return 0;
}

int KrylovSolver::precondition_setup(void*) { return 0; }  // factored in solve(), per matrix

int KrylovSolver::precondition_solve(void* data, N_Vector r, N_Vector z, double, int) {
  const auto* self = static_cast<KrylovSolver*>(data);
  self->apply_preconditioner(N_VGetArrayPointer(r), N_VGetArrayPointer(z));
  return 0;
}

void KrylovSolver::factor_lines() {
  const std::array<int, 3>& n = matrix_->counts();
  line_axis_ = 0;
  for (int a = 1; a < 3; ++a)
    if (n[static_cast<std::size_t>(a)] > n[static_cast<std::size_t>(line_axis_)]) line_axis_ = a;
  line_c_.assign(size_, 0.0);
  line_inverse_.assign(size_, 0.0);
  const std::size_t s = matrix_->stride(line_axis_);
  const int length = n[static_cast<std::size_t>(line_axis_)];
  for (std::size_t r0 = 0; r0 < size_; ++r0) {
    if ((r0 / s) % static_cast<std::size_t>(length) != 0) continue;  // r0 starts a line
    double previous_c = 0.0;
    for (int m = 0; m < length; ++m) {
      const std::size_t r = r0 + static_cast<std::size_t>(m) * s;
      const double lower = m > 0 ? -matrix_->neighbour(2 * line_axis_, r) : 0.0;
      const double upper = m + 1 < length ? -matrix_->neighbour(2 * line_axis_ + 1, r) : 0.0;
      const double denominator = matrix_->diagonal(r) - lower * previous_c;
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
      const double d = matrix_->diagonal(i);
      z[i] = d != 0.0 ? r[i] / d : r[i];
    }
    return;
  }
  // LINE: forward elimination and back substitution along every line (Thomas algorithm).
  const std::size_t s = matrix_->stride(line_axis_);
  const int length = matrix_->counts()[static_cast<std::size_t>(line_axis_)];
  for (std::size_t r0 = 0; r0 < size_; ++r0) {
    if ((r0 / s) % static_cast<std::size_t>(length) != 0) continue;
    double previous = 0.0;
    for (int m = 0; m < length; ++m) {
      const std::size_t row = r0 + static_cast<std::size_t>(m) * s;
      const double lower = m > 0 ? -matrix_->neighbour(2 * line_axis_, row) : 0.0;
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
  if (matrix.size() != size_ || x.size() != size_ || b.size() != size_)
    throw std::logic_error("KrylovSolver::solve: sizes differ");
  matrix_ = &matrix;
  if (settings_.preconditioner == Preconditioner::Line) factor_lines();
  LinearSolveStats stats;
  // Solve for the change from the initial guess, A dx = b - A x0, from a zero guess (SUNDIALS 6
  // BiCGSTAB with right preconditioning accepts only a zero initial guess).
  matrix.multiply(x, scratch_);
  double* xd = N_VGetArrayPointer(x_);
  double* rd = N_VGetArrayPointer(b_);
  double norm = 0.0;
  for (std::size_t i = 0; i < size_; ++i) {
    rd[i] = b[i] - scratch_[i];
    norm += rd[i] * rd[i];
    xd[i] = 0.0;
  }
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
