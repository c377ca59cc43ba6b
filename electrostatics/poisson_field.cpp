#include "electrostatics/poisson_field.h"

#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_pcg.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "electrostatics/effective_dipole.h"

namespace tribofix::electrostatics {

double cloud_pair_force(double q_i, double q_j, double r, double sigma) {
  // Two Gaussians of width sigma interact as one point charge with a Gaussian of width sqrt(2)
  // sigma: potential K q q erf(r / 2 sigma) / r; the force is minus its derivative.
  if (!(r > 0.0)) return 0.0;
  const double u = r / (2.0 * sigma);
  return coulomb_constant * q_i * q_j *
         (std::erf(u) / (r * r) - std::exp(-u * u) / (sigma * std::sqrt(pi) * r));
}

// The SUNDIALS context, vectors wrapping PoissonField's own arrays, and the PCG solver.
struct PoissonField::Solver {
  SUNContext context = nullptr;
  N_Vector x = nullptr, b = nullptr;
  SUNLinearSolver pcg = nullptr;
  std::vector<double> rhs, inverse_diagonal;
  ~Solver() {
    if (pcg) SUNLinSolFree(pcg);
    if (x) N_VDestroy(x);
    if (b) N_VDestroy(b);
    if (context) SUNContext_Free(&context);
  }
};

PoissonField::PoissonField() = default;
PoissonField::~PoissonField() = default;

namespace {
int times_laplacian(void* data, N_Vector v, N_Vector z);
int jacobi(void* data, N_Vector r, N_Vector z, double, int);
}  // namespace

void PoissonField::configure(const Grid& grid, double sigma, Boundary boundary, double tolerance) {
  grid_ = grid;
  for (std::size_t a = 0; a < 3; ++a) {
    grid_.nodes[a] = std::max(2, grid_.nodes[a]);
    h_[a] = (grid_.hi[a] - grid_.lo[a]) / grid_.nodes[a];
  }
  sigma_ = sigma;
  boundary_ = boundary;
  tolerance_ = tolerance;
  const std::size_t n = static_cast<std::size_t>(grid_.nodes[0]) * static_cast<std::size_t>(grid_.nodes[1]) *
                        static_cast<std::size_t>(grid_.nodes[2]);
  rho_.assign(n, 0.0);
  phi_.assign(n, 0.0);
  field_.assign(3 * n, 0.0);
  for (int f = 0; f < 6; ++f) {
    const std::size_t a = static_cast<std::size_t>(f / 2);
    face_phi_[f].assign(static_cast<std::size_t>(grid_.nodes[(a + 1) % 3]) * static_cast<std::size_t>(grid_.nodes[(a + 2) % 3]),
                        0.0);
  }
  solver_ = std::make_unique<Solver>();
  if (SUNContext_Create(nullptr, &solver_->context) != 0) throw std::runtime_error("SUNDIALS: no context");
  solver_->rhs.assign(n, 0.0);
  solver_->x = N_VMake_Serial(static_cast<sunindextype>(n), phi_.data(), solver_->context);
  solver_->b = N_VMake_Serial(static_cast<sunindextype>(n), solver_->rhs.data(), solver_->context);
  solver_->pcg = SUNLinSol_PCG(solver_->x, SUN_PREC_LEFT, 1000, solver_->context);
  if (!solver_->x || !solver_->b || !solver_->pcg) throw std::runtime_error("SUNDIALS: cannot make the PCG solver");
  SUNLinSolSetATimes(solver_->pcg, this, times_laplacian);
  SUNLinSolSetPreconditioner(solver_->pcg, this, nullptr, jacobi);
  SUNLinSolInitialize(solver_->pcg);
  // The diagonal of -lap: 2/h^2 per axis, plus 1/h^2 more per Dirichlet face (the face is h/2 away).
  solver_->inverse_diagonal.assign(n, 0.0);
  for (int k = 0; k < grid_.nodes[2]; ++k)
    for (int j = 0; j < grid_.nodes[1]; ++j)
      for (int i = 0; i < grid_.nodes[0]; ++i) {
        const int idx[3] = {i, j, k};
        double d = 0.0;
        for (std::size_t a = 0; a < 3; ++a) {
          const double inv_h2 = 1.0 / (h_[a] * h_[a]);
          d += (idx[a] == 0 ? 3.0 : 1.0) * inv_h2 + (idx[a] == grid_.nodes[a] - 1 ? 3.0 : 1.0) * inv_h2;
        }
        solver_->inverse_diagonal[node(i, j, k)] = 1.0 / d;
      }
}

void PoissonField::clear() {
  std::fill(rho_.begin(), rho_.end(), 0.0);
  sources_.clear();
}

void PoissonField::cloud(const double x[3], int first[3], int last[3]) const {
  // Nodes within 3 sigma along each axis; weights normalised to 1 over the nodes inside the box
  // (a cloud cut by a wall keeps its whole charge).
  for (std::size_t a = 0; a < 3; ++a) {
    const double u = (x[a] - grid_.lo[a]) / h_[a] - 0.5;
    const double reach = 3.0 * sigma_ / h_[a];
    first[a] = std::max(0, static_cast<int>(std::ceil(std::clamp(u - reach, -1.0, 1e9))));
    last[a] = std::min(grid_.nodes[a] - 1, static_cast<int>(std::floor(std::clamp(u + reach, -1.0, 1e9))));
    if (last[a] < first[a]) {  // a cloud narrower than a node spacing: its nearest node
      const int nearest = std::clamp(static_cast<int>(std::lround(u)), 0, grid_.nodes[a] - 1);
      first[a] = last[a] = nearest;
    }
  }
  weights_.clear();
  double sum = 0.0;
  const double inv_2s2 = 1.0 / (2.0 * sigma_ * sigma_);
  for (int k = first[2]; k <= last[2]; ++k)
    for (int j = first[1]; j <= last[1]; ++j)
      for (int i = first[0]; i <= last[0]; ++i) {
        const double dx = grid_.lo[0] + (i + 0.5) * h_[0] - x[0];
        const double dy = grid_.lo[1] + (j + 0.5) * h_[1] - x[1];
        const double dz = grid_.lo[2] + (k + 0.5) * h_[2] - x[2];
        const double w = std::exp(-(dx * dx + dy * dy + dz * dz) * inv_2s2);
        weights_.push_back(w);
        sum += w;
      }
  for (double& w : weights_) w /= sum;
}

void PoissonField::add_charge(const double x[3], double q) {
  int first[3], last[3];
  cloud(x, first, last);
  const double scale = q / (h_[0] * h_[1] * h_[2]);
  std::size_t at = 0;
  for (int k = first[2]; k <= last[2]; ++k)
    for (int j = first[1]; j <= last[1]; ++j)
      for (int i = first[0]; i <= last[0]; ++i) rho_[node(i, j, k)] += scale * weights_[at++];
  sources_.insert(sources_.end(), {x[0], x[1], x[2], q});
}

void PoissonField::cloud_field(const double x[3], double out[3]) const {
  int first[3], last[3];
  cloud(x, first, last);
  out[0] = out[1] = out[2] = 0.0;
  std::size_t at = 0;
  for (int k = first[2]; k <= last[2]; ++k)
    for (int j = first[1]; j <= last[1]; ++j)
      for (int i = first[0]; i <= last[0]; ++i) {
        const double w = weights_[at++];
        const double* e = &field_[3 * node(i, j, k)];
        for (std::size_t a = 0; a < 3; ++a) out[a] += w * e[a];
      }
}

// Face potentials: 0 for grounded walls; for open boundaries the free-space potential of all the
// charges at each face node (outside a cloud it is the point charge's). Summed directly over the
// charges when that is affordable, otherwise over their sums in blocks of 4^3 nodes placed at
// each block's charge centroid (a block is at least ~1 node from the face it is summed at).
void PoissonField::boundary_values() {
  for (int f = 0; f < 6; ++f) std::fill(face_phi_[f].begin(), face_phi_[f].end(), 0.0);
  if (boundary_ == Boundary::Grounded || sources_.empty()) return;
  std::vector<double> sources;  // x, y, z, q
  std::size_t face_nodes = 0;
  for (int f = 0; f < 6; ++f) face_nodes += face_phi_[f].size();
  if (static_cast<double>(face_nodes) * static_cast<double>(sources_.size() / 4) <= 2e8) {
    sources = sources_;
  } else {
    const int block = 4;
    const int bi = (grid_.nodes[0] + block - 1) / block, bj = (grid_.nodes[1] + block - 1) / block;
    const int bk = (grid_.nodes[2] + block - 1) / block;
    std::vector<double> sum(4 * static_cast<std::size_t>(bi) * static_cast<std::size_t>(bj) * static_cast<std::size_t>(bk), 0.0);
    std::vector<double> abs_sum(sum.size() / 4, 0.0);
    for (std::size_t s = 0; s < sources_.size(); s += 4) {
      int idx[3];
      for (std::size_t a = 0; a < 3; ++a)
        idx[a] = std::clamp(static_cast<int>(std::floor((sources_[s + a] - grid_.lo[a]) / h_[a])) / block, 0,
                            (a == 0 ? bi : a == 1 ? bj : bk) - 1);
      const std::size_t b = (static_cast<std::size_t>(idx[2]) * static_cast<std::size_t>(bj) + static_cast<std::size_t>(idx[1])) *
                                static_cast<std::size_t>(bi) +
                            static_cast<std::size_t>(idx[0]);
      const double q = sources_[s + 3];
      for (std::size_t a = 0; a < 3; ++a) sum[4 * b + a] += std::fabs(q) * sources_[s + a];
      sum[4 * b + 3] += q;
      abs_sum[b] += std::fabs(q);
    }
    for (std::size_t b = 0; b < abs_sum.size(); ++b)
      if (abs_sum[b] > 0.0)  // placed at the |q|-weighted centroid (well defined whatever the sign mix)
        sources.insert(sources.end(), {sum[4 * b] / abs_sum[b], sum[4 * b + 1] / abs_sum[b], sum[4 * b + 2] / abs_sum[b],
                                       sum[4 * b + 3]});
  }
  for (int f = 0; f < 6; ++f) {
    std::vector<double>& values = face_phi_[f];
    const std::size_t a = static_cast<std::size_t>(f / 2), u = (a + 1) % 3, v = (a + 2) % 3;
    const double plane = f % 2 == 0 ? grid_.lo[a] : grid_.hi[a];
    for (int jv = 0; jv < grid_.nodes[v]; ++jv)
      for (int ju = 0; ju < grid_.nodes[u]; ++ju) {
        double p[3];
        p[a] = plane;
        p[u] = grid_.lo[u] + (ju + 0.5) * h_[u];
        p[v] = grid_.lo[v] + (jv + 0.5) * h_[v];
        double phi = 0.0;
        for (std::size_t s = 0; s < sources.size(); s += 4) {
          const double dx = p[0] - sources[s], dy = p[1] - sources[s + 1], dz = p[2] - sources[s + 2];
          const double r = std::sqrt(dx * dx + dy * dy + dz * dz);
          // A cloud on the face: its smoothed potential erf(r / (sqrt 2 sigma)) / r, finite at r = 0.
          phi += sources[s + 3] * (r > 1e-3 * sigma_ ? std::erf(r / (std::sqrt(2.0) * sigma_)) / r
                                                     : std::sqrt(2.0 / pi) / sigma_);
        }
        values[static_cast<std::size_t>(jv) * static_cast<std::size_t>(grid_.nodes[u]) + static_cast<std::size_t>(ju)] =
            coulomb_constant * phi;
      }
  }
}

void PoissonField::apply_laplacian(const double* in, double* out) const {
  const int ni = grid_.nodes[0], nj = grid_.nodes[1], nk = grid_.nodes[2];
  const double cx = 1.0 / (h_[0] * h_[0]), cy = 1.0 / (h_[1] * h_[1]), cz = 1.0 / (h_[2] * h_[2]);
  for (int k = 0; k < nk; ++k)
    for (int j = 0; j < nj; ++j)
      for (int i = 0; i < ni; ++i) {
        const std::size_t c = node(i, j, k);
        const double p = in[c];
        // -lap with homogeneous Dirichlet faces h/2 away: a missing neighbour counts 2 p / h^2.
        double s = 0.0;
        s += cx * ((i > 0 ? p - in[c - 1] : 2.0 * p) + (i < ni - 1 ? p - in[c + 1] : 2.0 * p));
        s += cy * ((j > 0 ? p - in[node(i, j - 1, k)] : 2.0 * p) + (j < nj - 1 ? p - in[node(i, j + 1, k)] : 2.0 * p));
        s += cz * ((k > 0 ? p - in[node(i, j, k - 1)] : 2.0 * p) + (k < nk - 1 ? p - in[node(i, j, k + 1)] : 2.0 * p));
        out[c] = s;
      }
}

void PoissonField::apply_preconditioner(const double* in, double* out) const {
  const std::vector<double>& inverse = solver_->inverse_diagonal;
  for (std::size_t c = 0; c < inverse.size(); ++c) out[c] = inverse[c] * in[c];
}

namespace {
int times_laplacian(void* data, N_Vector v, N_Vector z) {
  static_cast<const PoissonField*>(data)->apply_laplacian(N_VGetArrayPointer(v), N_VGetArrayPointer(z));
  return 0;
}
int jacobi(void* data, N_Vector r, N_Vector z, double, int) {
  static_cast<const PoissonField*>(data)->apply_preconditioner(N_VGetArrayPointer(r), N_VGetArrayPointer(z));
  return 0;
}
}  // namespace

bool PoissonField::solve() {
  boundary_values();
  const int ni = grid_.nodes[0], nj = grid_.nodes[1], nk = grid_.nodes[2];
  std::vector<double>& b = solver_->rhs;
  double norm2 = 0.0;
  for (int k = 0; k < nk; ++k)
    for (int j = 0; j < nj; ++j)
      for (int i = 0; i < ni; ++i) {
        const std::size_t c = node(i, j, k);
        double s = rho_[c] / vacuum_permittivity;  // eps0 lap(phi) = -rho
        const int idx[3] = {i, j, k};
        for (std::size_t a = 0; a < 3; ++a) {
          const std::size_t u = (a + 1) % 3, v = (a + 2) % 3;
          const std::size_t on_face = static_cast<std::size_t>(idx[v]) * static_cast<std::size_t>(grid_.nodes[u]) +
                                      static_cast<std::size_t>(idx[u]);
          const double two_over_h2 = 2.0 / (h_[a] * h_[a]);
          if (idx[a] == 0) s += two_over_h2 * face_phi_[2 * a][on_face];
          if (idx[a] == grid_.nodes[a] - 1) s += two_over_h2 * face_phi_[2 * a + 1][on_face];
        }
        b[c] = s;
        norm2 += s * s;
      }
  iterations_ = 0;
  bool converged = true;
  if (norm2 > 0.0) {
    // phi_ holds the previous solution: a warm start.
    const int status = SUNLinSolSolve(solver_->pcg, nullptr, solver_->x, solver_->b, tolerance_ * std::sqrt(norm2));
    iterations_ = static_cast<int>(SUNLinSolNumIters(solver_->pcg));
    converged = status == SUNLS_SUCCESS;
  } else {
    std::fill(phi_.begin(), phi_.end(), 0.0);
  }
  // E = -grad(phi) at the nodes; at a face node the face potential h/2 away is the neighbour.
  for (int k = 0; k < nk; ++k)
    for (int j = 0; j < nj; ++j)
      for (int i = 0; i < ni; ++i) {
        const std::size_t c = node(i, j, k);
        const int idx[3] = {i, j, k};
        for (std::size_t a = 0; a < 3; ++a) {
          const std::size_t u = (a + 1) % 3, v = (a + 2) % 3;
          const std::size_t on_face = static_cast<std::size_t>(idx[v]) * static_cast<std::size_t>(grid_.nodes[u]) +
                                      static_cast<std::size_t>(idx[u]);
          int lo[3] = {i, j, k}, hi[3] = {i, j, k};
          --lo[a];
          ++hi[a];
          double phi_lo, phi_hi, d_lo = h_[a], d_hi = h_[a];
          if (idx[a] == 0) {
            phi_lo = face_phi_[2 * a][on_face];
            d_lo = 0.5 * h_[a];
          } else {
            phi_lo = phi_[node(lo[0], lo[1], lo[2])];
          }
          if (idx[a] == grid_.nodes[a] - 1) {
            phi_hi = face_phi_[2 * a + 1][on_face];
            d_hi = 0.5 * h_[a];
          } else {
            phi_hi = phi_[node(hi[0], hi[1], hi[2])];
          }
          field_[3 * c + a] = -(phi_hi - phi_lo) / (d_lo + d_hi);
        }
      }
  return converged;
}

void PoissonField::field_at(const double x[3], double out[3]) const {
  std::size_t lower[3];
  double weight[3];
  for (std::size_t a = 0; a < 3; ++a) {
    const double u = (x[a] - grid_.lo[a]) / h_[a] - 0.5;
    const double top = static_cast<double>(grid_.nodes[a] - 1);
    const double clamped = std::isfinite(u) ? std::clamp(u, 0.0, top) : 0.0;
    const double base = std::min(std::floor(clamped), top - 1.0);
    lower[a] = static_cast<std::size_t>(base);
    weight[a] = clamped - base;
  }
  out[0] = out[1] = out[2] = 0.0;
  for (std::size_t corner = 0; corner < 8; ++corner) {
    std::size_t idx[3];
    double w = 1.0;
    for (std::size_t a = 0; a < 3; ++a) {
      const bool up = (corner >> a) & 1u;
      idx[a] = lower[a] + (up ? 1 : 0);
      w *= up ? weight[a] : 1.0 - weight[a];
    }
    if (w == 0.0) continue;
    const double* e = &field_[3 * node(static_cast<int>(idx[0]), static_cast<int>(idx[1]), static_cast<int>(idx[2]))];
    for (std::size_t a = 0; a < 3; ++a) out[a] += w * e[a];
  }
}

void PoissonField::append_state(std::vector<double>& out) const {
  out.insert(out.end(), phi_.begin(), phi_.end());
  out.insert(out.end(), field_.begin(), field_.end());
}

bool PoissonField::restore_state(const double* data, std::size_t size) {
  if (size != phi_.size() + field_.size()) return false;
  std::copy(data, data + phi_.size(), phi_.begin());
  std::copy(data + phi_.size(), data + size, field_.begin());
  return true;
}


}  // namespace tribofix::electrostatics
