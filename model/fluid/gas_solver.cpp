#include "model/fluid/gas_solver.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace tribofix::fluid {
namespace {

std::size_t sz(int v) { return static_cast<std::size_t>(v); }

grid::CellIndex shifted(grid::CellIndex c, int axis, int by) {
  c[axis] += by;
  return c;
}

// fn(id, index) for the faces [begin, end) of axis, in id order (i fastest), stepping the index
// instead of decoding every id (CartesianGrid::face_index divides twice per call).
template <class Fn>
void for_each_face(const grid::CartesianGrid& g, int axis, std::size_t begin, std::size_t end, Fn&& fn) {
  if (begin >= end) return;
  const std::array<int, 3> counts = g.face_counts(axis);
  grid::CellIndex f = g.face_index(axis, begin);
  for (std::size_t id = begin; id < end; ++id) {
    fn(id, f);
    if (++f.i == counts[0]) {
      f.i = 0;
      if (++f.j == counts[1]) {
        f.j = 0;
        ++f.k;
      }
    }
  }
}

}  // namespace

GasSolver::GasSolver(grid::CartesianGrid grid, GasBoundaries boundaries, GasSettings settings)
    : grid_(std::move(grid)), boundaries_(std::move(boundaries)), settings_(settings) {
  const std::size_t cells = grid_.cell_count();
  p_.assign(cells, 0.0);
  ep_.assign(cells, 1.0);
  rho_.assign(cells, settings_.density);
  temperature_.assign(cells, 293.15);
  previous_mass_.assign(cells, 0.0);
  drag_coefficient_.assign(cells, 0.0);
  for (int a = 0; a < 3; ++a) {
    const std::size_t faces = grid_.face_count(a);
    u_[sz(a)].assign(faces, 0.0);
    mass_flux_[sz(a)].assign(faces, 0.0);
    d_coefficient_[sz(a)].assign(faces, 0.0);
    drag_source_[sz(a)].assign(cells, 0.0);
    fixed_[sz(a)].assign(faces, 1);
    fixed_value_[sz(a)].assign(faces, 0.0);
    if (a >= grid_.active_axes()) continue;
    // Which faces carry a momentum equation: interior faces and PI/PO faces.
    const int n = grid_.cells(a);
    for (std::size_t f = 0; f < faces; ++f) {
      const grid::CellIndex fi = grid_.face_index(a, f);
      if (fi[a] > 0 && fi[a] < n) {
        fixed_[sz(a)][f] = 0;
        continue;
      }
      const bool upper = fi[a] == n;
      const GasBc& bc = boundaries_.at(shifted(fi, a, upper ? -1 : 0), a, upper);
      if (bc.pressure_bc()) fixed_[sz(a)][f] = 0;
      else if (bc.kind == GasBcKind::MassInflow) fixed_value_[sz(a)][f] = bc.velocity[sz(a)];
    }
    momentum_matrix_[sz(a)].resize(grid_.face_counts(a));
    momentum_rhs_[sz(a)].assign(faces, 0.0);
    momentum_solver_[sz(a)] = std::make_unique<KrylovSolver>(settings_.momentum[sz(a)], faces, sundials_);
    face_end_[sz(a)] = faces;
  }
  pressure_matrix_.resize(grid_.cells());
  pressure_rhs_.assign(cells, 0.0);
  pressure_correction_.assign(cells, 0.0);
  pressure_solver_ = std::make_unique<KrylovSolver>(settings_.pressure, cells, sundials_);
  cell_end_ = cells;
}

void GasSolver::distribute(std::shared_ptr<const SlabPartition> partition) {
  if (!partition || partition->slab_axis() != grid_.active_axes() - 1 ||
      partition->layers() != grid_.cells(partition->slab_axis()))
    throw std::logic_error("GasSolver::distribute: the slabs must split the slowest active axis' cells");
  partition_ = std::move(partition);
  for (int a = 0; a < grid_.active_axes(); ++a) {
    momentum_solver_[sz(a)] =
        std::make_unique<KrylovSolver>(settings_.momentum[sz(a)], grid_.face_counts(a), sundials_, *partition_);
    face_begin_[sz(a)] = momentum_solver_[sz(a)]->row_begin();
    face_end_[sz(a)] = face_begin_[sz(a)] + momentum_solver_[sz(a)]->size();
  }
  pressure_solver_ = std::make_unique<KrylovSolver>(settings_.pressure, grid_.cells(), sundials_, *partition_);
  cell_begin_ = pressure_solver_->row_begin();
  cell_end_ = cell_begin_ + pressure_solver_->size();
}

void GasSolver::gather_rows(int axis, std::vector<double>& field) const {
  if (!partition_) return;
  const std::array<int, 3> counts = axis < 0 ? grid_.cells() : grid_.face_counts(axis);
  const int slab = partition_->slab_axis();
  std::size_t plane = 1;
  for (int a = 0; a < slab; ++a) plane *= sz(counts[sz(a)]);
  partition_->gather(field, plane, counts[sz(slab)]);
}

void GasSolver::update_density() {
  if (!settings_.ideal_gas) {
    std::fill(rho_.begin(), rho_.end(), settings_.density);
    return;
  }
  for (std::size_t c = 0; c < rho_.size(); ++c)
    rho_[c] = (p_[c] + settings_.reference_pressure) * settings_.molecular_weight / (kGasConstant * temperature_[c]);
}

void GasSolver::finish_initialisation(bool keep_previous_mass) {
  update_density();
  for (std::size_t c = 0; c < rho_.size(); ++c)
    if (!(rho_[c] > 0.0) || !(ep_[c] > 0.0 && ep_[c] <= 1.0))
      throw std::runtime_error(
          !(rho_[c] > 0.0)
              ? "the initial gas density is not positive (ideal gas: P_G + P_REF must be the absolute pressure > 0; "
                "give IC_P_G / BC_P_G in absolute Pa or set P_REF)"
              : "an initial gas volume fraction is outside (0, 1]; expected 0 < IC_EP_G <= 1");
  if (!keep_previous_mass)
    for (std::size_t c = 0; c < rho_.size(); ++c) previous_mass_[c] = rho_[c] * ep_[c];
  for (int a = 0; a < grid_.active_axes(); ++a)
    for (std::size_t f = 0; f < u_[sz(a)].size(); ++f)
      if (fixed_[sz(a)][f]) u_[sz(a)][f] = fixed_value_[sz(a)][f];
  update_mass_fluxes();
}

void GasSolver::set_hydrostatic_pressure() {
  const std::array<double, 3>& g = settings_.gravity;
  std::array<double, 3> x0{};
  double p0 = 0.0;
  bool found = false;
  for (const GasBc& bc : boundaries_.regions()) {
    if (!bc.pressure_bc()) continue;
    const int axis = geometry::face_axis(bc.face);
    const bool upper = geometry::face_is_upper(bc.face);
    for (int a = 0; a < 3; ++a) x0[sz(a)] = 0.5 * (grid_.box().lo[sz(a)] + grid_.box().hi[sz(a)]);
    // MFIX holds BC_P_G in the ghost cell, half a cell beyond the face.
    x0[sz(axis)] = upper ? grid_.box().hi[sz(axis)] + 0.5 * grid_.spacing(axis)
                         : grid_.box().lo[sz(axis)] - 0.5 * grid_.spacing(axis);
    p0 = bc.pressure;
    found = true;
    break;
  }
  if (!found) {
    // P_G = 0 at the highest cell centre (the smallest g.x).
    double lowest = std::numeric_limits<double>::infinity();
    for (std::size_t c = 0; c < p_.size(); ++c) {
      const std::array<double, 3> x = grid_.cell_centre(grid_.cell_index(c));
      const double h = g[0] * x[0] + g[1] * x[1] + g[2] * x[2];
      if (h < lowest) {
        lowest = h;
        x0 = x;
      }
    }
  }
  for (std::size_t c = 0; c < p_.size(); ++c) {
    const std::array<double, 3> x = grid_.cell_centre(grid_.cell_index(c));
    const double work = g[0] * (x[0] - x0[0]) + g[1] * (x[1] - x0[1]) + g[2] * (x[2] - x0[2]);
    if (settings_.ideal_gas) {
      const double absolute = (p0 + settings_.reference_pressure) *
                              std::exp(settings_.molecular_weight * work / (kGasConstant * temperature_[c]));
      p_[c] = absolute - settings_.reference_pressure;
    } else {
      p_[c] = p0 + settings_.density * work;
    }
  }
}

double GasSolver::face_mass_density(int axis, const grid::CellIndex& f) const {
  const int n = grid_.cells(axis);
  const int ia = f[axis];
  const auto mass = [&](const grid::CellIndex& c) { return rho_[grid_.cell(c)] * ep_[grid_.cell(c)]; };
  if (ia > 0 && ia < n) return 0.5 * (mass(shifted(f, axis, -1)) + mass(f));
  const bool upper = ia == n;
  const grid::CellIndex inside = shifted(f, axis, upper ? -1 : 0);
  const GasBc& bc = boundaries_.at(inside, axis, upper);
  const double u = u_[sz(axis)][grid_.face(axis, f)];
  const bool outflow = upper ? u > 0.0 : u < 0.0;
  if (bc.wall()) return 0.0;
  if (bc.kind == GasBcKind::PressureOutflow && outflow) return mass(inside);
  if (outflow && bc.kind == GasBcKind::PressureInflow) return mass(inside);
  return rho_[grid_.cell(inside)] * bc.volume_fraction;  // inflow: the BC's eps_g, the gas density next to it
}

void GasSolver::update_mass_fluxes(bool whole) {
  for (int a = 0; a < 3; ++a) {
    std::vector<double>& m = mass_flux_[sz(a)];
    if (a >= grid_.active_axes()) {
      std::fill(m.begin(), m.end(), 0.0);
      continue;
    }
    // Several ranks, inside an outer iteration: the fluxes this rank's assembly reads, the faces
    // within two layers of its slab (its stencils reach one); the inputs are whole on every rank,
    // so these are the bits a whole update gives.
    std::size_t begin = 0, end = m.size();
    if (partition_ && !whole) {
      const int slab = partition_->slab_axis();
      const std::array<int, 3> counts = grid_.face_counts(a);
      std::size_t plane = 1;
      for (int b = 0; b < slab; ++b) plane *= sz(counts[sz(b)]);
      const int first = std::max(0, partition_->first_layer(partition_->rank()) - 2);
      const int last = std::min(counts[sz(slab)], partition_->end_layer(partition_->rank()) + 3);
      begin = sz(first) * plane;
      end = sz(last) * plane;
    }
    const double area = grid_.face_area(a);
    const std::vector<double>& u = u_[sz(a)];
    for_each_face(grid_, a, begin, end,
                  [&](std::size_t f, const grid::CellIndex& fi) { m[f] = face_mass_density(a, fi) * u[f] * area; });
  }
}

void GasSolver::begin_step(double dt) {
  dt_ = dt;
  iteration_ = 0;
  p_old_ = p_;
  rho_old_ = rho_;
  for (int a = 0; a < 3; ++a) u_old_[sz(a)] = u_[sz(a)];
}

void GasSolver::reject_step() {
  p_ = p_old_;
  rho_ = rho_old_;
  for (int a = 0; a < 3; ++a) u_[sz(a)] = u_old_[sz(a)];
  iteration_ = 0;
  update_mass_fluxes();
}

void GasSolver::accept_step() {
  for (std::size_t c = 0; c < rho_.size(); ++c) previous_mass_[c] = rho_[c] * ep_[c];
}

// Momentum of component `axis` on its staggered control volumes (seed eq. 4): the CV of face f
// spans from the centre of cell P (below f) to the centre of cell N (above f).
void GasSolver::assemble_momentum(int axis) {
  StencilMatrix& A = momentum_matrix_[sz(axis)];
  std::vector<double>& b = momentum_rhs_[sz(axis)];
  std::vector<double>& u = u_[sz(axis)];
  A.clear_rows(face_begin_[sz(axis)], face_end_[sz(axis)]);
  const int n = grid_.cells(axis);
  const double volume = grid_.cell_volume();
  const double mu = settings_.viscosity;
  const double area_a = grid_.face_area(axis);
  const double d_a = grid_.spacing(axis);
  const Limiter limiter = settings_.convection[sz(axis)];
  const std::array<int, 3> counts = grid_.face_counts(axis);
  const auto eps = [&](const grid::CellIndex& c) { return cell_value(ep_, c); };
  const auto mass = [&](const grid::CellIndex& c) { return cell_value(rho_, c) * cell_value(ep_, c); };
  const auto mass_flux_of_cell_face = [&](int b_axis, grid::CellIndex c, int side) {
    // The flux through the b_axis face on `side` (0 low, 1 high) of cell c (clamped into the grid).
    for (int a = 0; a < 3; ++a) c[a] = std::clamp(c[a], 0, grid_.cells(a) - 1);
    c[b_axis] += side;
    return mass_flux_[sz(b_axis)][grid_.face(b_axis, c)];
  };

  struct Link {
    std::size_t neighbour;
    double outflow;  // mass flux out of the CV through this face, kg/s
    int axis;
    int step;        // +1: the neighbour is the next face along axis, -1 the previous
  };
  std::vector<Link> links;
  links.reserve(6);

  for (std::size_t row = face_begin_[sz(axis)]; row < face_end_[sz(axis)]; ++row) {
    if (fixed_[sz(axis)][row]) {
      A.diagonal(row) = 1.0;
      b[row] = fixed_value_[sz(axis)][row];
      u[row] = b[row];
      continue;
    }
    const grid::CellIndex f = grid_.face_index(axis, row);
    const int ia = f[axis];
    const grid::CellIndex P = shifted(f, axis, -1), N = f;
    const bool ghost_p = ia == 0, ghost_n = ia == n;
    const GasBc* bc_p = ghost_p ? &boundaries_.at(N, axis, false) : nullptr;
    const GasBc* bc_n = ghost_n ? &boundaries_.at(P, axis, true) : nullptr;
    const double p_p = ghost_p ? bc_p->pressure : p_[grid_.cell(P)];
    const double p_n = ghost_n ? bc_n->pressure : p_[grid_.cell(N)];
    const double eps_f = 0.5 * (eps(P) + eps(N));
    const double mass_f = 0.5 * (mass(P) + mass(N));
    const double previous_f = 0.5 * (cell_value(previous_mass_, P) + cell_value(previous_mass_, N));
    double diagonal = 0.0, source = 0.0;
    links.clear();
    const auto link = [&](std::size_t neighbour, double diffusion, double outflow, int link_axis, int step) {
      const double coefficient = diffusion + std::max(-outflow, 0.0);
      diagonal += diffusion + std::max(outflow, 0.0);
      if (fixed_[sz(axis)][neighbour]) {
        source += coefficient * fixed_value_[sz(axis)][neighbour];  // known value folded into b
      } else {
        A.neighbour(2 * link_axis + (step > 0 ? 1 : 0), row) = coefficient;
        links.push_back({neighbour, outflow, link_axis, step});
      }
    };

    // Faces of the CV normal to axis, at the centres of P and N.
    if (!ghost_n) {
      const double flux = 0.5 * (mass_flux_of_cell_face(axis, N, 0) + mass_flux_of_cell_face(axis, N, 1));
      link(row + A.stride(axis), mu * eps(N) * area_a / d_a, flux, axis, +1);
    } else {
      diagonal += mass_flux_[sz(axis)][row];  // zero-gradient velocity beyond a PI/PO face
    }
    if (!ghost_p) {
      const double flux = 0.5 * (mass_flux_of_cell_face(axis, P, 0) + mass_flux_of_cell_face(axis, P, 1));
      link(row - A.stride(axis), mu * eps(P) * area_a / d_a, -flux, axis, -1);
    } else {
      diagonal += -mass_flux_[sz(axis)][row];
    }

    // Faces of the CV normal to the tangential axes.
    for (int t = 0; t < grid_.active_axes(); ++t) {
      if (t == axis) continue;
      const double area_t = grid_.face_area(t);
      const double d_t = grid_.spacing(t);
      for (const int side : {0, 1}) {
        const int next = f[t] + (side ? 1 : -1);
        const double sign = side ? 1.0 : -1.0;
        if (next >= 0 && next < counts[sz(t)]) {
          const double flux = 0.5 * (mass_flux_of_cell_face(t, P, side) + mass_flux_of_cell_face(t, N, side));
          const double eps_edge =
              0.25 * (eps(P) + eps(N) + eps(shifted(P, t, side ? 1 : -1)) + eps(shifted(N, t, side ? 1 : -1)));
          link(side ? row + A.stride(t) : row - A.stride(t), mu * eps_edge * area_t / d_t, sign * flux, t,
               side ? 1 : -1);
          continue;
        }
        // The box face: each half of the CV face belongs to the BC next to its cell.
        for (const grid::CellIndex& half : {P, N}) {
          grid::CellIndex inside = half;
          inside[axis] = std::clamp(inside[axis], 0, n - 1);
          const GasBc& bc = boundaries_.at(inside, t, side == 1);
          const double outflow = sign * 0.5 * mass_flux_of_cell_face(t, inside, side);
          const double wall_diffusion = mu * eps(inside) * (0.5 * area_t) / (0.5 * d_t);
          switch (bc.kind) {
            case GasBcKind::NoSlipWall: diagonal += wall_diffusion; break;
            case GasBcKind::FreeSlipWall: break;
            case GasBcKind::MassInflow:
              diagonal += wall_diffusion + std::max(outflow, 0.0);
              source += (wall_diffusion + std::max(-outflow, 0.0)) * bc.velocity[sz(axis)];
              break;
            case GasBcKind::PressureInflow:
            case GasBcKind::PressureOutflow: diagonal += outflow; break;
          }
        }
      }
    }

    // Transient (implicit Euler), pressure (Model A: -eps grad p), gravity, drag.
    diagonal += mass_f * volume / dt_;
    source += previous_f * volume / dt_ * u_old_[sz(axis)][row];
    source += eps_f * (p_p - p_n) * area_a;
    source += mass_f * settings_.gravity[sz(axis)] * volume;
    const double drag = 0.5 * (cell_value(drag_coefficient_, P) + cell_value(drag_coefficient_, N));
    diagonal += drag * volume;
    source += 0.5 * (cell_value(drag_source_[sz(axis)], P) + cell_value(drag_source_[sz(axis)], N)) * volume;

    // TVD deferred correction: F (phi_limited - phi_upwind) from the latest iterate.
    if (limiter != Limiter::Upwind)
      for (const Link& l : links) {
        const bool out = l.outflow > 0.0;
        const std::size_t up = out ? row : l.neighbour, down = out ? l.neighbour : row;
        const grid::CellIndex up_index = grid_.face_index(axis, up);
        const int direction = out ? -l.step : l.step;  // from the upwind value away from the face
        const int beyond = up_index[l.axis] + direction;
        double phi_uu = u[up];
        if (beyond >= 0 && beyond < counts[sz(l.axis)]) {
          const std::size_t uu = direction > 0 ? up + A.stride(l.axis) : up - A.stride(l.axis);
          phi_uu = u[uu];
        }
        const double face_value = limited_face_value(limiter, phi_uu, u[up], u[down]);
        source -= l.outflow * (face_value - u[up]);
      }
    A.diagonal(row) = std::max(diagonal, std::numeric_limits<double>::min());
    b[row] = source;
  }
}

OuterStatus GasSolver::solve_momentum(int axis) {
  assemble_momentum(axis);
  StencilMatrix& A = momentum_matrix_[sz(axis)];
  std::vector<double>& b = momentum_rhs_[sz(axis)];
  std::vector<double>& u = u_[sz(axis)];
  // Normalised residual (MFIX): sum |b - A u| / sum |a_P u|, before under-relaxation, with the floor below.
  std::vector<double> Au(u.size());
  A.multiply_rows(u, Au, face_begin_[sz(axis)], face_end_[sz(axis)]);  // u is whole on every rank
  double residual = 0.0, norm = 0.0, floor = 0.0;
  // sum a_P |u| of a component near zero (v in a channel) would make round-off look large: the
  // floor uses the largest gas speed of all components (at least 1e-6 m/s, a still gas).
  double speed = 1e-6;
  for (int a = 0; a < grid_.active_axes(); ++a)
    for (const double value : u_[sz(a)]) speed = std::max(speed, std::fabs(value));
  const double alpha = settings_.relax_velocity[sz(axis)];
  const double area = grid_.face_area(axis);
  const std::size_t begin = face_begin_[sz(axis)], end = face_end_[sz(axis)];
  for (std::size_t row = begin; row < end; ++row) {
    if (fixed_[sz(axis)][row]) {
      d_coefficient_[sz(axis)][row] = 0.0;
      continue;
    }
    residual += std::fabs(b[row] - Au[row]);
    norm += std::fabs(A.diagonal(row) * u[row]);
    floor += A.diagonal(row) * speed;
    const double relaxed = A.diagonal(row) / alpha;
    b[row] += (relaxed - A.diagonal(row)) * u[row];
    A.diagonal(row) = relaxed;
    const grid::CellIndex f = grid_.face_index(axis, row);
    const double eps_f = 0.5 * (cell_value(ep_, shifted(f, axis, -1)) + cell_value(ep_, f));
    d_coefficient_[sz(axis)][row] = eps_f * area / relaxed;  // SIMPLE: du = d (p'_P - p'_N)
  }
  if (partition_) {
    std::array<double, 3> sums{residual, norm, floor};
    partition_->sum(sums);
    residual = sums[0], norm = sums[1], floor = sums[2];
  }
  report_.momentum_residual[sz(axis)] = residual / std::max(norm, floor);
  const LinearSolveStats stats = momentum_solver_[sz(axis)]->solve(
      A, std::span<double>(u).subspan(begin, end - begin), std::span<const double>(b).subspan(begin, end - begin));
  report_.linear_iterations[sz(axis)] = stats.iterations;
  report_.linear_failure = report_.linear_failure || stats.failed;
  gather_rows(axis, u);
  gather_rows(axis, d_coefficient_[sz(axis)]);
  return OuterStatus::Continue;
}

void GasSolver::solve_pressure_correction() {
  StencilMatrix& A = pressure_matrix_;
  A.clear_rows(cell_begin_, cell_end_);
  std::vector<double>& b = pressure_rhs_;
  const double volume = grid_.cell_volume();
  double residual = 0.0, throughput = 0.0, floor = 0.0;
  for (std::size_t c = cell_begin_; c < cell_end_; ++c) {
    const grid::CellIndex ci = grid_.cell_index(c);
    double diagonal = 0.0, imbalance = (rho_[c] * ep_[c] - previous_mass_[c]) * volume / dt_;
    for (int a = 0; a < grid_.active_axes(); ++a) {
      const double area = grid_.face_area(a);
      for (const int side : {0, 1}) {
        const grid::CellIndex fi = shifted(ci, a, side);
        const std::size_t f = grid_.face(a, fi);
        const double flux = mass_flux_[sz(a)][f];
        imbalance += side ? flux : -flux;
        throughput += 0.5 * std::fabs(flux);
        const double coefficient = face_mass_density(a, fi) * area * d_coefficient_[sz(a)][f];
        const bool boundary = side ? ci[a] == grid_.cells(a) - 1 : ci[a] == 0;
        if (!boundary) {
          diagonal += coefficient;
          A.neighbour(2 * a + side, c) = coefficient;
        } else if (boundaries_.at(ci, a, side == 1).pressure_bc()) {
          diagonal += coefficient;  // p' = 0 in the ghost cell (BC_P_G is fixed)
        }
      }
    }
    if (settings_.ideal_gas)  // d rho / d p of the ideal gas in the transient term
      diagonal += ep_[c] * settings_.molecular_weight / (kGasConstant * temperature_[c]) * volume / dt_;
    A.diagonal(c) = diagonal;
    b[c] = -imbalance;
    residual += std::fabs(imbalance);
    floor += 1e-6 * rho_[c] * ep_[c] * volume / dt_;  // a relative mass change of 1e-6 per step
  }
  if (partition_) {
    std::array<double, 3> sums{residual, throughput, floor};
    partition_->sum(sums);
    residual = sums[0], throughput = sums[1], floor = sums[2];
  }
  mass_residual_ = residual / std::max(throughput, floor);
  // Closed incompressible box: the pressure level is free; hold p' = 0 in cell 0 (symmetric).
  // Several ranks: each rank changes the rows it owns.
  const auto owned = [&](std::size_t row) { return row >= cell_begin_ && row < cell_end_; };
  if (!settings_.ideal_gas && !boundaries_.has_pressure_boundary()) {
    for (int a = 0; a < grid_.active_axes(); ++a)
      if (grid_.cells(a) > 1 && owned(A.stride(a))) A.neighbour(2 * a, A.stride(a)) = 0.0;
    if (owned(0)) {
      for (int d = 0; d < 6; ++d) A.neighbour(d, 0) = 0.0;
      A.diagonal(0) = 1.0;
      b[0] = 0.0;
    }
  }
  std::fill(pressure_correction_.begin(), pressure_correction_.end(), 0.0);
  const std::size_t rows = cell_end_ - cell_begin_;
  const LinearSolveStats stats =
      pressure_solver_->solve(A, std::span<double>(pressure_correction_).subspan(cell_begin_, rows),
                              std::span<const double>(b).subspan(cell_begin_, rows));
  report_.linear_iterations[3] = stats.iterations;
  report_.linear_failure = report_.linear_failure || stats.failed;
  gather_rows(-1, pressure_correction_);  // the corrections below run over every row on every rank

  const std::vector<double>& pc = pressure_correction_;
  for (std::size_t c = 0; c < p_.size(); ++c) p_[c] += settings_.relax_pressure * pc[c];
  for (int a = 0; a < grid_.active_axes(); ++a) {
    const int n = grid_.cells(a);
    std::vector<double>& u = u_[sz(a)];
    const std::vector<char>& fixed = fixed_[sz(a)];
    const std::vector<double>& d = d_coefficient_[sz(a)];
    for_each_face(grid_, a, 0, u.size(), [&](std::size_t f, const grid::CellIndex& fi) {
      if (fixed[f]) return;
      const double below = fi[a] > 0 ? pc[grid_.cell(shifted(fi, a, -1))] : 0.0;
      const double above = fi[a] < n ? pc[grid_.cell(fi)] : 0.0;
      u[f] += d[f] * (below - above);
    });
  }
}

OuterStatus GasSolver::iterate() {
  ++iteration_;
  report_ = OuterIterationReport{};
  report_.iteration = iteration_;
  if (before_iteration_) before_iteration_(*this);
  update_mass_fluxes(false);
  for (int a = 0; a < grid_.active_axes(); ++a) solve_momentum(a);
  update_mass_fluxes(false);
  solve_pressure_correction();
  update_density();
  update_mass_fluxes();  // whole: the monitors read the boundary fluxes after the step
  report_.mass_residual = mass_residual_;

  double worst = report_.mass_residual;
  for (int a = 0; a < grid_.active_axes(); ++a) worst = std::max(worst, report_.momentum_residual[sz(a)]);
  bool finite = std::isfinite(worst);
  for (std::size_t c = 0; c < p_.size() && finite; ++c) finite = std::isfinite(p_[c]) && rho_[c] > 0.0;
  if (!finite || worst > settings_.divergence || report_.linear_failure) return OuterStatus::Diverged;
  if (worst < settings_.tolerance) return OuterStatus::Converged;
  return OuterStatus::Continue;
}

std::array<double, 3> GasSolver::velocity_at_centre(std::size_t cell) const {
  const grid::CellIndex c = grid_.cell_index(cell);
  std::array<double, 3> v{0.0, 0.0, 0.0};
  for (int a = 0; a < grid_.active_axes(); ++a)
    v[sz(a)] = 0.5 * (u_[sz(a)][grid_.face(a, c)] + u_[sz(a)][grid_.face(a, shifted(c, a, 1))]);
  return v;
}

std::array<double, 3> GasSolver::pressure_gradient(std::size_t cell) const {
  const grid::CellIndex c = grid_.cell_index(cell);
  std::array<double, 3> gradient{0.0, 0.0, 0.0};
  const double pc = p_[cell];
  for (int a = 0; a < grid_.active_axes(); ++a) {
    const double d = grid_.spacing(a);
    double lo = pc, hi = pc, distance = 0.0;
    if (c[a] > 0) {
      lo = p_[grid_.cell(shifted(c, a, -1))];
      distance += d;
    } else if (const GasBc& bc = boundaries_.at(c, a, false); bc.pressure_bc()) {
      lo = bc.pressure;
      distance += d;
    }
    if (c[a] < grid_.cells(a) - 1) {
      hi = p_[grid_.cell(shifted(c, a, 1))];
      distance += d;
    } else if (const GasBc& bc = boundaries_.at(c, a, true); bc.pressure_bc()) {
      hi = bc.pressure;
      distance += d;
    }
    gradient[sz(a)] = distance > 0.0 ? (hi - lo) / distance : 0.0;
  }
  return gradient;
}

GasSolver::FlowRates GasSolver::boundary_mass_flow() const {
  FlowRates rates;
  for (int a = 0; a < grid_.active_axes(); ++a) {
    const std::vector<double>& m = mass_flux_[sz(a)];
    for (std::size_t f = 0; f < m.size(); ++f) {
      const grid::CellIndex fi = grid_.face_index(a, f);
      if (fi[a] != 0 && fi[a] != grid_.cells(a)) continue;
      const double into = fi[a] == 0 ? m[f] : -m[f];
      if (into > 0.0) rates.inflow += into;
      else rates.outflow -= into;
    }
  }
  return rates;
}

double GasSolver::layer_mean_pressure(int axis, int layer) const {
  double sum = 0.0;
  std::size_t count = 0;
  for (std::size_t c = 0; c < p_.size(); ++c)
    if (grid_.cell_index(c)[axis] == layer) {
      sum += p_[c];
      ++count;
    }
  return count ? sum / static_cast<double>(count) : 0.0;
}

}  // namespace tribofix::fluid
