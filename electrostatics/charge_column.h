// The particle charge column shared by the electrostatics modules, and its initial value.
#pragma once

#include <cmath>
#include <vector>

#include "electrostatics/keyword_access.h"

namespace tribofix::electrostatics {

inline constexpr const char* kChargeColumn = "charge";  // C

// A new run's charges from DES_CHARGE_INIT(m); a continued run keeps its restored ones. Called by
// each module that uses charge in usr0; doing it twice gives the same values.
inline void initialize_charges(tfx_context* ctx) {
  if (tfx_restarted(ctx)) return;
  double* q = tfx_particle_column(ctx, kChargeColumn);
  const int64_t* phase = tfx_particle_phases(ctx);
  const std::size_t n = tfx_particle_count(ctx);
  if (!q || !phase) return;
  std::vector<double> by_phase(11, 0.0);
  for (int m = 1; m <= 10; ++m) by_phase[static_cast<std::size_t>(m)] = real_keyword(ctx, "DES_CHARGE_INIT", m).value_or(0.0);
  for (std::size_t i = 0; i < n; ++i) {
    const int64_t m = phase[i];
    q[i] = m >= 1 && m <= 10 ? by_phase[static_cast<std::size_t>(m)] : 0.0;
  }
}

// Monitor columns of the charge (declared by each module that uses charge when it is created).
inline void declare_charge_monitors(tfx_context* ctx) {
  for (const char* name : {"charge_mean", "charge_std", "charge_abs_mean", "charge_to_mass_mean", "charge_particles_total",
                           "charge_wall_total"})
    tfx_monitor_add(ctx, name);
}

// Over the owned particles, global sums (COLLECTIVE on several ranks: tfx_allreduce_sum; every
// rank publishes the same values, rank 0 writes them).
inline void publish_charge_monitors(tfx_context* ctx) {
  const double* q = tfx_particle_column(ctx, kChargeColumn);
  const double* m = tfx_particle_column(ctx, "mass");
  const std::size_t owned = tfx_owned_particle_count(ctx);
  double sums[4] = {static_cast<double>(owned), 0.0, 0.0, 0.0};  // count, sum q, sum |q|, sum q/m
  for (std::size_t i = 0; q && i < owned; ++i) {
    sums[1] += q[i];
    sums[2] += std::fabs(q[i]);
    sums[3] += q[i] / m[i];
  }
  tfx_allreduce_sum(ctx, sums, 4);
  const double n = sums[0];
  const double mean = n > 0.0 ? sums[1] / n : 0.0;
  double variance = 0.0;
  for (std::size_t i = 0; q && i < owned; ++i) variance += (q[i] - mean) * (q[i] - mean);
  tfx_allreduce_sum(ctx, &variance, 1);
  tfx_monitor_set(ctx, "charge_mean", mean);
  tfx_monitor_set(ctx, "charge_std", n > 0.0 ? std::sqrt(variance / n) : 0.0);
  tfx_monitor_set(ctx, "charge_abs_mean", n > 0.0 ? sums[2] / n : 0.0);
  tfx_monitor_set(ctx, "charge_to_mass_mean", n > 0.0 ? sums[3] / n : 0.0);
  tfx_monitor_set(ctx, "charge_particles_total", sums[1]);
  tfx_monitor_set(ctx, "charge_wall_total", tfx_wall_charge_total(ctx));
}

}  // namespace tribofix::electrostatics
