#include "des/integrator.h"

#include <algorithm>
#include <initializer_list>

namespace tribofix::des {
namespace {

struct Columns {
  double *x, *y, *z, *vx, *vy, *vz, *wx, *wy, *wz, *fx, *fy, *fz, *tx, *ty, *tz;
  const double *inv_m, *inv_i;
  explicit Columns(ParticleStore& s)
      : x(s.real(Real::X)), y(s.real(Real::Y)), z(s.real(Real::Z)), vx(s.real(Real::VX)), vy(s.real(Real::VY)),
        vz(s.real(Real::VZ)), wx(s.real(Real::WX)), wy(s.real(Real::WY)), wz(s.real(Real::WZ)),
        fx(s.real(Real::FX)), fy(s.real(Real::FY)), fz(s.real(Real::FZ)), tx(s.real(Real::TX)),
        ty(s.real(Real::TY)), tz(s.real(Real::TZ)), inv_m(s.real(Real::InverseMass)),
        inv_i(s.real(Real::InverseInertia)) {}
};

constexpr const char* kPrevious[6] = {"ab2_ax", "ab2_ay", "ab2_az", "ab2_alphax", "ab2_alphay", "ab2_alphaz"};

// The kernels take restrict pointers: the columns never overlap, and without the promise the
// compiler cannot vectorise loops over this many arrays. Each does the arithmetic of one
// particle in a fixed order, so ranges and vector widths do not change the bits.

// v += h a, with a = F/m + g and alpha = T/I.
void kick(std::size_t n, double* __restrict vx, double* __restrict vy, double* __restrict vz, double* __restrict wx,
          double* __restrict wy, double* __restrict wz, const double* __restrict fx, const double* __restrict fy,
          const double* __restrict fz, const double* __restrict tx, const double* __restrict ty,
          const double* __restrict tz, const double* __restrict im, const double* __restrict ii, double h,
          double gx, double gy, double gz) {
  for (std::size_t i = 0; i < n; ++i) {
    vx[i] += h * (fx[i] * im[i] + gx);
    vy[i] += h * (fy[i] * im[i] + gy);
    vz[i] += h * (fz[i] * im[i] + gz);
    wx[i] += h * tx[i] * ii[i];
    wy[i] += h * ty[i] * ii[i];
    wz[i] += h * tz[i] * ii[i];
  }
}

void drift(std::size_t n, double* __restrict x, double* __restrict y, double* __restrict z,
           const double* __restrict vx, const double* __restrict vy, const double* __restrict vz, double h) {
  for (std::size_t i = 0; i < n; ++i) {
    x[i] += h * vx[i];
    y[i] += h * vy[i];
    z[i] += h * vz[i];
  }
}

// Semi-implicit Euler: the kick, then the drift with the new velocity (one pass); with Clear,
// the accumulators are zeroed once read.
template <bool Clear>
void euler(std::size_t n, double* __restrict x, double* __restrict y, double* __restrict z, double* __restrict vx,
           double* __restrict vy, double* __restrict vz, double* __restrict wx, double* __restrict wy,
           double* __restrict wz, double* __restrict fx, double* __restrict fy, double* __restrict fz,
           double* __restrict tx, double* __restrict ty, double* __restrict tz, const double* __restrict im,
           const double* __restrict ii, double h, double gx, double gy, double gz) {
  for (std::size_t i = 0; i < n; ++i) {
    const double ux = vx[i] + h * (fx[i] * im[i] + gx);
    const double uy = vy[i] + h * (fy[i] * im[i] + gy);
    const double uz = vz[i] + h * (fz[i] * im[i] + gz);
    vx[i] = ux;
    vy[i] = uy;
    vz[i] = uz;
    x[i] += h * ux;
    y[i] += h * uy;
    z[i] += h * uz;
    wx[i] += h * tx[i] * ii[i];
    wy[i] += h * ty[i] * ii[i];
    wz[i] += h * tz[i] * ii[i];
    if constexpr (Clear) {
      fx[i] = 0.0;
      fy[i] = 0.0;
      fz[i] = 0.0;
      tx[i] = 0.0;
      ty[i] = 0.0;
      tz[i] = 0.0;
    }
  }
}

void kick(Columns& c, std::size_t n, double h, const std::array<double, 3>& g) {
  kick(n, c.vx, c.vy, c.vz, c.wx, c.wy, c.wz, c.fx, c.fy, c.fz, c.tx, c.ty, c.tz, c.inv_m, c.inv_i, h, g[0], g[1], g[2]);
}

void drift(Columns& c, std::size_t n, double h) { drift(n, c.x, c.y, c.z, c.vx, c.vy, c.vz, h); }

}  // namespace

void add_integrator_columns(ParticleStore& store, Integrator integrator) {
  if (integrator != Integrator::AdamsBashforth) return;
  for (const char* name : kPrevious) store.add_column(name, 0.0);
}

void integrate_euler(ParticleStore& store, double dt, const std::array<double, 3>& gravity) {
  PostForceUpdate(store, Integrator::Euler, dt, gravity, false).apply(0, store.size());
}

void integrate_adams_bashforth(ParticleStore& store, double dt, const std::array<double, 3>& gravity,
                               bool first_step) {
  PostForceUpdate(store, Integrator::AdamsBashforth, dt, gravity, first_step).apply(0, store.size());
}

void verlet_kick_drift(ParticleStore& store, double dt, const std::array<double, 3>& gravity) {
  Columns c(store);
  kick(c, store.size(), 0.5 * dt, gravity);
  drift(c, store.size(), dt);
}

void verlet_kick(ParticleStore& store, double dt, const std::array<double, 3>& gravity) {
  PostForceUpdate(store, Integrator::VelocityVerlet, dt, gravity, false).apply(0, store.size());
}

PostForceUpdate::PostForceUpdate(ParticleStore& store, Integrator integrator, double dt,
                                 const std::array<double, 3>& gravity, bool first_ab2_step)
    : integrator_(integrator), dt_(dt), gravity_(gravity), first_ab2_step_(first_ab2_step) {
  const Columns c(store);
  x_ = c.x, y_ = c.y, z_ = c.z, vx_ = c.vx, vy_ = c.vy, vz_ = c.vz, wx_ = c.wx, wy_ = c.wy, wz_ = c.wz;
  fx_ = c.fx, fy_ = c.fy, fz_ = c.fz, tx_ = c.tx, ty_ = c.ty, tz_ = c.tz, inv_m_ = c.inv_m, inv_i_ = c.inv_i;
  if (integrator == Integrator::AdamsBashforth)
    for (std::size_t k = 0; k < 6; ++k) previous_[k] = store.column(*store.find_column(kPrevious[k]));
}

void PostForceUpdate::apply(std::size_t begin, std::size_t end) const {
  if (end <= begin) return;
  const std::size_t n = end - begin, b = begin;
  const double gx = gravity_[0], gy = gravity_[1], gz = gravity_[2];
  switch (integrator_) {
    case Integrator::Euler:
      euler<false>(n, x_ + b, y_ + b, z_ + b, vx_ + b, vy_ + b, vz_ + b, wx_ + b, wy_ + b, wz_ + b, fx_ + b, fy_ + b, fz_ + b,
            tx_ + b, ty_ + b, tz_ + b, inv_m_ + b, inv_i_ + b, dt_, gx, gy, gz);
      return;
    case Integrator::VelocityVerlet:
      kick(n, vx_ + b, vy_ + b, vz_ + b, wx_ + b, wy_ + b, wz_ + b, fx_ + b, fy_ + b, fz_ + b, tx_ + b, ty_ + b,
           tz_ + b, inv_m_ + b, inv_i_ + b, 0.5 * dt_, gx, gy, gz);
      return;
    case Integrator::AdamsBashforth: break;
  }
  const double dt = dt_;
  const bool first_step = first_ab2_step_;
  double* const* prev = previous_.data();
  for (std::size_t i = begin; i < end; ++i) {
    const double a[6] = {fx_[i] * inv_m_[i] + gx, fy_[i] * inv_m_[i] + gy, fz_[i] * inv_m_[i] + gz,
                         tx_[i] * inv_i_[i],      ty_[i] * inv_i_[i],      tz_[i] * inv_i_[i]};
    double* v[3] = {&vx_[i], &vy_[i], &vz_[i]};
    double* w[3] = {&wx_[i], &wy_[i], &wz_[i]};
    double* x[3] = {&x_[i], &y_[i], &z_[i]};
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

void PostForceUpdate::apply_and_clear(std::size_t begin, std::size_t end) const {
  if (end <= begin) return;
  if (integrator_ == Integrator::Euler) {  // in the same pass
    const std::size_t b = begin;
    euler<true>(end - begin, x_ + b, y_ + b, z_ + b, vx_ + b, vy_ + b, vz_ + b, wx_ + b, wy_ + b, wz_ + b, fx_ + b,
                fy_ + b, fz_ + b, tx_ + b, ty_ + b, tz_ + b, inv_m_ + b, inv_i_ + b, dt_, gravity_[0], gravity_[1],
                gravity_[2]);
    return;
  }
  apply(begin, end);
  for (double* f : {fx_, fy_, fz_, tx_, ty_, tz_}) std::fill(f + begin, f + end, 0.0);
}

}  // namespace tribofix::des
