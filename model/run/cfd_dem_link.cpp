#include "model/run/cfd_dem_link.h"

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <limits>

#include "des/coupling/coupling_keywords.h"

namespace tribofix::run {
namespace {

// Adds the wall time of its scope to `into` (and to `also` when given).
class ScopedTime {
 public:
  explicit ScopedTime(double& into, double* also = nullptr)
      : into_(into), also_(also), start_(std::chrono::steady_clock::now()) {}
  ~ScopedTime() {
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    into_ += s;
    if (also_) *also_ += s;
  }
  ScopedTime(const ScopedTime&) = delete;
  ScopedTime& operator=(const ScopedTime&) = delete;

 private:
  double& into_;
  double* also_;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace

CfdDemLink::CfdDemLink(const input::Deck& deck) : settings_(des::coupling::coupling_settings_from_deck(deck)) {}

double CfdDemLink::call_user_drag(const des::coupling::DragInputs& in, void* context) {
  const UserDrag& user = *static_cast<const UserDrag*>(context);
  // NaN unless the hook writes it: a hook that forgets stops the run at the DEM's NaN check.
  double dga = std::numeric_limits<double>::quiet_NaN();
  user.hook(user.ctx, in.particle, static_cast<std::int64_t>(in.phase), in.ep_g, in.mu_g, in.rho_g, in.slip, in.d_p,
            in.rho_p, in.u_g.data(), &dga);
  return dga;
}

bool CfdDemLink::set_user_drag(tfx_drag_hook_fn hook, tfx_context* ctx) {
  if (settings_.drag.law != des::coupling::DragLaw::UserDrag) return true;
  if (!hook) {
    why_ = "DRAG_TYPE = 'USER_DRAG' needs the drag law from the case plugin, but no loaded plugin exports "
           "tfx_usr_drag (MFIX's usr_drag.f): define extern \"C\" void tfx_usr_drag(...) (usr/tribofix_usr.h) in a "
           "usr_*.cpp / usr_*.f90 of the case folder with CALL_USR = .T., or choose a built-in DRAG_TYPE";
    return false;
  }
  user_drag_ = {hook, ctx};
  settings_.drag.user = &CfdDemLink::call_user_drag;
  settings_.drag.user_context = &user_drag_;
  return true;
}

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
  if (scope_) coupling_->set_deposition_scope(scope_);
  const std::size_t n = g.cell_count();
  for (auto* field : {&u_[0], &u_[1], &u_[2], &grad_p_[0], &grad_p_[1], &grad_p_[2], &rho_, &mu_}) field->assign(n, 0.0);
  if (particles_) coupling_->prepare(*particles_);
}

void CfdDemLink::attach_particles(des::ParticleStore* particles) {
  particles_ = particles;
  if (coupling_) coupling_->prepare(*particles_);
}

void CfdDemLink::set_deposition_scope(des::coupling::DepositionScope scope) {
  scope_ = std::move(scope);
  if (coupling_) coupling_->set_deposition_scope(scope_);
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
  const ScopedTime timer(times_.gas_fields);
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
  {
    const ScopedTime timer(times_.volume_fraction);
    coupling_->update_particle_fields(*particles_);
  }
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
  const ScopedTime timer(times_.gas_exchange);
  coupling_->gas_exchange(*particles_, fields(), exchange_);
  std::copy(exchange_.f_gs.begin(), exchange_.f_gs.end(), solver_->drag_coefficient().begin());
  for (int a = 0; a < 3; ++a) {
    const std::vector<double>& source = exchange_.source[static_cast<std::size_t>(a)];
    std::copy(source.begin(), source.end(), solver_->drag_source(a).begin());
  }
  return true;
}

des::io::GridSource CfdDemLink::gas_snapshot_source() {
  return [this]() -> std::optional<des::io::GridSnapshot> {
    if (!solver_) return std::nullopt;
    const grid::CartesianGrid& g = solver_->grid();
    des::io::GridSnapshot snapshot;
    snapshot.group = "gas";
    for (int a = 0; a < 3; ++a) {
      std::vector<double>& nodes = snapshot.nodes[static_cast<std::size_t>(a)];
      for (int m = 0; m <= g.cells(a); ++m) nodes.push_back(g.face_position(a, m));
    }
    const std::size_t n = g.cell_count();
    const auto field = [&](const char* name, auto value) {
      std::vector<double> values(n);
      for (std::size_t c = 0; c < n; ++c) values[c] = value(c);
      snapshot.fields.emplace_back(name, std::move(values));
    };
    const std::span<const double> ep = solver_->volume_fraction_field();
    const std::span<const double> fgs = solver_->drag_coefficient();
    field("EP_G", [&](std::size_t c) { return ep[c]; });
    field("P_G", [&](std::size_t c) { return solver_->pressure(c); });
    static const char* const names[3] = {"U_G", "V_G", "W_G"};
    for (std::size_t a = 0; a < 3; ++a)
      field(names[a], [&](std::size_t c) { return solver_->velocity_at_centre(c)[a]; });
    field("F_GS", [&](std::size_t c) { return fgs[c]; });
    return snapshot;
  };
}

void CfdDemLink::begin_fluid_step() {
  if (!ready()) return;
  const ScopedTime timer(times_.particle_forces, &times_.in_dem);
  coupling_->begin_fluid_step(*particles_, fields());
}

void CfdDemLink::add_particle_forces() {
  if (!ready()) return;
  const ScopedTime timer(times_.particle_forces, &times_.in_dem);
  coupling_->add_particle_forces(*particles_, fields());
}

void CfdDemLink::end_substep() {
  if (!ready()) return;
  const ScopedTime timer(times_.volume_fraction, &times_.in_dem);
  coupling_->end_substep(*particles_);
}

}  // namespace tribofix::run
