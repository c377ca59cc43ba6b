#include "des/coupling/gas_forces.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace tribofix::des::coupling {

namespace {
constexpr double kFourThirdsPi = 4.0 / 3.0 * std::numbers::pi;
}

GasParticleCoupling::GasParticleCoupling(Grid grid, CouplingSettings settings)
    : grid_(grid), settings_(settings), use_(stencil_use(settings.interpolation)),
      eps_s_(grid.size(), 0.0), eps_g_(grid.size(), 1.0) {
  if (settings_.interpolation.scheme == InterpScheme::SquareDpvm) {
    const double r = 0.5 * settings_.interpolation.width;
    const double dmin = std::min({grid_.dx[0], grid_.dx[1], grid_.cells[2] > 1 ? grid_.dx[2] : grid_.dx[0]});
    if (!(r > 0.0) || r > dmin)
      throw std::invalid_argument("SQUARE_DPVM needs 0 < DES_INTERP_WIDTH/2 <= the smallest cell width");
  }
}

void GasParticleCoupling::prepare(ParticleStore& particles) {
  fgp_col_ = particles.add_column(kFgpColumn);
  for (int d = 0; d < 3; ++d) dragfc_col_[static_cast<std::size_t>(d)] = particles.add_column(kDragFcColumns[d]);
  prepared_ = true;
  update_particle_fields(particles);
}

// Several ranks: the owned rows only. The ghost copies after them get no gas force (their owners
// integrate them, and the DEM sends only their pair reactions back) and deposit nothing.
std::size_t GasParticleCoupling::coupled_rows(const ParticleStore& particles) const {
  return scope_ ? std::min(scope_.owned_rows(), particles.size()) : particles.size();
}

void GasParticleCoupling::compute_weights(const ParticleStore& particles) {
  const std::size_t rows = coupled_rows(particles);
  weights_.compute(grid_, settings_.interpolation, particles.real(Real::X), particles.real(Real::Y),
                   particles.real(Real::Z), rows);
  binned_generation_ = particles.layout_generation();
  binned_size_ = particles.size();
  binned_rows_ = rows;
}

void GasParticleCoupling::update_particle_fields(const ParticleStore& particles) {
  compute_weights(particles);
  const std::size_t n = binned_rows_;
  scratch_volume_.resize(n);
  const double* r = particles.real(Real::Radius);
  for (std::size_t p = 0; p < n; ++p) scratch_volume_[p] = kFourThirdsPi * r[p] * r[p] * r[p];
  if (!scope_) {
    volume_fractions(grid_, weights_, use_.volume_deposit, scratch_volume_.data(), settings_.epg_clip, eps_s_, eps_g_,
                     report_);
    return;
  }
  // Several ranks: the owned particles' volumes, summed over the ranks, then ε_s and ε_g from the
  // sum (the same bits on every rank, so every rank reports the same cells).
  deposit(weights_, use_.volume_deposit, scratch_volume_.data(), eps_s_, n);  // n: the owned rows
  scope_.sum_over_ranks(eps_s_);
  if (!finish_volume_fractions(grid_, settings_.epg_clip, eps_s_, eps_g_, report_)) return;
  count_reported_particles(weights_, n, report_);
  std::vector<double> counts(report_.cells.size());
  for (std::size_t k = 0; k < counts.size(); ++k) counts[k] = static_cast<double>(report_.cells[k].particles);
  scope_.sum_over_ranks(counts);
  for (std::size_t k = 0; k < counts.size(); ++k) report_.cells[k].particles = static_cast<std::size_t>(counts[k]);
}

void GasParticleCoupling::ensure_binned(const ParticleStore& particles) {
  if (particles.layout_generation() == binned_generation_ && particles.size() == binned_size_ &&
      coupled_rows(particles) == binned_rows_)
    return;
  // Several ranks: a re-sort or migration moves rows, not particles, so the summed ε_s stands; the
  // sum is collective and this may run on one rank only (at its forces), hence weights only.
  if (scope_)
    compute_weights(particles);
  else
    update_particle_fields(particles);
}

void GasParticleCoupling::particle_forces(ParticleStore& particles, const GasFields& gas, bool add, bool hold) {
  if (!prepared_) throw std::logic_error("GasParticleCoupling::prepare was not called");
  ensure_binned(particles);
  const std::size_t n = binned_rows_;
  const double* x_v[3] = {particles.real(Real::VX), particles.real(Real::VY), particles.real(Real::VZ)};
  double* f[3] = {particles.real(Real::FX), particles.real(Real::FY), particles.real(Real::FZ)};
  const double* radius = particles.real(Real::Radius);
  const double* mass = particles.real(Real::Mass);
  const std::int64_t* phase = particles.integer(Int::Phase);
  double* fgp = particles.column(fgp_col_);
  double* hold_f[3] = {particles.column(dragfc_col_[0]), particles.column(dragfc_col_[1]),
                       particles.column(dragfc_col_[2])};
  for (std::size_t p = 0; p < n; ++p) {
    const std::uint32_t own = weights_.own_cell(p);
    double ep = interpolate(weights_, p, use_.scalars, gas.ep_g.data());
    if (ep < 1.0e-6) ep = gas.ep_g[own];  // drag_gs_des1.f: guard of ghost/odd interpolations
    double ug[3], slip[3];
    for (int d = 0; d < 3; ++d) {
      ug[d] = interpolate(weights_, p, use_.velocity, gas.u[static_cast<std::size_t>(d)].data());
      slip[d] = ug[d] - x_v[d][p];
    }
    const double r = radius[p];
    const double vp = kFourThirdsPi * r * r * r;
    DragInputs in;
    in.ep_g = ep;
    in.mu_g = gas.mu_g[own];
    in.rho_g = gas.rho_g[own];
    in.slip = std::sqrt(slip[0] * slip[0] + slip[1] * slip[1] + slip[2] * slip[2]);
    in.d_p = 2.0 * r;
    in.rho_p = mass[p] / vp;
    in.phase = static_cast<long>(phase[p]);
    in.particle = p;
    in.u_g = {ug[0], ug[1], ug[2]};
    // d_mean left at d_p: MFIX des_drag_gp builds DPA from the particle's own diameter for every
    // phase, so its DEM BVK correction factor is 1 (y = 1) whenever Σ_m ε_s,m = ε_s.
    const double coeff = drag_coefficient(settings_.drag, in) * vp;  // F_gp = DgA V_p (drag_gp_des.f)
    fgp[p] = coeff;
    if (!add && !hold) continue;
    for (int d = 0; d < 3; ++d) {
      const double gp = interpolate(weights_, p, use_.scalars, gas.grad_p[static_cast<std::size_t>(d)].data());
      const double force = coeff * slip[d] - vp * gp;  // drag + Model A pressure force -V_p ∇p
      if (hold) hold_f[d][p] = force;
      if (add) f[d][p] += force;
    }
  }
}

void GasParticleCoupling::gas_exchange(ParticleStore& particles, const GasFields& gas, GasMomentumExchange& out) {
  const std::size_t cells = grid_.size();
  out.f_gs.assign(cells, 0.0);
  for (auto& s : out.source) s.assign(cells, 0.0);
  particle_forces(particles, gas, false, false);  // F_gp with the current v_p (DRAG_GS_GAS1)
  fgp_fresh_ = true;
  if (settings_.oneway) return;  // DES_ONEWAY_COUPLED: no back-reaction on the gas
  const double inv_vol = 1.0 / grid_.cell_volume();
  const double* v[3] = {particles.real(Real::VX), particles.real(Real::VY), particles.real(Real::VZ)};
  const double* fgp = particles.column(fgp_col_);
  // Several ranks: the owned rows only, then the sum over the ranks (DepositionScope).
  const std::size_t rows = coupled_rows(particles);
  for (std::size_t p = 0; p < rows; ++p) {
    const double a = fgp[p] * inv_vol;
    if (!use_.drag_deposit) {
      const std::uint32_t c = weights_.own_cell(p);
      out.f_gs[c] += a;
      for (int d = 0; d < 3; ++d) out.source[static_cast<std::size_t>(d)][c] += a * v[d][p];
      continue;
    }
    const std::uint32_t* c = weights_.cells(p);
    const double* w = weights_.weights(p);
    for (std::size_t k = 0, m = weights_.count(p); k < m; ++k) {
      const double aw = a * w[k];
      out.f_gs[c[k]] += aw;
      for (int d = 0; d < 3; ++d) out.source[static_cast<std::size_t>(d)][c[k]] += aw * v[d][p];
    }
  }
  if (!scope_) return;
  // One collective for the four arrays: f_gs, source x, y, z.
  scratch_sum_.resize(4 * cells);
  std::copy(out.f_gs.begin(), out.f_gs.end(), scratch_sum_.begin());
  for (std::size_t d = 0; d < 3; ++d)
    std::copy(out.source[d].begin(), out.source[d].end(), scratch_sum_.begin() + static_cast<std::ptrdiff_t>((d + 1) * cells));
  scope_.sum_over_ranks(scratch_sum_);
  std::copy(scratch_sum_.begin(), scratch_sum_.begin() + static_cast<std::ptrdiff_t>(cells), out.f_gs.begin());
  for (std::size_t d = 0; d < 3; ++d)
    std::copy(scratch_sum_.begin() + static_cast<std::ptrdiff_t>((d + 1) * cells),
              scratch_sum_.begin() + static_cast<std::ptrdiff_t>((d + 2) * cells), out.source[d].begin());
}

void GasParticleCoupling::begin_fluid_step(ParticleStore& particles, const GasFields& gas) {
  if (settings_.explicitly_coupled) {
    if (!prepared_) throw std::logic_error("GasParticleCoupling::prepare was not called");
    ensure_binned(particles);
    if (!fgp_fresh_) particle_forces(particles, gas, false, false);
    // DRAG_FC = F_gp (u_g@p - v_p) - V_p ∇p@p with the F_gp of the gas side (drag_gs_des1.f,
    // calc_pg_grad.f), held over the substeps.
    const std::size_t n = binned_rows_;
    const double* v[3] = {particles.real(Real::VX), particles.real(Real::VY), particles.real(Real::VZ)};
    const double* radius = particles.real(Real::Radius);
    const double* fgp = particles.column(fgp_col_);
    for (std::size_t p = 0; p < n; ++p) {
      const double r = radius[p];
      const double vp = kFourThirdsPi * r * r * r;
      for (int d = 0; d < 3; ++d) {
        const auto dd = static_cast<std::size_t>(d);
        const double ug = interpolate(weights_, p, use_.velocity, gas.u[dd].data());
        const double gp = interpolate(weights_, p, use_.scalars, gas.grad_p[dd].data());
        particles.column(dragfc_col_[dd])[p] = fgp[p] * (ug - v[d][p]) - vp * gp;
      }
    }
  }
  fgp_fresh_ = false;
}

void GasParticleCoupling::add_particle_forces(ParticleStore& particles, const GasFields& gas) {
  if (!settings_.explicitly_coupled) {
    particle_forces(particles, gas, true, false);
    return;
  }
  // calc_drag_des.f: FC += DRAG_FC (a column, so it survives the DEM's re-sorting).
  const std::size_t n = coupled_rows(particles);
  for (int d = 0; d < 3; ++d) {
    double* f = particles.real(static_cast<Real>(static_cast<std::size_t>(Real::FX) + static_cast<std::size_t>(d)));
    const double* held = particles.column(dragfc_col_[static_cast<std::size_t>(d)]);
    for (std::size_t p = 0; p < n; ++p) f[p] += held[p];
  }
}

void GasParticleCoupling::end_substep(const ParticleStore& particles) {
  // des_time_march.f: PARTICLES_IN_CELL, CALC_INTERP_WEIGHTS, COMP_MEAN_FIELDS every substep
  // unless explicitly coupled (then only when the particle layout changed, i.e. at the DEM's
  // neighbour-search re-sorts).
  if (settings_.explicitly_coupled)
    ensure_binned(particles);
  else
    update_particle_fields(particles);
}

}  // namespace tribofix::des::coupling
