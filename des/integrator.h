// Time integration of the particles (issue 3 item 5; mfix.md §5.3).
//
// Forces and torques are accumulated in fx..tz by the force stages and zeroed by the DEM step
// before each force evaluation; the integrators read them and leave them in place (velocity
// Verlet needs the last forces at the start of the next substep; restarts store them).
#pragma once

#include <array>
#include <cstddef>

#include "des/particle_store.h"

namespace tribofix::des {

enum class Integrator {
  Euler,           // MFIX 'EULER': semi-implicit (symplectic) Euler, first order
  AdamsBashforth,  // MFIX 'ADAMS_BASHFORTH': AB2 velocity, trapezoidal position
  VelocityVerlet,  // TriboFIX 'VELOCITY_VERLET': kick-drift-kick, second order
};

// The column names AB2 keeps its previous accelerations in (added by add_integrator_columns).
void add_integrator_columns(ParticleStore& store, Integrator integrator);

// Euler: v += dt (F/m + g); x += dt v; w += dt T/I.
void integrate_euler(ParticleStore& store, double dt, const std::array<double, 3>& gravity);

// AB2 (MFIX): v1 = v0 + dt/2 (3 a0 - a_prev); x1 = x0 + dt/2 (v0 + v1); same for w. The first
// step (no previous acceleration) is Euler, as in MFIX. Stores a0 as the next a_prev.
void integrate_adams_bashforth(ParticleStore& store, double dt, const std::array<double, 3>& gravity,
                               bool first_step);

// Velocity Verlet: before the forces, v += dt/2 a(F_old); x += dt v. After: v += dt/2 a(F_new).
void verlet_kick_drift(ParticleStore& store, double dt, const std::array<double, 3>& gravity);
void verlet_kick(ParticleStore& store, double dt, const std::array<double, 3>& gravity);

// The part of a substep that follows the forces (Euler, AB2: the whole update; velocity Verlet:
// the second kick), applied to a range of particles with the columns looked up once, so that
// the DEM can integrate each block of its force sweep while the block is in cache. Any split
// into ranges gives the same bits as one call over all particles (the update is per particle).
// Column pointers are taken at construction: build it after the last column change.
class PostForceUpdate {
 public:
  PostForceUpdate(ParticleStore& store, Integrator integrator, double dt, const std::array<double, 3>& gravity,
                  bool first_ab2_step);
  void apply(std::size_t begin, std::size_t end) const;
  // The same, and then zeroes the range's force and torque accumulators (for a caller that
  // will not need this substep's forces again: the next force evaluation can then skip that).
  void apply_and_clear(std::size_t begin, std::size_t end) const;

 private:
  Integrator integrator_;
  double dt_;
  std::array<double, 3> gravity_;
  bool first_ab2_step_;
  double *x_, *y_, *z_, *vx_, *vy_, *vz_, *wx_, *wy_, *wz_;
  double *fx_, *fy_, *fz_, *tx_, *ty_, *tz_;
  const double *inv_m_, *inv_i_;
  std::array<double*, 6> previous_{};  // AB2's previous accelerations
};

}  // namespace tribofix::des
