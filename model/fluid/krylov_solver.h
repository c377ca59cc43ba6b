// The linear equations of the gas solver through SUNDIALS 6.4 Krylov solvers (mfix.md §4.8, §6.1):
// LEQ_METHOD 5 -> SUNLinSol_PCG (the symmetric pressure correction), 2 -> SUNLinSol_SPBCGS
// (BiCGSTAB, MFIX's default), 3 -> SUNLinSol_SPGMR (GMRES); LEQ_IT = the iteration limit (the
// Krylov dimension for GMRES, no restarts), LEQ_TOL = the reduction of the residual's 2-norm from
// the initial guess's. Preconditioners (LEQ_PC): NONE, DIAG (Jacobi) and LINE (block Jacobi with
// exact tridiagonal solves along the grid lines of the axis with the most cells; symmetric, so
// valid for PCG; MFIX's LINE preconditioner sweeps lines too, with Gauss-Seidel ordering).
//
// Vectors are NVECTOR_SERIAL: one rank only until the MPI issue. The matrix-vector product and the
// preconditioner work on the raw arrays (N_VGetArrayPointer), so moving to NVECTOR_PARALLEL only
// swaps the vector factory and adds a halo exchange before the product; the serial vectors also run
// in unit tests without MPI_Init and save an MPI_Allreduce per dot product.
#pragma once

#include <cstddef>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>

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
  KrylovSolver(const LinearSettings& settings, std::size_t size, const SundialsContext& context);
  ~KrylovSolver();
  KrylovSolver(const KrylovSolver&) = delete;
  KrylovSolver& operator=(const KrylovSolver&) = delete;

  // Solves A x = b; x holds the initial guess on entry. A must have this solver's size.
  LinearSolveStats solve(const StencilMatrix& matrix, std::span<double> x, std::span<const double> b);

 private:
  static int times(void* data, N_Vector v, N_Vector z);
  static int precondition_setup(void* data);
  static int precondition_solve(void* data, N_Vector r, N_Vector z, double tol, int lr);
  void factor_lines();
  void apply_preconditioner(const double* r, double* z) const;

  LinearSettings settings_;
  std::size_t size_;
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
