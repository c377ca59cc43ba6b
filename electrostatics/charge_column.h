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

inline void publish_charge_monitors(tfx_context* ctx) {
  const double* q = tfx_particle_column(ctx, kChargeColumn);
  const double* m = tfx_particle_column(ctx, "mass");
  const std::size_t n = tfx_particle_count(ctx);
  double sum = 0.0, sum_abs = 0.0, sum_qm = 0.0;
  for (std::size_t i = 0; q && i < n; ++i) {
    sum += q[i];
    sum_abs += std::fabs(q[i]);
    sum_qm += q[i] / m[i];
  }
  const double mean = n ? sum / static_cast<double>(n) : 0.0;
  double variance = 0.0;
  for (std::size_t i = 0; q && i < n; ++i) variance += (q[i] - mean) * (q[i] - mean);
  tfx_monitor_set(ctx, "charge_mean", mean);
  tfx_monitor_set(ctx, "charge_std", n ? std::sqrt(variance / static_cast<double>(n)) : 0.0);
  tfx_monitor_set(ctx, "charge_abs_mean", n ? sum_abs / static_cast<double>(n) : 0.0);
  tfx_monitor_set(ctx, "charge_to_mass_mean", n ? sum_qm / static_cast<double>(n) : 0.0);
  tfx_monitor_set(ctx, "charge_particles_total", sum);
  tfx_monitor_set(ctx, "charge_wall_total", tfx_wall_charge_total(ctx));
}

}  // namespace tribofix::electrostatics
