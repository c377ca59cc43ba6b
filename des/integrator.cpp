#include "des/integrator.h"

namespace tribofix::des {
namespace {

struct Columns {
  double *x, *y, *z, *vx, *vy, *vz, *wx, *wy, *wz;
  const double *fx, *fy, *fz, *tx, *ty, *tz, *inv_m, *inv_i;
  explicit Columns(ParticleStore& s)
      : x(s.real(Real::X)), y(s.real(Real::Y)), z(s.real(Real::Z)), vx(s.real(Real::VX)), vy(s.real(Real::VY)),
        vz(s.real(Real::VZ)), wx(s.real(Real::WX)), wy(s.real(Real::WY)), wz(s.real(Real::WZ)),
        fx(s.real(Real::FX)), fy(s.real(Real::FY)), fz(s.real(Real::FZ)), tx(s.real(Real::TX)),
        ty(s.real(Real::TY)), tz(s.real(Real::TZ)), inv_m(s.real(Real::InverseMass)),
        inv_i(s.real(Real::InverseInertia)) {}
};

constexpr const char* kPrevious[6] = {"ab2_ax", "ab2_ay", "ab2_az", "ab2_alphax", "ab2_alphay", "ab2_alphaz"};

// v += h a, with a = F/m + g and alpha = T/I.
void kick(Columns& c, std::size_t n, double h, const std::array<double, 3>& g) {
  for (std::size_t i = 0; i < n; ++i) {
    c.vx[i] += h * (c.fx[i] * c.inv_m[i] + g[0]);
    c.vy[i] += h * (c.fy[i] * c.inv_m[i] + g[1]);
    c.vz[i] += h * (c.fz[i] * c.inv_m[i] + g[2]);
    c.wx[i] += h * c.tx[i] * c.inv_i[i];
    c.wy[i] += h * c.ty[i] * c.inv_i[i];
    c.wz[i] += h * c.tz[i] * c.inv_i[i];
  }
}

void drift(Columns& c, std::size_t n, double h) {
  for (std::size_t i = 0; i < n; ++i) {
    c.x[i] += h * c.vx[i];
    c.y[i] += h * c.vy[i];
    c.z[i] += h * c.vz[i];
  }
}

}  // namespace

void add_integrator_columns(ParticleStore& store, Integrator integrator) {
  if (integrator != Integrator::AdamsBashforth) return;
  for (const char* name : kPrevious) store.add_column(name, 0.0);
}

void integrate_euler(ParticleStore& store, double dt, const std::array<double, 3>& gravity) {
  Columns c(store);
  kick(c, store.size(), dt, gravity);
  drift(c, store.size(), dt);
}

void integrate_adams_bashforth(ParticleStore& store, double dt, const std::array<double, 3>& gravity,
                               bool first_step) {
  Columns c(store);
  double* prev[6];
  for (std::size_t k = 0; k < 6; ++k) prev[k] = store.column(*store.find_column(kPrevious[k]));
  const std::size_t n = store.size();
  for (std::size_t i = 0; i < n; ++i) {
    const double a[6] = {c.fx[i] * c.inv_m[i] + gravity[0], c.fy[i] * c.inv_m[i] + gravity[1],
                         c.fz[i] * c.inv_m[i] + gravity[2], c.tx[i] * c.inv_i[i],
                         c.ty[i] * c.inv_i[i],             c.tz[i] * c.inv_i[i]};
    double* v[3] = {&c.vx[i], &c.vy[i], &c.vz[i]};
    double* w[3] = {&c.wx[i], &c.wy[i], &c.wz[i]};
    double* x[3] = {&c.x[i], &c.y[i], &c.z[i]};
    for (std::size_t d = 0; d < 3; ++d) {
      const double v0 = *v[d];
      const double dv = first_step ? dt * a[d] : 0.5 * dt * (3.0 * a[d] - prev[d][i]);
      *v[d] = v0 + dv;
      *x[d] += first_step ? dt * *v[d] : 0.5 * dt * (v0 + *v[d]);  // MFIX: Euler first, then trapezoid
      *w[d] += first_step ? dt * a[3 + d] : 0.5 * dt * (3.0 * a[3 + d] - prev[3 + d][i]);
    }
    for (std::size_t k = 0; k < 6; ++k) prev[k][i] = a[k];
  }
}

void verlet_kick_drift(ParticleStore& store, double dt, const std::array<double, 3>& gravity) {
  Columns c(store);
  kick(c, store.size(), 0.5 * dt, gravity);
  drift(c, store.size(), dt);
}

void verlet_kick(ParticleStore& store, double dt, const std::array<double, 3>& gravity) {
  Columns c(store);
  kick(c, store.size(), 0.5 * dt, gravity);
}

}  // namespace tribofix::des
