// The linear equations of the gas solver through SUNDIALS 6.4 Krylov solvers (mfix.md §4.8, §6.1):
// LEQ_METHOD 5 -> SUNLinSol_PCG (the symmetric pressure correction), 2 -> SUNLinSol_SPBCGS
// (BiCGSTAB, MFIX's default), 3 -> SUNLinSol_SPGMR (GMRES); LEQ_IT = the iteration limit (the
// Krylov dimension for GMRES, no restarts), LEQ_TOL = the reduction of the residual's 2-norm from
// the initial guess's. Preconditioners (LEQ_PC): NONE, DIAG (Jacobi) and LINE (block Jacobi with
// exact tridiagonal solves along the grid lines of the axis with the most cells; symmetric, so
// valid for PCG; MFIX's LINE preconditioner sweeps lines too, with Gauss-Seidel ordering).
//
// One rank: NVECTOR_SERIAL over the whole matrix (runs in unit tests without MPI_Init and saves a
// reduction per dot product). Several ranks (fluid::SlabPartition): NVECTOR_PARALLEL over the
// rank's own rows, a slab of whole layers; the matrix-vector product first fills one ghost layer
// below and above from the neighbouring ranks; the dot products add the ranks' parts in rank order
// (the same bits on every rank, so every rank stops its Krylov loop at the same iteration); the
// preconditioner is local: LINE lines that cross a rank boundary are cut there (block Jacobi),
// lines along another axis are whole, as in the serial solve.
#pragma once

#include <array>
#include <cstddef>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>

#include "model/fluid/slab_partition.h"
#include "model/fluid/stencil_matrix.h"

namespace tribofix::fluid {

enum class LinearMethod { CG, BiCGStab, GMRES };
enum class Preconditioner { None, Diagonal, Line };

struct LinearSettings {
  LinearMethod method = LinearMethod::BiCGStab;
  Preconditioner preconditioner = Preconditioner::Line;
  int max_iterations = 5;
  double tolerance = 1e-4;
};

const char* linear_method_name(LinearMethod method);

struct LinearSolveStats {
  int iterations = 0;
  double initial_residual = 0.0;  // 2-norm of b - A x0
  double final_residual = 0.0;    // as SUNDIALS reports it
  bool failed = false;            // an unrecoverable SUNDIALS error (not just the iteration limit)
};

// Owns a SUNContext (RAII); one per solver object, shared by its linear solvers.
class SundialsContext {
 public:
  SundialsContext();
  ~SundialsContext();
  SundialsContext(const SundialsContext&) = delete;
  SundialsContext& operator=(const SundialsContext&) = delete;
  SUNContext get() const { return context_; }

 private:
  SUNContext context_ = nullptr;
};

class KrylovSolver {
 public:
  // One rank: solves over all rows of matrices of `size` rows.
  KrylovSolver(const LinearSettings& settings, std::size_t size, const SundialsContext& context);
  // Several ranks (collective over partition.comm()): solves over this rank's rows of matrices of
  // `counts` (whose slab axis, partition.slab_axis(), is the slowest index with more than one row).
  KrylovSolver(const LinearSettings& settings, std::array<int, 3> counts, const SundialsContext& context,
               const SlabPartition& partition);
  ~KrylovSolver();
  KrylovSolver(const KrylovSolver&) = delete;
  KrylovSolver& operator=(const KrylovSolver&) = delete;

  // This solver's rows of the matrix: [row_begin(), row_begin() + size()).
  std::size_t row_begin() const { return begin_; }
  std::size_t size() const { return size_; }

  // Solves A x = b; x holds the initial guess on entry. x and b are this solver's rows (all rows
  // on one rank); the matrix is the whole one (rows of other ranks are not read).
  LinearSolveStats solve(const StencilMatrix& matrix, std::span<double> x, std::span<const double> b);

 private:
  static int times(void* data, N_Vector v, N_Vector z);
  static int precondition_setup(void* data);
  static int precondition_solve(void* data, N_Vector r, N_Vector z, double tol, int lr);
  void create_solver(const SundialsContext& context);
  std::size_t stride(int axis) const;
  // y = A x over this solver's rows (x and y of size_ values); several ranks: a halo exchange.
  void multiply(const double* x, double* y);
  void factor_lines();
  void apply_preconditioner(const double* r, double* z) const;

  LinearSettings settings_;
  std::size_t size_;
  std::size_t begin_ = 0;             // first row of this solver in the matrix
  std::array<int, 3> counts_{};       // this solver's block of rows (the whole box on one rank)
  std::array<int, 3> matrix_counts_{};  // several ranks: the whole matrix's box
  const SlabPartition* partition_ = nullptr;
  std::vector<double> halo_;          // several ranks: [ghost layer | x | ghost layer]
  N_Vector x_ = nullptr;
  N_Vector b_ = nullptr;
  SUNLinearSolver solver_ = nullptr;
  const StencilMatrix* matrix_ = nullptr;
  int line_axis_ = 0;
  // LINE: the tridiagonal factors (Thomas algorithm) per row along line_axis_.
  std::vector<double> line_c_, line_inverse_;
  std::vector<double> scratch_;
};

}  // namespace tribofix::fluid
