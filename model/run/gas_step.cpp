#include "model/run/gas_step.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>

#include "des/io/monitor_csv.h"
#include "des/io/particle_restart.h"
#include "model/fluid/gas_initial_conditions.h"
#include "model/fluid/gas_setup.h"
#include "model/fluid/gas_snapshot.h"
#include "model/fluid/gas_vtk.h"
#include "model/fluid/time_step_control.h"
#include "model/parallel/replicated_grid.h"
#include "model/run/parallel_support.h"
#include "model/run/usr_context.h"

namespace tribofix::run {
namespace {

std::string sci(double value, int digits = 4) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.*E", digits, value);
  return buffer;
}

// The gas state in the restart file (group /gas): every field the next step reads, bit for bit,
// plus the time step control and the snapshot list.
class GasRestartSection final : public RestartSection {
 public:
  const char* name() const override { return "gas"; }
  void attach(fluid::GasSolver* solver, fluid::TimeStepControl* control, fluid::GasSnapshots* snapshots) {
    solver_ = solver;
    control_ = control;
    snapshots_ = snapshots;
  }
  void write(hid_t group) const override {
    using des::io::write_restart_array;
    const grid::CartesianGrid& g = solver_->grid();
    for (int a = 0; a < 3; ++a)
      des::io::write_restart_value(group, std::string("cells_") + "xyz"[a], static_cast<std::int64_t>(g.cells(a)));
    write_restart_array(group, "P_G", solver_->pressure_field());
    write_restart_array(group, "EP_G", solver_->volume_fraction_field());
    write_restart_array(group, "T_G", const_cast<fluid::GasSolver*>(solver_)->temperature_field());
    write_restart_array(group, "previous_mass", const_cast<fluid::GasSolver*>(solver_)->previous_mass_field());
    static const char* const names[3] = {"U_G", "V_G", "W_G"};
    for (int a = 0; a < 3; ++a) write_restart_array(group, names[a], solver_->face_velocities(a));
    const std::array<double, 5> state = control_->state();
    write_restart_array(group, "dt_control", std::span<const double>(state));
    std::vector<double> times;
    std::vector<std::int64_t> indices;
    for (const fluid::GasSnapshots::Entry& e : snapshots_->written()) {
      times.push_back(e.time);
      indices.push_back(e.index);
    }
    write_restart_array(group, "snapshot_times", std::span<const double>(times));
    write_restart_array(group, "snapshot_indices", std::span<const std::int64_t>(indices));
    des::io::write_restart_value(group, "next_snapshot", snapshots_->next_time());
  }
  void read(hid_t group) override {
    for (int a = 0; a < 3; ++a)
      cells_[static_cast<std::size_t>(a)] = des::io::read_restart_integer(group, std::string("cells_") + "xyz"[a]);
    p_ = des::io::read_restart_doubles(group, "P_G");
    ep_ = des::io::read_restart_doubles(group, "EP_G");
    t_ = des::io::read_restart_doubles(group, "T_G");
    previous_ = des::io::read_restart_doubles(group, "previous_mass");
    static const char* const names[3] = {"U_G", "V_G", "W_G"};
    for (int a = 0; a < 3; ++a) u_[static_cast<std::size_t>(a)] = des::io::read_restart_doubles(group, names[a]);
    const std::vector<double> state = des::io::read_restart_doubles(group, "dt_control");
    for (std::size_t i = 0; i < state_.size() && i < state.size(); ++i) state_[i] = state[i];
    const std::vector<double> times = des::io::read_restart_doubles(group, "snapshot_times");
    const std::vector<std::int64_t> indices = des::io::read_restart_int64s(group, "snapshot_indices");
    entries_.clear();
    for (std::size_t i = 0; i < times.size() && i < indices.size(); ++i) entries_.push_back({static_cast<long>(indices[i]), times[i]});
    next_snapshot_ = des::io::read_restart_real(group, "next_snapshot");
    loaded_ = true;
  }
  // Into the restored run's solver; false (with why) when the file does not fit the grid.
  bool apply(fluid::GasSolver& solver, fluid::TimeStepControl& control, fluid::GasSnapshots& snapshots,
             std::string& why) const {
    if (!loaded_) {
      why = "the restart file has no gas state (group /gas): it was written by a run without gas";
      return false;
    }
    const grid::CartesianGrid& g = solver.grid();
    for (int a = 0; a < 3; ++a)
      if (cells_[static_cast<std::size_t>(a)] != g.cells(a) ||
          u_[static_cast<std::size_t>(a)].size() != g.face_count(a)) {
        why = "the gas grid of the restart file differs from the deck's (IMAX/JMAX/KMAX or NO_K changed)";
        return false;
      }
    if (p_.size() != g.cell_count() || ep_.size() != p_.size() || t_.size() != p_.size() || previous_.size() != p_.size()) {
      why = "the gas fields of the restart file do not fit the grid";
      return false;
    }
    std::copy(p_.begin(), p_.end(), solver.pressure_field().begin());
    std::copy(ep_.begin(), ep_.end(), solver.volume_fraction().begin());
    std::copy(t_.begin(), t_.end(), solver.temperature_field().begin());
    std::copy(previous_.begin(), previous_.end(), solver.previous_mass_field().begin());
    for (int a = 0; a < 3; ++a)
      std::copy(u_[static_cast<std::size_t>(a)].begin(), u_[static_cast<std::size_t>(a)].end(),
                solver.velocity_field(a).begin());
    control.restore(state_);
    snapshots.restore(entries_, next_snapshot_);
    return true;
  }

 private:
  fluid::GasSolver* solver_ = nullptr;
  fluid::TimeStepControl* control_ = nullptr;
  fluid::GasSnapshots* snapshots_ = nullptr;
  std::array<std::int64_t, 3> cells_{};
  std::vector<double> p_, ep_, t_, previous_;
  std::array<std::vector<double>, 3> u_;
  std::array<double, 5> state_{};
  std::vector<fluid::GasSnapshots::Entry> entries_;
  double next_snapshot_ = 0.0;
  bool loaded_ = false;
};

// SPX_DT(1..3) (EP_G, P_G, gas velocity in MFIX): the smallest defined, or 0 (no snapshots).
double snapshot_interval(const input::Deck& deck) {
  double interval = std::numeric_limits<double>::infinity();
  for (int i = 1; i <= 3; ++i)
    if (const auto dt = deck.real_if_defined("SPX_DT", i)) interval = std::min(interval, *dt);
  return std::isfinite(interval) ? interval : 0.0;
}

class GasStep final : public StepStage {
 public:
  GasStep(const input::Deck& deck, std::filesystem::path input_file, std::filesystem::path run_dir,
          std::shared_ptr<CfdDemLink> link)
      : link_(std::move(link)),
        deck_(deck),
        input_file_(std::move(input_file)),
        run_dir_(std::move(run_dir)),
        control_(deck.real("DT_MIN"), deck.real("DT_MAX"), deck.real("DT_FAC")) {}

  const char* name() const override { return "gas"; }
  bool iterates() const override { return true; }
  std::vector<RestartSection*> restart_sections() override { return {&section_}; }

  void initialize(tfx_context* ctx, StageServices& services, bool restarted) override {
    services_ = &services;
    input::Diagnostics diagnostics;
    const std::string file = input_file_.string();
    solver_ = fluid::make_gas_solver(deck_, file, diagnostics);
    if (!solver_) {
      std::string messages;
      for (const input::Diagnostic& d : diagnostics.all()) messages += "\n" + d.format();
      tfx_fail(ctx, ("the gas solver could not be set up:" + messages).c_str());
      return;
    }
    // Several ranks (CFD-DEM only, model/run/parallel_support.h): every rank holds the whole gas
    // and runs the same step (docs/parallel.md "CFD-DEM on N ranks"); rank 0 writes its files.
    const WorldRanks world = world_ranks();
    writer_ = world.rank == 0;
    if (world.size > 1) {
      replicated_ = std::make_unique<parallel::ReplicatedGrid>(MPI_COMM_WORLD);
      // The gas solve in slabs of the slowest axis (docs/parallel.md "The gas solve on N ranks"),
      // unless a slab would be empty or the deck asks for the replicated solve.
      const int slab = solver_->grid().active_axes() - 1;
      const int layers = solver_->grid().cells(slab);
      if (deck_.string("GAS_DECOMPOSITION") == "SLABS") {
        if (layers >= world.size)
          solver_->distribute(std::make_shared<fluid::SlabPartition>(MPI_COMM_WORLD, slab, layers));
        else
          services.log(1, "gas: " + std::to_string(layers) + " cell layers along " + std::string(1, "IJK"[slab]) + " for " +
                              std::to_string(world.size) + " ranks; GAS_DECOMPOSITION = 'SLABS' needs one layer per "
                              "rank, so every rank solves the whole gas (as GAS_DECOMPOSITION = 'REPLICATED')");
      }
    }
    snapshots_ = std::make_unique<fluid::GasSnapshots>(run_dir_, ctx->run_name, snapshot_interval(deck_));
    try {
      if (restarted) {
        std::string why;
        if (!section_.apply(*solver_, control_, *snapshots_, why)) {
          tfx_fail(ctx, ("RESTART_1: " + why).c_str());
          return;
        }
        solver_->finish_initialisation(true);
      } else {
        fluid::apply_gas_initial_conditions(*solver_, deck_, file, diagnostics);
        for (const input::Diagnostic& d : diagnostics.all()) services.log(1, d.format());
      }
    } catch (const std::exception& e) {
      tfx_fail(ctx, e.what());
      return;
    }
    section_.attach(solver_.get(), &control_, snapshots_.get());
    if (link_ && !link_->set_user_drag(ctx->user_drag, ctx)) {
      tfx_fail(ctx, link_->why().c_str());
      return;
    }
    if (link_) link_->attach_gas(solver_.get(), restarted);
    const fluid::GasSettings& s = solver_->settings();
    const grid::CartesianGrid& g = solver_->grid();
    char line[400];
    std::snprintf(line, sizeof line,
                  "gas: %d x %d x %d cells%s, %s, mu = %.4E Pa.s, momentum %s/%s, pressure correction %s; MAX_NIT = %d, "
                  "TOL_RESID = %.2E, DT_FAC = %.3g",
                  g.cells(0), g.cells(1), g.cells(2), g.two_d() ? " (2-D, NO_K)" : "",
                  s.ideal_gas ? "ideal gas (MW_AVG)" : ("rho = " + sci(s.density) + " kg/m3").c_str(), s.viscosity,
                  fluid::linear_method_name(s.momentum[0].method), fluid::limiter_name(s.convection[0]),
                  fluid::linear_method_name(s.pressure.method), s.max_iterations, s.tolerance, s.dt_factor);
    services.log(2, line);
    if (const fluid::SlabPartition* slabs = solver_->partition()) {
      std::string layout;
      for (int r = 0; r < slabs->ranks(); ++r)
        layout += (r ? ", " : "") + std::to_string(slabs->first_layer(r) + 1) + "-" + std::to_string(slabs->end_layer(r));
      services.log(2, "gas: solved in slabs of " + std::string(1, "IJK"[slabs->slab_axis()]) + " on " +
                          std::to_string(slabs->ranks()) + " ranks (cell layers " + layout +
                          "; each rank assembles and solves its rows, the solved fields are gathered to every rank; "
                          "the fields' fingerprint is compared across the ranks after each step)");
    } else if (replicated_) {
      services.log(2, "gas: replicated on " + std::to_string(replicated_->ranks()) +
                          " ranks (each deposits its own particles, the deposits are summed in rank order, every rank "
                          "solves the same step; the fields' fingerprint is compared across the ranks after each step)");
    }
    flow_axis_ = main_flow_axis();
    monitor_ = std::make_unique<des::io::MonitorCsv>(run_dir_ / (ctx->run_name + "_gas_monitor.csv"),
                                                     des::io::superseded_folder(run_dir_, ctx->run_name));
    for (const char* column : {"dt", "outer_iterations", "resid_mass", "resid_u", "resid_v", "resid_w",
                               "inflow_kg_s", "outflow_kg_s", "pressure_drop_pa", "pressure_drop_faces_pa"})
      monitor_->add_column(column);
    // Wall time per stage, cumulative (bench/cfd_dem_split reads it): steady_clock around the
    // stages' calls, never per cell or particle.
    timing_ = std::make_unique<des::io::MonitorCsv>(run_dir_ / (ctx->run_name + "_timing.csv"),
                                                    des::io::superseded_folder(run_dir_, ctx->run_name));
    for (const char* column : {"wall_fluid_s", "wall_coupling_volume_fraction_s", "wall_coupling_gas_exchange_s",
                               "wall_coupling_particle_forces_s", "wall_coupling_gas_fields_s", "wall_dem_s",
                               "wall_gas_output_s", "wall_other_s", "fluid_steps", "outer_iterations_total"})
      timing_->add_column(column);
    try {
      vtk_ = std::make_unique<fluid::GasVtkOutput>(fluid::gas_vtk_regions_from_deck(deck_), run_dir_,
                                                    des::io::superseded_folder(run_dir_, ctx->run_name));
      if (writer_) {
        timing_->start(restarted, ctx->time);
        monitor_->start(restarted, ctx->time);
        vtk_->start(ctx->time, ctx->dt, restarted);
        if (!restarted) {
          vtk_->maybe_write(*solver_, ctx->time, ctx->dt);
          snapshots_->maybe_write(*solver_, ctx->time, true);
          write_monitor(ctx->time, ctx->dt);
        }
      }
    } catch (const std::exception& e) {
      tfx_fail(ctx, e.what());
    }
    follow_rank0_failure(ctx);
  }

  IterationResult iterate(tfx_context* ctx) override {
    const Clock::time_point started = Clock::now();
    const CouplingTimes before = link_ ? link_->times() : CouplingTimes{};
    if (have_end_) {  // the DEM stage's end_step, the restart and the log since the last step
      other_s_ += seconds(end_step_done_, started);
      have_end_ = false;
    }
    const IterationResult result = iterate_timed(ctx);
    const Clock::time_point done = Clock::now();
    const CouplingTimes after = link_ ? link_->times() : CouplingTimes{};
    fluid_s_ += seconds(started, done) - (after.total() - before.total());
    outer_total_ += 1.0;
    if (result == IterationResult::Converged) {
      converged_at_ = done;
      have_converged_ = true;
    }
    return result;
  }

  IterationResult iterate_timed(tfx_context* ctx) {
    if (!in_step_) {
      // CFD-DEM: the particles' volume fraction and drag for this step (mfix.md §5.5).
      if (link_ && !link_->before_gas_step()) {
        services_->log(0, "overpacked cells at t = " + sci(ctx->time) + " s (the particles' volume fraction leaves no "
                          "room for gas; DES_EPG_CLIP limits it): " + link_->why() +
                          "; the run stops, the last snapshot and restart are kept");
        return IterationResult::Diverged;
      }
      solver_->begin_step(ctx->dt);
      in_step_ = true;
      iterations_ = 0;
    }
    const fluid::OuterStatus status = solver_->iterate();
    ++iterations_;
    if (status == fluid::OuterStatus::Converged) {
      in_step_ = false;
      if (replicated_ && !replicated_->same_on_every_rank(gas_fingerprint())) {
        services_->log(0, "gas at t = " + sci(ctx->time) + " s: the replicated gas fields differ between the MPI ranks "
                          "after the step (their fingerprints of P_G, EP_G, U_G, V_G, W_G differ): the ranks would "
                          "take different decisions; the run stops on every rank (run it on 1 rank and report this)");
        return IterationResult::Diverged;
      }
      if (link_) link_->after_gas_step();  // the fields the DEM substeps of this step see
      return IterationResult::Converged;
    }
    const bool diverged = status == fluid::OuterStatus::Diverged;
    if (!diverged && iterations_ < solver_->settings().max_iterations) return IterationResult::NotConverged;

    // MFIX: reject the step, DT * DT_FAC, redo it; stop below DT_MIN.
    const fluid::OuterIterationReport& r = solver_->last_report();
    const std::string reason = std::string(diverged ? "diverged" : "MAX_NIT reached") + " after " +
                               std::to_string(iterations_) + " outer iterations (residuals: mass " +
                               sci(r.mass_residual, 2) + ", U " + sci(r.momentum_residual[0], 2) + ", V " +
                               sci(r.momentum_residual[1], 2) + ", W " + sci(r.momentum_residual[2], 2) + ")";
    solver_->reject_step();
    const std::optional<double> smaller = control_.after_failure(ctx->dt);
    if (!smaller) {
      services_->log(0, "gas at t = " + sci(ctx->time) + " s with DT = " + sci(ctx->dt) + " s " + reason + "; " +
                            (control_.adaptive() ? "DT * DT_FAC = " + sci(ctx->dt * deck_.real("DT_FAC")) +
                                                       " s would be below DT_MIN = " + sci(deck_.real("DT_MIN")) + " s"
                                                 : std::string("DT_FAC = 1 keeps DT constant")) +
                            ": the run stops (lower DT or DT_MIN, raise MAX_NIT, or relax UR_FAC); the last restart "
                            "and outputs are kept");
      in_step_ = false;
      return IterationResult::Diverged;
    }
    services_->log(1, "gas at t = " + sci(ctx->time) + " s with DT = " + sci(ctx->dt) + " s " + reason +
                          ": DT reduced to " + sci(*smaller) + " s and the step redone");
    ctx->dt = *smaller;
    solver_->begin_step(ctx->dt);
    iterations_ = 0;
    return IterationResult::NotConverged;
  }

  void end_step(tfx_context* ctx) override {
    const Clock::time_point started = Clock::now();
    if (have_converged_) {  // the non-iterating stages ran in between: the DEM substeps
      dem_s_ += seconds(converged_at_, started);
      have_converged_ = false;
    }
    solver_->accept_step();
    const double step_dt = step_dt_of(ctx);
    const fluid::OuterIterationReport& r = solver_->last_report();
    char line[300];
    std::snprintf(line, sizeof line, "gas t = %.5E s  DT = %.4E s  NIT = %d  resid mass %.2E  U %.2E  V %.2E  W %.2E",
                  ctx->time, step_dt, iterations_, r.mass_residual, r.momentum_residual[0], r.momentum_residual[1],
                  r.momentum_residual[2]);
    services_->log(3, line);
    last_iterations_ = iterations_;
    try {
      if (writer_) {
        snapshots_->maybe_write(*solver_, ctx->time);
        vtk_->maybe_write(*solver_, ctx->time, step_dt);
        write_monitor(ctx->time, step_dt);
      }
    } catch (const std::exception& e) {
      tfx_fail(ctx, e.what());
    }
    ++fluid_steps_;
    try {
      if (writer_) write_timing(ctx->time, started);
    } catch (const std::exception& e) {
      tfx_fail(ctx, e.what());
    }
    follow_rank0_failure(ctx);
    const double next = control_.after_success(ctx->dt, iterations_);
    if (next != ctx->dt)
      services_->log(3, "gas: DT " + sci(ctx->dt) + " s -> " + sci(next) + " s (outer iterations per simulated second)");
    ctx->dt = next;
  }

 private:
  // The DT of the step just done (the run loop restores the nominal DT before end_step; only the
  // shortened last step differs).
  double step_dt_of(const tfx_context* ctx) const { return ctx->dt; }

  // Several ranks: rank 0 writes the gas files; when that failed, every rank stops with it (the
  // others would wait for rank 0 in the next collective). No-op on one rank.
  void follow_rank0_failure(tfx_context* ctx) const {
    if (!replicated_) return;
    if (value_of_rank0(ctx->failed ? 1 : 0) != 0 && !ctx->failed)
      tfx_fail(ctx, "rank 0 could not write the gas outputs (its log says why)");
  }

  // The fields a replicated gas step must leave identical on every rank.
  std::uint64_t gas_fingerprint() const {
    std::uint64_t h = parallel::fingerprint(solver_->pressure_field());
    h = parallel::fingerprint(solver_->volume_fraction_field(), h);
    for (int a = 0; a < 3; ++a) h = parallel::fingerprint(solver_->face_velocities(a), h);
    return h;
  }

  // The axis of the first inflow region's normal, else of gravity, else y.
  int main_flow_axis() const {
    for (const fluid::GasBc& bc : solver_->boundaries().regions())
      if (bc.kind == fluid::GasBcKind::MassInflow || bc.kind == fluid::GasBcKind::PressureInflow)
        return geometry::face_axis(bc.face);
    const std::array<double, 3>& g = solver_->settings().gravity;
    int axis = 1;
    for (int a = 0; a < 3; ++a)
      if (std::fabs(g[static_cast<std::size_t>(a)]) > std::fabs(g[static_cast<std::size_t>(axis)])) axis = a;
    return axis;
  }

  using Clock = std::chrono::steady_clock;
  static double seconds(Clock::time_point from, Clock::time_point to) {
    return std::chrono::duration<double>(to - from).count();
  }

  void write_timing(double time, Clock::time_point end_step_started) {
    const CouplingTimes t = link_ ? link_->times() : CouplingTimes{};
    timing_->set("wall_fluid_s", fluid_s_);
    timing_->set("wall_coupling_volume_fraction_s", t.volume_fraction);
    timing_->set("wall_coupling_gas_exchange_s", t.gas_exchange);
    timing_->set("wall_coupling_particle_forces_s", t.particle_forces);
    timing_->set("wall_coupling_gas_fields_s", t.gas_fields);
    timing_->set("wall_dem_s", dem_s_ - t.in_dem);  // the DEM stage without the coupling inside its substeps
    const Clock::time_point now = Clock::now();
    gas_output_s_ += seconds(end_step_started, now);
    timing_->set("wall_gas_output_s", gas_output_s_);
    timing_->set("wall_other_s", other_s_);
    timing_->set("fluid_steps", static_cast<double>(fluid_steps_));
    timing_->set("outer_iterations_total", outer_total_);
    timing_->write_row(time);
    end_step_done_ = Clock::now();
    have_end_ = true;
  }

  void write_monitor(double time, double dt) {
    const fluid::OuterIterationReport& r = solver_->last_report();
    const fluid::GasSolver::FlowRates flow = solver_->boundary_mass_flow();
    monitor_->set("dt", dt);
    monitor_->set("outer_iterations", static_cast<double>(iterations_));
    monitor_->set("resid_mass", r.mass_residual);
    monitor_->set("resid_u", r.momentum_residual[0]);
    monitor_->set("resid_v", r.momentum_residual[1]);
    monitor_->set("resid_w", r.momentum_residual[2]);
    monitor_->set("inflow_kg_s", flow.inflow);
    monitor_->set("outflow_kg_s", flow.outflow);
    // Between the first and the last cell layer along the main flow axis.
    const grid::CartesianGrid& g = solver_->grid();
    const int last = g.cells(flow_axis_) - 1;
    monitor_->set("pressure_drop_pa", solver_->layer_mean_pressure(flow_axis_, 0) -
                                          solver_->layer_mean_pressure(flow_axis_, last));
    // Between the two end faces, extrapolated linearly from the two outermost layers at each end:
    // the bed pressure drop counts the particles below the first layer's centre too.
    if (last >= 1) {
      const double p0 = solver_->layer_mean_pressure(flow_axis_, 0), p1 = solver_->layer_mean_pressure(flow_axis_, 1);
      const double pn = solver_->layer_mean_pressure(flow_axis_, last);
      const double pm = solver_->layer_mean_pressure(flow_axis_, last - 1);
      monitor_->set("pressure_drop_faces_pa", (p0 + 0.5 * (p0 - p1)) - (pn + 0.5 * (pn - pm)));
    }
    monitor_->write_row(time);
  }

  std::shared_ptr<CfdDemLink> link_;
  const input::Deck& deck_;
  std::filesystem::path input_file_, run_dir_;
  StageServices* services_ = nullptr;
  std::unique_ptr<fluid::GasSolver> solver_;
  fluid::TimeStepControl control_;
  std::unique_ptr<fluid::GasSnapshots> snapshots_;
  std::unique_ptr<des::io::MonitorCsv> monitor_;
  std::unique_ptr<fluid::GasVtkOutput> vtk_;
  GasRestartSection section_;
  bool writer_ = true;                                  // rank 0 (or the only rank) writes the files
  std::unique_ptr<parallel::ReplicatedGrid> replicated_;  // several ranks: the replication check
  bool in_step_ = false;
  int iterations_ = 0;
  int last_iterations_ = 0;
  int flow_axis_ = 1;
  // Wall-time accounting (write_timing).
  std::unique_ptr<des::io::MonitorCsv> timing_;
  Clock::time_point converged_at_{}, end_step_done_{};
  bool have_converged_ = false, have_end_ = false;
  double fluid_s_ = 0.0, dem_s_ = 0.0, gas_output_s_ = 0.0, other_s_ = 0.0, outer_total_ = 0.0;
  long fluid_steps_ = 0;
};

}  // namespace

std::unique_ptr<StepStage> make_gas_step(const input::Deck& deck, const std::filesystem::path& input_file,
                                         const std::filesystem::path& run_dir, std::shared_ptr<CfdDemLink> link) {
  if (!fluid::gas_requested(deck)) return nullptr;
  return std::make_unique<GasStep>(deck, input_file, run_dir, std::move(link));
}

}  // namespace tribofix::run
