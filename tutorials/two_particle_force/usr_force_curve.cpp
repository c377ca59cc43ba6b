// Tutorial two_particle_force: the seed's Fig. 1 from a real run.
//   usr0      builds the separation sweep, opens force_curve.csv (refuses to overwrite one)
//   usr0_des  at each time step, places the small sphere at the next separation from the big one
//   usr1_des  records the electrostatic force the DIPOLE module applied to it, next to the
//             Coulomb and exact (tfx_exact_two_sphere_force) values, and holds both spheres still
//   usr3      closes the file and draws force_curve.png (plot_force_curve.py, Debian's matplotlib)
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "usr/tribofix_usr.h"

namespace {

constexpr double kCoulomb = 8.9875517923e9;  // 1/(4 pi eps0), N m^2 / C^2

struct Sweep {
  std::vector<double> separations;  // surface to surface, m
  std::FILE* csv = nullptr;
  long recorded_step = -1;
  std::string path;
};
Sweep g_sweep;

// Index of the particle with this id (the DEM may re-sort particles).
long index_of(const tfx_context* ctx, int64_t id) {
  const int64_t* ids = tfx_particle_ids(ctx);
  for (size_t i = 0; i < tfx_particle_count(ctx); ++i)
    if (ids[i] == id) return static_cast<long>(i);
  return -1;
}

double column_at(tfx_context* ctx, const char* name, long i) { return tfx_particle_column(ctx, name)[i]; }

}  // namespace

extern "C" void tfx_usr0(tfx_context* ctx) {
  for (int k = 0; k < 150; ++k) g_sweep.separations.push_back(1e-6 * std::pow(1000.0, k / 149.0));
  for (int k = 0; k <= 20; ++k) g_sweep.separations.push_back(220e-6 + 0.5e-6 * k);  // around the sign change
  std::sort(g_sweep.separations.begin(), g_sweep.separations.end());
  const long steps = std::lround((tfx_tstop(ctx) - tfx_time(ctx)) / tfx_dt(ctx));
  if (steps != static_cast<long>(g_sweep.separations.size())) {
    const std::string message = "two_particle_force: TSTOP / DT must be " + std::to_string(g_sweep.separations.size()) +
                                " steps (one per separation), it is " + std::to_string(steps);
    tfx_fail(ctx, message.c_str());
    return;
  }
  g_sweep.path = std::string(tfx_run_dir(ctx)) + "/force_curve.csv";
  if (std::filesystem::exists(g_sweep.path)) {
    tfx_fail(ctx, ("two_particle_force: " + g_sweep.path + " exists (from an earlier run); move it away first").c_str());
    return;
  }
  g_sweep.csv = std::fopen(g_sweep.path.c_str(), "w");
  if (!g_sweep.csv) {
    tfx_fail(ctx, ("two_particle_force: cannot write " + g_sweep.path).c_str());
    return;
  }
  std::fprintf(g_sweep.csv, "separation_m,coulomb_N,dipole_N,exact_N\n");
}

extern "C" void tfx_usr0_des(tfx_context* ctx) {
  const long step = tfx_nstep(ctx);
  const long big = index_of(ctx, 1), small = index_of(ctx, 2);
  if (big < 0 || small < 0 || step >= static_cast<long>(g_sweep.separations.size())) return;
  const double h = column_at(ctx, "radius", big) + column_at(ctx, "radius", small) +
                   g_sweep.separations[static_cast<size_t>(step)];
  tfx_particle_column(ctx, "x")[small] = tfx_particle_column(ctx, "x")[big] + h;
  tfx_particle_column(ctx, "y")[small] = tfx_particle_column(ctx, "y")[big];
  tfx_particle_column(ctx, "z")[small] = tfx_particle_column(ctx, "z")[big];
}

extern "C" void tfx_usr1_des(tfx_context* ctx) {
  const long big = index_of(ctx, 1), small = index_of(ctx, 2);
  if (big < 0 || small < 0) return;
  const long step = tfx_nstep(ctx);
  if (step != g_sweep.recorded_step && g_sweep.csv) {
    g_sweep.recorded_step = step;
    const double s = g_sweep.separations[static_cast<size_t>(step)];
    const double r1 = column_at(ctx, "radius", big), r2 = column_at(ctx, "radius", small);
    const double q1 = column_at(ctx, "charge", big), q2 = column_at(ctx, "charge", small);
    double k1 = 1.0, k2 = 1.0;
    tfx_keyword_real(ctx, "DES_ES_DIELECTRIC", 1, 0, 0, &k1);
    tfx_keyword_real(ctx, "DES_ES_DIELECTRIC", 2, 0, 0, &k2);
    const double h = r1 + r2 + s;
    // The small sphere sits on +x of the big one: +x force on it is repulsion.
    const double solver = column_at(ctx, "fx", small);
    double exact = 0.0;
    int converged = 0;
    if (tfx_exact_two_sphere_force(r1, r2, q1, q2, k1, k2, h, &exact, &converged) != TFX_OK || !converged)
      tfx_log(ctx, 1, "two_particle_force: the exact series did not converge at this separation");
    std::fprintf(g_sweep.csv, "%.15e,%.15e,%.15e,%.15e\n", s, kCoulomb * q1 * q2 / (h * h), solver, exact);
  }
  // Held: no force, no motion (the next step places them again).
  for (const char* name : {"fx", "fy", "fz", "vx", "vy", "vz"}) {
    tfx_particle_column(ctx, name)[big] = 0.0;
    tfx_particle_column(ctx, name)[small] = 0.0;
  }
}

extern "C" void tfx_usr3(tfx_context* ctx) {
  if (!g_sweep.csv) return;
  std::fclose(g_sweep.csv);
  g_sweep.csv = nullptr;
  tfx_log(ctx, 2, ("two_particle_force: wrote " + g_sweep.path).c_str());
  const std::string script = std::string(tfx_case_dir(ctx)) + "/plot_force_curve.py";
  const std::string command = "/usr/bin/python3 '" + script + "' '" + g_sweep.path + "'";
  if (std::system(command.c_str()) != 0)
    tfx_log(ctx, 1, "two_particle_force: the plot was not drawn (needs Debian's python3-matplotlib); the CSV is complete");
}
