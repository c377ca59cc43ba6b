#include "model/run/cfd_dem_link.h"

#include <algorithm>

#include "des/coupling/coupling_keywords.h"

namespace tribofix::run {

CfdDemLink::CfdDemLink(const input::Deck& deck) : settings_(des::coupling::coupling_settings_from_deck(deck)) {}

void CfdDemLink::attach_gas(fluid::GasSolver* solver, bool restarted) {
  solver_ = solver;
  initial_fraction_pending_ = !restarted;
  const grid::CartesianGrid& g = solver->grid();
  des::coupling::Grid grid;
  for (int a = 0; a < 3; ++a) {
    grid.lo[static_cast<std::size_t>(a)] = g.box().lo[static_cast<std::size_t>(a)];
    grid.dx[static_cast<std::size_t>(a)] = g.spacing(a);
    grid.cells[static_cast<std::size_t>(a)] = g.cells(a);
  }
  coupling_ = std::make_unique<des::coupling::GasParticleCoupling>(grid, settings_);
  const std::size_t n = g.cell_count();
  for (auto* field : {&u_[0], &u_[1], &u_[2], &grad_p_[0], &grad_p_[1], &grad_p_[2], &rho_, &mu_}) field->assign(n, 0.0);
  if (particles_) coupling_->prepare(*particles_);
}

void CfdDemLink::attach_particles(des::ParticleStore* particles) {
  particles_ = particles;
  if (coupling_) coupling_->prepare(*particles_);
}

des::coupling::GasFields CfdDemLink::fields() const {
  des::coupling::GasFields f;
  f.ep_g = coupling_->eps_g();
  for (std::size_t a = 0; a < 3; ++a) {
    f.u[a] = u_[a];
    f.grad_p[a] = grad_p_[a];
  }
  f.rho_g = rho_;
  f.mu_g = mu_;
  return f;
}

void CfdDemLink::after_gas_step() {
  if (!solver_) return;
  const std::size_t n = solver_->grid().cell_count();
  const std::span<const double> density = solver_->density_field();
  for (std::size_t c = 0; c < n; ++c) {
    const std::array<double, 3> u = solver_->velocity_at_centre(c);
    const std::array<double, 3> gp = solver_->pressure_gradient(c);
    for (std::size_t a = 0; a < 3; ++a) {
      u_[a][c] = u[a];
      grad_p_[a][c] = gp[a];
    }
    rho_[c] = density.size() == n ? density[c] : solver_->settings().density;
    mu_[c] = solver_->settings().viscosity;
  }
  have_fields_ = true;
}

bool CfdDemLink::before_gas_step() {
  if (!ready()) return true;
  if (!have_fields_) after_gas_step();  // the first step: the initial gas fields
  coupling_->update_particle_fields(*particles_);
  if (coupling_->report().fatal_count() > 0) {
    why_ = coupling_->report().message(5);
    return false;
  }
  const std::span<const double> eps_g = coupling_->eps_g();
  std::span<double> ep = solver_->volume_fraction();
  std::copy(eps_g.begin(), eps_g.end(), ep.begin());
  if (initial_fraction_pending_) {
    solver_->finish_initialisation(false);  // the old level: the gas between the particles
    initial_fraction_pending_ = false;
  }
  coupling_->gas_exchange(*particles_, fields(), exchange_);
  std::copy(exchange_.f_gs.begin(), exchange_.f_gs.end(), solver_->drag_coefficient().begin());
  for (int a = 0; a < 3; ++a) {
    const std::vector<double>& source = exchange_.source[static_cast<std::size_t>(a)];
    std::copy(source.begin(), source.end(), solver_->drag_source(a).begin());
  }
  return true;
}

void CfdDemLink::begin_fluid_step() {
  if (ready()) coupling_->begin_fluid_step(*particles_, fields());
}

void CfdDemLink::add_particle_forces() {
  if (ready()) coupling_->add_particle_forces(*particles_, fields());
}

void CfdDemLink::end_substep() {
  if (ready()) coupling_->end_substep(*particles_);
}

}  // namespace tribofix::run
