// Exact two-sphere force by axisymmetric multipole re-expansion (physics.md §4).
//
// Scaled unknowns (physics.md §4 "Implementation"): with t1 = a1/h, t2 = a2/h and
//   T(n,l) = C(n+l, l) t1^n t2^l            (<= 1/t1 at contact, no overflow for any L),
//   c_{i,n} = beta_{i,n} / a_i^(2n+1) = n (k_i - 1) / (n k_i + n + 1)   (1 for a conductor),
// the unknowns Ã_n = A_n / a1^n, B̃_n = B_n / a2^n (n = 1..L; Ã_0 = Q1, B̃_0 = Q2) satisfy
//   Ã_n + c_{1,n} t1 sum_{l=1..L} (-1)^l T(n,l) B̃_l        = -c_{1,n} t1 T(n,0) Q2
//   B̃_n + c_{2,n} t2 (-1)^n sum_{l=1..L} T(l,n) Ã_l         = -c_{2,n} t2 (-1)^n T(0,n) Q1
// and the force on sphere 2 (physics.md §4, positive = repulsive) is
//   F = K/h^2 sum_{n=0..L} sum_{l=0..L} (-1)^n (n+l+1) T(l,n) Ã_l B̃_n.
// The dense 2L x 2L system is solved by LU with partial pivoting (below).
#include "electrostatics/exact/two_sphere.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "electrostatics/effective_dipole.h"

namespace tribofix::electrostatics::exact {
namespace {

// c_{i,n} = beta_{i,n}/a^(2n+1), physics.md §4: n(k-1)/(nk + (n+1)k_m), k_m = 1; conductor limit 1.
double scaled_polarisability(double k, int n) {
  if (std::isinf(k)) return 1.0;
  const double nd = static_cast<double>(n);
  return nd * (k - 1.0) / (nd * k + nd + 1.0);
}

// T(n,l) = C(n+l,l) t1^n t2^l for 0 <= n,l <= L, row-major (n major), by the product recursions
// T(0,l) = T(0,l-1) t2 and T(n,l) = T(n-1,l) t1 (n+l)/n (relative error ~ (n+l) eps; entries that
// underflow are below 1e-300 of the O(1) entries and do not matter).
std::vector<double> binomial_power_table(double t1, double t2, int order) {
  const auto width = static_cast<std::size_t>(order) + 1;
  std::vector<double> table(width * width);
  table[0] = 1.0;
  for (std::size_t l = 1; l < width; ++l) table[l] = table[l - 1] * t2;
  for (std::size_t n = 1; n < width; ++n) {
    for (std::size_t l = 0; l < width; ++l) {
      table[n * width + l] =
          table[(n - 1) * width + l] * t1 * (static_cast<double>(n + l) / static_cast<double>(n));
    }
  }
  return table;
}

// Solves matrix * x = rhs in place (matrix: size x size, row-major; rhs becomes x) by Gaussian
// elimination with partial pivoting. Throws if the matrix is numerically singular.
void solve_dense_lu(std::vector<double>& matrix, std::vector<double>& rhs, std::size_t size) {
  for (std::size_t col = 0; col < size; ++col) {
    std::size_t pivot_row = col;
    double pivot_abs = std::abs(matrix[col * size + col]);
    for (std::size_t row = col + 1; row < size; ++row) {
      const double candidate = std::abs(matrix[row * size + col]);
      if (candidate > pivot_abs) {
        pivot_abs = candidate;
        pivot_row = row;
      }
    }
    if (!(pivot_abs > 0.0)) throw std::runtime_error("two-sphere multipole system is singular");
    if (pivot_row != col) {
      for (std::size_t j = 0; j < size; ++j) std::swap(matrix[col * size + j], matrix[pivot_row * size + j]);
      std::swap(rhs[col], rhs[pivot_row]);
    }
    const double inv_pivot = 1.0 / matrix[col * size + col];
    const double* pivot_line = &matrix[col * size];
    for (std::size_t row = col + 1; row < size; ++row) {
      double* line = &matrix[row * size];
      const double factor = line[col] * inv_pivot;
      if (factor == 0.0) continue;
      line[col] = factor;
      for (std::size_t j = col + 1; j < size; ++j) line[j] -= factor * pivot_line[j];
      rhs[row] -= factor * rhs[col];
    }
  }
  for (std::size_t row = size; row-- > 0;) {
    const double* line = &matrix[row * size];
    double sum = rhs[row];
    for (std::size_t j = row + 1; j < size; ++j) sum -= line[j] * rhs[j];
    rhs[row] = sum / line[row];
  }
}

// The problem in units a1 = 1, max(|q1|,|q2|) = 1 (coefficients O(1) whatever the input units).
struct ReducedProblem {
  double t1 = 0.0, t2 = 0.0;  // a1/h, a2/h
  double q1 = 0.0, q2 = 0.0;  // charges / q_ref
  double k1 = 1.0, k2 = 1.0;
  double force_unit = 0.0;    // q_ref^2 / h^2 in the caller's units (K = 1)
};

[[noreturn]] void refuse(const std::string& what) {
  throw std::invalid_argument("two-sphere problem: " + what);
}

ReducedProblem reduce(const TwoSphereProblem& p) {
  auto finite = [](double v) { return std::isfinite(v); };
  if (!finite(p.a1) || !(p.a1 > 0.0)) refuse("radius a1 must be a finite number > 0");
  if (!finite(p.a2) || !(p.a2 >= 0.0)) refuse("radius a2 must be a finite number >= 0 (0 = point charge)");
  if (!finite(p.q1) || !finite(p.q2)) refuse("charges q1, q2 must be finite");
  if (std::isnan(p.k1) || !(p.k1 > 0.0) || std::isnan(p.k2) || !(p.k2 > 0.0)) {
    refuse("permittivities k1, k2 must be > 0 (infinity = conductor)");
  }
  const double contact = p.a1 + p.a2;
  if (!finite(p.h) || !(p.h >= contact * (1.0 - 1e-12))) {
    std::ostringstream message;
    message.precision(17);
    message << "centre distance h = " << p.h << " is below contact a1 + a2 = " << contact
            << " (overlapping spheres have no two-sphere solution)";
    refuse(message.str());
  }
  const double h = std::max(p.h, contact);  // a rounding-level undershoot counts as contact
  ReducedProblem reduced;
  reduced.t1 = p.a1 / h;
  reduced.t2 = p.a2 / h;
  const double q_ref = std::max(std::abs(p.q1), std::abs(p.q2));
  if (q_ref > 0.0) {
    reduced.q1 = p.q1 / q_ref;
    reduced.q2 = p.q2 / q_ref;
  }
  reduced.k1 = p.k1;
  reduced.k2 = p.k2;
  reduced.force_unit = q_ref * q_ref / (h * h);
  if (!std::isfinite(reduced.force_unit) || (q_ref > 0.0 && !(reduced.force_unit > 0.0))) {
    refuse("the force scale q^2/h^2 is out of the double range (rescale the units)");
  }
  return reduced;
}

// Force (K = 1, in units of force_unit) at truncation order L.
double reduced_force_at_order(const ReducedProblem& r, int order) {
  if (r.q1 == 0.0 && r.q2 == 0.0) return 0.0;
  const auto big_l = static_cast<std::size_t>(order);
  const std::size_t width = big_l + 1;
  const std::size_t size = 2 * big_l;
  const std::vector<double> table = binomial_power_table(r.t1, r.t2, order);
  auto binom = [&](std::size_t n, std::size_t l) { return table[n * width + l]; };

  std::vector<double> matrix(size * size, 0.0);
  std::vector<double> unknowns(size, 0.0);  // rhs on entry, [Ã_1..Ã_L, B̃_1..B̃_L] after the solve
  for (std::size_t n = 1; n <= big_l; ++n) {
    const int ni = static_cast<int>(n);
    const double sign_n = (n % 2 == 0) ? 1.0 : -1.0;
    // Row of Ã_n: A_n = -beta_{1,n} sum_l (-1)^l C(n+l,l) B_l / h^(n+l+1).
    const double coupling_1 = scaled_polarisability(r.k1, ni) * r.t1;
    double* row_a = &matrix[(n - 1) * size];
    row_a[n - 1] = 1.0;
    for (std::size_t l = 1; l <= big_l; ++l) {
      const double sign_l = (l % 2 == 0) ? 1.0 : -1.0;
      row_a[big_l + l - 1] = coupling_1 * sign_l * binom(n, l);
    }
    unknowns[n - 1] = -coupling_1 * binom(n, 0) * r.q2;
    // Row of B̃_n: B_n = -beta_{2,n} (-1)^n sum_l C(n+l,l) A_l / h^(n+l+1).
    const double coupling_2 = scaled_polarisability(r.k2, ni) * r.t2 * sign_n;
    double* row_b = &matrix[(big_l + n - 1) * size];
    row_b[big_l + n - 1] = 1.0;
    for (std::size_t l = 1; l <= big_l; ++l) row_b[l - 1] = coupling_2 * binom(l, n);
    unknowns[big_l + n - 1] = -coupling_2 * binom(0, n) * r.q1;
  }
  solve_dense_lu(matrix, unknowns, size);

  // F h^2 / K = sum_n sum_l (-1)^n (n+l+1) T(l,n) Ã_l B̃_n, physics.md §4.
  auto a_tilde = [&](std::size_t l) { return l == 0 ? r.q1 : unknowns[l - 1]; };
  auto b_tilde = [&](std::size_t n) { return n == 0 ? r.q2 : unknowns[big_l + n - 1]; };
  double sum = 0.0;
  for (std::size_t n = 0; n <= big_l; ++n) {
    const double sign_n = (n % 2 == 0) ? 1.0 : -1.0;
    double inner = 0.0;
    for (std::size_t l = 0; l <= big_l; ++l) {
      inner += static_cast<double>(n + l + 1) * binom(l, n) * a_tilde(l);
    }
    sum += sign_n * inner * b_tilde(n);
  }
  return sum;
}

void check_order(int order, const char* what) {
  if (order < 1) throw std::invalid_argument(std::string("two-sphere truncation: ") + what + " must be >= 1");
  if (order > 4096) throw std::invalid_argument(std::string("two-sphere truncation: ") + what + " must be <= 4096");
}

}  // namespace

double two_sphere_force_dimensionless_at_order(const TwoSphereProblem& problem, int order) {
  check_order(order, "order L");
  const ReducedProblem reduced = reduce(problem);
  return reduced.force_unit * reduced_force_at_order(reduced, order);
}

TwoSphereResult two_sphere_force_dimensionless(const TwoSphereProblem& problem, const TruncationOptions& options) {
  check_order(options.initial_order, "initial_order");
  check_order(options.max_order, "max_order");
  if (!(options.relative_tolerance > 0.0)) {
    throw std::invalid_argument("two-sphere truncation: relative_tolerance must be > 0");
  }
  const ReducedProblem reduced = reduce(problem);
  TwoSphereResult result;
  if (reduced.q1 == 0.0 && reduced.q2 == 0.0) {  // no charge: no force, nothing to truncate
    result.converged = true;
    return result;
  }
  int order = std::min(options.initial_order, options.max_order);
  double force = reduced_force_at_order(reduced, order);
  result.order = order;
  result.force = force;
  while (2 * order <= options.max_order) {  // physics.md §4: double L until |dF/F| < tol
    const int next_order = 2 * order;
    const double next_force = reduced_force_at_order(reduced, next_order);
    const double change = std::abs(next_force - force);
    order = next_order;
    force = next_force;
    result.order = order;
    result.force = force;
    result.last_change = (force != 0.0) ? change / std::abs(force) : 0.0;
    if (change <= options.relative_tolerance * std::abs(force)) {
      result.converged = true;
      break;
    }
  }
  result.force *= reduced.force_unit;
  return result;
}

TwoSphereResult two_sphere_force(const TwoSphereProblem& problem, const TruncationOptions& options) {
  TwoSphereResult result = two_sphere_force_dimensionless(problem, options);
  result.force *= coulomb_constant;
  return result;
}

TwoSphereResult grounded_wall_force_dimensionless(double q, double a, double k, double s,
                                                  const TruncationOptions& options) {
  if (!std::isfinite(s) || !(s >= a * (1.0 - 1e-12))) {
    std::ostringstream message;
    message.precision(17);
    message << "grounded wall: centre distance s = " << s << " must be >= the radius a = " << a;
    throw std::invalid_argument(message.str());
  }
  // physics.md §4: mirror sphere -q, same a and k, at h = 2s.
  const TwoSphereProblem mirrored{a, a, q, -q, k, k, 2.0 * std::max(s, a)};
  return two_sphere_force_dimensionless(mirrored, options);
}

TwoSphereResult grounded_wall_force(double q, double a, double k, double s, const TruncationOptions& options) {
  TwoSphereResult result = grounded_wall_force_dimensionless(q, a, k, s, options);
  result.force *= coulomb_constant;
  return result;
}

}  // namespace tribofix::electrostatics::exact
