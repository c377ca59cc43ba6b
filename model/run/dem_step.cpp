#include "model/run/dem_step.h"

#include <mpi.h>

#include <algorithm>
#include <cstdio>
#include <vector>

#include "des/dem_setup.h"
#include "des/io/h5_util.h"
#include "des/io/monitor_csv.h"
#include "des/io/particle_restart.h"
#include "des/io/snapshot_writer.h"
#include "des/io/vtp_writer.h"
#include "des/particle_source.h"
#include "des/wall_charge.h"
#include "model/parallel/dem_parallel.h"
#include "model/parallel/pair_history_io.h"
#include "model/parallel/parallel_particle_io.h"
#include "model/parallel/parallel_snapshot.h"
#include "model/parallel/replicated_grid.h"
#include "model/run/collective_restart.h"
#include "model/run/parallel_support.h"
#include "model/run/usr_context.h"

namespace tribofix::run {
namespace {

// The neighbour list's pair payloads (tangential springs, contact states) in the restart. The
// list is rebuilt just before every restart write (DemSolver::rebuild_neighbors) and again from
// the restored particles at a restart, so the slots of both builds are the same pairs in the
// same order; the payloads are copied slot for slot after checking the pair count. A restart
// written by N ranks holds the id-keyed layout instead (model/parallel/pair_history_io.h, written
// by ParallelParticleSection below); reading accepts both, and applies that one by id.
class ContactHistorySection final : public RestartSection {
 public:
  const char* name() const override { return "contact_history"; }
  // The list whose payloads a serial run writes: the solver's.
  void attach(des::NeighborList* list, std::size_t spring, std::size_t state) {
    list_ = list;
    spring_handle_ = spring;
    state_handle_ = state;
  }
  void write(hid_t group) const override {
    const std::size_t pairs = list_->pair_count();
    des::io::write_restart_value(group, "pairs", static_cast<std::int64_t>(pairs));
    write_payload(group, "spring", spring_handle_, pairs);
    write_payload(group, "state", state_handle_, pairs);
  }
  void read(hid_t group) override {
    loaded_ = true;
    keyed_ = parallel::is_pair_history(group);
    if (keyed_) {
      entries_ = parallel::read_pair_history(group);
      return;
    }
    pairs_ = static_cast<std::size_t>(des::io::read_restart_integer(group, "pairs"));
    spring_ = des::io::read_restart_doubles(group, "spring", 3);
    state_ = des::io::read_restart_doubles(group, "state", 2);
  }
  // After the restored run built its list: copy the payloads in. False when the lists differ.
  bool apply(des::DemSolver& solver) const {
    if (!loaded_) return true;
    des::NeighborList& list = solver.neighbors();
    if (keyed_) {
      // Every rank holds every restored particle here: the whole list takes the entries.
      parallel::DemParallel::apply_history(list, solver.particles(), solver.spring_payload(), solver.state_payload(),
                                           entries_, solver.particles().size());
      return true;
    }
    if (list.pair_count() != pairs_ || spring_.size() != 3 * pairs_ || state_.size() != 2 * pairs_) return false;
    std::copy(spring_.begin(), spring_.end(), list.payload(solver.spring_payload()));
    std::copy(state_.begin(), state_.end(), list.payload(solver.state_payload()));
    return true;
  }

 private:
  void write_payload(hid_t group, const char* name, std::size_t handle, std::size_t pairs) const {
    const std::size_t width = list_->payload_width(handle);
    des::io::write_restart_array(group, name, std::span<const double>(list_->payload(handle), pairs * width), width);
  }
  des::NeighborList* list_ = nullptr;
  std::size_t spring_handle_ = 0, state_handle_ = 0;
  std::size_t pairs_ = 0;
  std::vector<double> spring_, state_;
  std::vector<parallel::PairHistory> entries_;  // the id-keyed layout
  bool loaded_ = false;
  bool keyed_ = false;
};

// The particles of a run on N > 1 ranks in the restart, in the group /particles of the serial
// layout (des/io/particle_restart.h), written by write_restart_collective (collective_restart.h):
// rank 0 writes the wall charge part (the merged field, the same on every rank) in the serial
// pass; then every rank writes its owned rows (write_particles_collective: rank 0's rows, then
// rank 1's, ...) and its share of the contact history in the id-keyed layout. No gather.
class ParallelParticleSection final : public CollectiveRestartSection {
 public:
  ParallelParticleSection(const des::ParticleStore& store, const des::WallCharges& wall_charges)
      : store_(store), wall_charges_(wall_charges) {}
  const char* name() const override { return "particles"; }
  // Before each write (prepare_restart): the owned rows and this rank's history entries.
  void set(std::size_t owned, std::vector<parallel::PairHistory> history) {
    owned_ = owned;
    history_ = std::move(history);
  }
  void write(hid_t group) const override {
    des::io::h5::Handle sub = create(group, wall_charges_.name());
    wall_charges_.write(sub.get());
  }
  void write_collective(MPI_Comm comm, hid_t group) const override {
    parallel::write_particles_collective(comm, group, store_, owned_);
    des::io::h5::Handle sub = create(group, "contact_history");
    parallel::write_pair_history_collective(comm, sub.get(), history_);
  }
  void read(hid_t) override { throw RestartError("ParallelParticleSection only writes"); }

 private:
  static des::io::h5::Handle create(hid_t group, const char* name) {
    try {
      return des::io::h5::create_group(group, name);
    } catch (const des::io::h5::Error& e) {
      throw RestartError(std::string("restart group /particles: ") + e.what());
    }
  }
  const des::ParticleStore& store_;
  const des::WallCharges& wall_charges_;
  std::size_t owned_ = 0;
  std::vector<parallel::PairHistory> history_;
};

// Cells of the case's grid along x, y, z (IMAX/JMAX/KMAX; 1 where undefined or NO_K).
std::array<int, 3> grid_cells(const input::Deck& deck) {
  std::array<int, 3> cells{1, 1, 1};
  const char* names[3] = {"IMAX", "JMAX", "KMAX"};
  for (std::size_t a = 0; a < 3; ++a)
    if (deck.defined(names[a])) cells[a] = static_cast<int>(std::max<long>(1, deck.integer(names[a])));
  if (deck.logical("NO_K")) cells[2] = 1;
  return cells;
}

class DemStep final : public StepStage {
 public:
  DemStep(const input::Deck& deck, std::filesystem::path input_file, std::filesystem::path run_dir,
          std::shared_ptr<CfdDemLink> link)
      : link_(std::move(link)),
        deck_(deck),
        input_file_(std::move(input_file)),
        run_dir_(std::move(run_dir)),
        read_section_(restored_) {
    read_section_.add_part(history_);
    read_section_.add_part(wall_charges_);
  }

  const char* name() const override { return "DEM"; }

  std::vector<RestartSection*> restart_sections() override {
    if (parallel_write_section_) return {parallel_write_section_.get()};
    if (write_section_) return {write_section_.get()};
    return {&read_section_};
  }
  void prepare_restart() override {
    if (!solver_) return;
    if (!parallel_) {
      solver_->rebuild_neighbors();
      return;
    }
    // Every rank's wall deposits into the field rank 0 writes (collective).
    wall_charges_.merge([](std::span<double> values) { sum_over_world(values); });
    // Every rank writes its owned particles and its pairs' history into the file collectively
    // (ParallelParticleSection; no gather): any rank count reads it (N -> M; docs/parallel.md).
    if (!parallel_write_section_) return;  // initialize stopped before it was made
    parallel_write_section_->set(parallel_->owned(), parallel_->restart_history(*solver_));
    const std::string summary = parallel_->summary(*solver_);
    if (parallel_->root()) services_->log(2, summary);
  }

  void initialize(tfx_context* ctx, StageServices& services, bool restarted) override {
    services_ = &services;
    des::ParticleStore particles;
    if (restarted) {
      particles = std::move(restored_);
    } else {
      input::Diagnostics diagnostics;
      particles = des::load_particles(deck_, std::filesystem::absolute(input_file_).parent_path(),
                                      input_file_.string(), diagnostics);
      std::string messages;
      for (const input::Diagnostic& d : diagnostics.all()) {
        if (d.severity == input::Severity::Warning) services.log(1, d.format());
        else messages += (messages.empty() ? "" : "\n") + d.format();
      }
      if (diagnostics.has_errors()) {
        tfx_fail(ctx, ("the initial particles could not be made:\n" + messages).c_str());
        return;
      }
      if (!refuse_initial_overlaps(ctx, services, particles)) return;
    }
    solver_ = des::make_dem_solver(deck_, input_file_.string(), std::move(particles));
    if (!restarted && !refuse_wall_overlaps(ctx, services, solver_->particles(), solver_->domain())) return;
    // A particle moving more than DES_OVERLAP_ABORT of its radius in one substep stops the run
    // (des/dem_solver.h: it could pass through a particle or a wall unseen).
    solver_->limit_substep_move(deck_.real("DES_OVERLAP_ABORT"));
    // Columns the modules asked for while being created (e.g. "charge"); a restored store has them.
    for (const auto& [column, initial_value] : ctx->pending_columns) solver_->particles().add_column(column, initial_value);
    ctx->pending_columns.clear();
    solver_->prepare(restarted);
    if (restarted && !history_.apply(*solver_)) {
      tfx_fail(ctx, "the contact history in the restart file does not match the restored particles' neighbour "
                    "list (the restart was written by another TriboFIX version or settings); it cannot continue "
                    "bit-identically");
      return;
    }
    history_.attach(&solver_->neighbors(), solver_->spring_payload(), solver_->state_payload());
    if (!start_parallel(ctx, services)) return;
    if (parallel_) {
      parallel_write_section_ = std::make_unique<ParallelParticleSection>(solver_->particles(), wall_charges_);
    } else {
      write_section_ = std::make_unique<des::io::ParticleRestartSection>(solver_->particles());
      write_section_->add_part(history_);
      write_section_->add_part(wall_charges_);
    }
    if (!wall_charges_.configure(solver_->domain(), grid_cells(deck_))) {
      tfx_fail(ctx, "the wall charge in the restart file does not fit this case's walls and grid (IMAX/JMAX/KMAX or "
                    "the wall BC regions changed since it was written)");
      return;
    }
    ctx->wall_charges = &wall_charges_;
    if (parallel_) wall_charges_.set_deferred(true);  // each rank's deposits, merged where read

    const des::DemSettings& settings = solver_->settings();
    ctx->particles = &solver_->particles();
    if (link_ && parallel_) connect_parallel_coupling();
    if (link_) link_->attach_particles(&solver_->particles());
    ctx->domain = &solver_->domain();
    pair_lists_ = std::make_unique<des::PairLists>(settings.skin);
    for (double range : ctx->pending_pair_ranges) pair_lists_->open(range);
    ctx->pair_lists = pair_lists_.get();
    if (parallel_) {
      // The modules' pair lists over owned + ghost rows: the ghosts cover their ranges (collective).
      for (double range : ctx->pending_pair_ranges) parallel_->cover_range(*solver_, range);
      ctx->cover_pair_range = [this, ctx](double gap) {
        const double before = parallel_->ghost_distance();
        parallel_->cover_range(*solver_, gap);
        ctx->particles = &solver_->particles();
        if (parallel_->ghost_distance() != before) {
          char line[200];
          std::snprintf(line, sizeof line, "parallel DEM: ghosts within %.4E m for a module's pair list (range %.4E m)",
                        parallel_->ghost_distance(), gap);
          services_->log(2, line);
        }
      };
      ctx->owned_particles = [this] { return parallel_->owned(); };
      ctx->refresh_column = [this](std::size_t column) { parallel_->add_refresh_column(column); };
      ctx->reverse_column = [this](std::size_t column) { parallel_->add_reverse_column(column); };
      ctx->reverse_add = [this](std::span<const std::size_t> columns) { parallel_->reverse_add(*solver_, columns); };
    }
    ctx->pending_pair_ranges.clear();
    ctx_ = ctx;
    ctx->dtsolid = settings.dtsolid;
    ctx->des_time = ctx->time;
    char line[300];
    if (ctx->dt <= 0.0) {
      // Pure granular without DT: the run loop steps in chunks of DTSOLID (MFIX would run the
      // whole simulation as one step, calling usr1 once).
      ctx->dt = static_cast<double>(deck_.integer("DES_GRANULAR_CHUNK")) * settings.dtsolid;
      std::snprintf(line, sizeof line, "pure granular run without DT: DT = DES_GRANULAR_CHUNK x DTSOLID = %.4E s",
                    ctx->dt);
      services.log(2, line);
    }
    std::snprintf(line, sizeof line,
                  "DEM: %zu particles, DTSOLID = %.4E s (collision time %.4E s), neighbour skin %.3E m, %s",
                  solver_->particles().size(), settings.dtsolid, settings.collision_time, settings.skin,
                  deck_.string("DES_INTG_METHOD").c_str());
    services.log(2, line);

    // NFACTOR (MFIX init_settling_dem.f): a new coupled run first takes NFACTOR DEM substeps
    // without the gas (no drag or pressure force, no usr*_des hooks); TIME does not advance.
    if (!restarted && link_ && deck_.integer("NFACTOR") > 0) {
      SettlingHooks idle;
      const long settling = deck_.integer("NFACTOR");
      if (parallel_) {
        if (!settle_parallel(ctx, static_cast<double>(settling) * settings.dtsolid)) return;
      } else if (!solver_->advance(ctx->time, static_cast<double>(settling) * settings.dtsolid, ctx->gravity, idle)) {
        tfx_fail(ctx, ("DEM settling period (NFACTOR): " + solver_->failure()).c_str());
        return;
      }
      services.log(2, "DEM settling period: NFACTOR = " + std::to_string(settling) +
                          " substeps without gas coupling, done (TIME unchanged)");
    }

    // Parallel runs: rank 0 keeps the index, the monitor and the VTK files; every rank writes
    // its particles into the snapshots (write_outputs_parallel).
    const bool writer = !parallel_ || parallel_->root();
    snapshot_run_name_ = ctx->run_name;
    if (link_) snapshot_grid_ = link_->gas_snapshot_source();
    std::string error;
    try {
      if (writer) {
        const std::optional<double> interval = des::io::snapshot_interval(deck_);
        snapshots_ = std::make_unique<des::io::SnapshotWriter>(run_dir_, ctx->run_name, interval.value_or(0.0));
        if (link_) snapshots_->set_grid_source(link_->gas_snapshot_source());  // CFD-DEM: the gas in the same file
        vtp_ = std::make_unique<des::io::VtpOutput>(des::io::vtp_series_from_deck(deck_, ctx->run_name), run_dir_);
        monitor_ = std::make_unique<des::io::MonitorCsv>(des::io::MonitorCsv::path_for(run_dir_, ctx->run_name),
                                                         des::io::superseded_folder(run_dir_, ctx->run_name));
        monitor_->add_dem_columns();
        monitor_->add_column("outflows");
        // The load imbalance over time, max / mean owned particles per rank (1 on one rank; in
        // every run, so that a restart onto another rank count keeps the column).
        monitor_->add_column("rank_imbalance");
        for (const std::string& column : ctx->monitor_columns) monitor_->add_column(column);
        snapshots_->start(ctx->time, ctx->dt, restarted);
        vtp_->start(ctx->time, ctx->dt, restarted);
        monitor_->start(restarted, ctx->time);
      }
      ctx->monitor_started = true;
    } catch (const std::exception& e) {
      error = e.what();
    }
    if (parallel_ && !parallel_->agree(error.empty())) {
      tfx_fail(ctx, parallel_->failure_text(error).c_str());
      return;
    }
    if (!error.empty()) {
      tfx_fail(ctx, error.c_str());
      return;
    }
    // The outputs at the start of a new run; a continued run has them from before its restart.
    if (!restarted) end_step_outputs(ctx);
  }

  // Several ranks, NFACTOR: the settling substeps with the ghosts kept up to date; every rank
  // agrees on the outcome (as advance() does). False (ctx failed) on every rank alike.
  bool settle_parallel(tfx_context* ctx, double duration) {
    ParallelSettlingHooks hooks(*parallel_, *solver_);
    const bool ok = solver_->advance(ctx->time, duration, ctx->gravity, hooks);
    const bool collective = parallel_->collective_failure();
    if (!collective && parallel_->agree(ok)) return true;
    const std::string mine = collective ? parallel_->failure() : ok ? std::string() : solver_->failure();
    tfx_fail(ctx, ("DEM settling period (NFACTOR): " + parallel_->failure_text(mine)).c_str());
    return false;
  }

  // Several ranks, CFD-DEM (docs/parallel.md "CFD-DEM on N ranks"): the gas grid is replicated;
  // the coupling deposits this rank's owned rows only and sums the deposits over the ranks in
  // rank order (parallel::ReplicatedGrid), so every rank's gas step gets the same inputs.
  void connect_parallel_coupling() {
    replicated_ = std::make_shared<parallel::ReplicatedGrid>(MPI_COMM_WORLD);
    parallel::DemParallel* dem = parallel_.get();
    des::coupling::DepositionScope scope;
    scope.owned_rows = [dem] { return dem->owned(); };
    scope.sum_over_ranks = [grid = replicated_](std::span<double> values) { grid->sum(values); };
    link_->set_deposition_scope(std::move(scope));
  }

  // Several ranks: only the cases the parallel DEM supports (model/run/parallel_support.h lets
  // nothing else reach here), then the decomposition. False (ctx failed) on every rank alike.
  bool start_parallel(tfx_context* ctx, StageServices& services) {
    int initialized = 0, ranks = 1;
    MPI_Initialized(&initialized);
    if (initialized) MPI_Comm_size(MPI_COMM_WORLD, &ranks);
    if (ranks <= 1) return true;
    if (solver_->settings().integrator == des::Integrator::VelocityVerlet) {
      tfx_fail(ctx, "DES_INTG_METHOD = 'VELOCITY_VERLET' is not parallel yet (its drift comes before the ghost "
                    "update); use EULER or ADAMS_BASHFORTH, or run on 1 rank");
      return false;
    }
    try {
      parallel_ = std::make_unique<parallel::DemParallel>(MPI_COMM_WORLD, deck_, input_file_.string(), *solver_);
      // Module columns that partners read (e.g. "charge") travel with every ghost refresh.
      for (const std::string& name : ctx->pending_refresh_columns)
        if (const std::optional<std::size_t> column = solver_->particles().find_column(name))
          parallel_->add_refresh_column(*column);
      ctx->pending_refresh_columns.clear();
      for (const std::string& name : ctx->pending_reverse_columns)
        if (const std::optional<std::size_t> column = solver_->particles().find_column(name))
          parallel_->add_reverse_column(*column);
      ctx->pending_reverse_columns.clear();
      parallel_->start(*solver_);
    } catch (const std::exception& e) {
      tfx_fail(ctx, e.what());
      return false;
    }
    services.log(2, parallel_->describe());
    ctx->particles = &solver_->particles();
    return true;
  }

  // Particles of a new run (read from a file) that overlap: more than kInitialOverlapLimit of
  // the smaller radius stops the run before work (such a contact starts with a force far above
  // the case's own, which throws the pair apart), smaller overlaps are a warning.
  static constexpr double kInitialOverlapLimit = 0.05;
  static bool refuse_initial_overlaps(tfx_context* ctx, StageServices& services, const des::ParticleStore& particles) {
    constexpr std::size_t shown = 5;
    std::size_t count = 0;
    const std::vector<std::string> large =
        des::check_initial_overlaps(particles, kInitialOverlapLimit, shown, &count);
    const auto listing = [](const std::vector<std::string>& pairs, std::size_t total) {
      std::string text;
      for (const std::string& pair : pairs) text += "\n  " + pair;
      if (total > pairs.size()) text += "\n  ... and " + std::to_string(total - pairs.size()) + " more";
      return text;
    };
    if (count > 0) {
      const std::string message =
          "the initial particles overlap: " + std::to_string(count) + " pair(s) by more than " +
          std::to_string(static_cast<int>(100.0 * kInitialOverlapLimit)) +
          "% of the smaller radius (worst first):" + listing(large, count) +
          "\nfix the particle file (particle_input.csv / particle_input.dat: move the particles apart or make "
          "them smaller) or seed the IC regions with GENER_PART_CONFIG = .T.";
      tfx_fail(ctx, message.c_str());
      return false;
    }
    const std::vector<std::string> small = des::check_initial_overlaps(particles, 0.0, 1, &count);
    if (count > 0)
      services.log(1, "the initial particles overlap: " + std::to_string(count) + " pair(s) by less than " +
                          std::to_string(static_cast<int>(100.0 * kInitialOverlapLimit)) +
                          "% of the smaller radius (these contacts start with a force); the largest: " + small[0]);
    return true;
  }

  // The same for the walls: a particle of a new run whose centre is nearer a solid wall than
  // its radius (on the wall, or outside it) starts with a wall contact; beyond
  // kInitialOverlapLimit of the radius that is refused, naming the particle and the wall (else
  // the first step's overlap check would stop it with a misleading "DTSOLID too large").
  static bool refuse_wall_overlaps(tfx_context* ctx, StageServices& services, const des::ParticleStore& particles,
                                   const des::Domain& domain) {
    struct Found {
      double ratio;
      std::int64_t id;
      int wall;
      double centre;
    };
    static const char* const kFaces[7] = {"", "x-", "x+", "y-", "y+", "z-", "z+"};
    const double* x[3] = {particles.real(des::Real::X), particles.real(des::Real::Y), particles.real(des::Real::Z)};
    const double* r = particles.real(des::Real::Radius);
    const std::int64_t* id = particles.integer(des::Int::Id);
    std::vector<Found> found;
    for (const des::Wall& wall : domain.walls) {
      const std::size_t a = static_cast<std::size_t>(wall.axis);
      for (std::size_t i = 0; i < particles.size(); ++i) {
        const double overlap = r[i] - wall.inward * (x[a][i] - wall.position);
        if (overlap > 0.0 && wall.covers(x[0][i], x[1][i], x[2][i]))
          found.push_back({overlap / r[i], id[i], wall.number, x[a][i]});
      }
    }
    std::sort(found.begin(), found.end(), [](const Found& a, const Found& b) {
      return a.ratio != b.ratio ? a.ratio > b.ratio : a.id != b.id ? a.id < b.id : a.wall < b.wall;
    });
    const auto describe = [&](const Found& f) {
      char buffer[200];
      std::snprintf(buffer, sizeof buffer, "particle %lld overlaps wall %d (%s) by %.2f%% of its radius (centre %c = %.4E m)",
                    static_cast<long long>(f.id), f.wall, kFaces[std::clamp(f.wall, 0, 6)], 100.0 * f.ratio,
                    "xyz"[(f.wall - 1) / 2 % 3], f.centre);
      return std::string(buffer);
    };
    const auto large = static_cast<std::size_t>(
        std::count_if(found.begin(), found.end(), [](const Found& f) { return f.ratio > kInitialOverlapLimit; }));
    if (large > 0) {
      constexpr std::size_t shown = 5;
      std::string message = "the initial particles overlap the walls: " + std::to_string(large) +
                            " contact(s) by more than " + std::to_string(static_cast<int>(100.0 * kInitialOverlapLimit)) +
                            "% of the radius (worst first):";
      for (std::size_t k = 0; k < large && k < shown; ++k) message += "\n  " + describe(found[k]);
      if (large > shown) message += "\n  ... and " + std::to_string(large - shown) + " more";
      message += "\nmove them at least one radius inside the walls (particle_input.csv / particle_input.dat) or seed "
                 "the IC regions with GENER_PART_CONFIG = .T.";
      tfx_fail(ctx, message.c_str());
      return false;
    }
    if (!found.empty())
      services.log(1, "the initial particles overlap the walls: " + std::to_string(found.size()) +
                          " contact(s) by less than " + std::to_string(static_cast<int>(100.0 * kInitialOverlapLimit)) +
                          "% of the radius (these contacts start with a force); the largest: " + describe(found[0]));
    return true;
  }

  void advance(tfx_context* ctx) override {
    Hooks hooks(*ctx, *services_, link_.get(), parallel_.get(), solver_.get());
    const bool ok = solver_->advance(ctx->time, ctx->dt, ctx->gravity, hooks);
    if (parallel_) {
      // Every rank agrees before the step ends (a rank whose solver stopped meets the others'
      // per-substep agreement, see DemParallel::agree), and rank 0 logs the failing rank's text.
      const bool collective = parallel_->collective_failure();
      if (collective || !parallel_->agree(ok)) {
        const std::string mine = collective ? parallel_->failure()
                                            : ok ? std::string() : (ctx->failed ? ctx->failure : solver_->failure());
        const std::string text = parallel_->failure_text(mine);
        if (!ctx->failed) tfx_fail(ctx, text.c_str());
        return;
      }
      // Dynamic load balance (DLB_DT), at the end of the fluid step on every rank.
      const std::string load = parallel_->rebalance_if_due(*solver_, ctx->time, ctx->time + ctx->dt);
      if (!load.empty()) services_->log(2, "parallel DEM: " + load);
    } else if (!ok) {
      if (!ctx->failed) tfx_fail(ctx, solver_->failure().c_str());
    }
    std::vector<std::string> warnings = solver_->take_warnings(), notes = solver_->take_notes();
    if (parallel_) {  // collective: every rank's lines are logged by rank 0
      warnings = parallel_->gather_lines(warnings);
      notes = parallel_->gather_lines(notes);
    }
    for (const std::string& warning : warnings) services_->log(1, warning);
    for (const std::string& note : notes) services_->log(2, note);
    ctx->particles = &solver_->particles();
  }

  void end_step(tfx_context* ctx) override { end_step_outputs(ctx); }

 private:
  void end_step_outputs(tfx_context* ctx) {
    std::string error;
    try {
      if (parallel_)
        write_outputs_parallel(ctx->time, ctx->dt, ctx->nstep);
      else
        write_outputs(ctx->time, ctx->dt, ctx->nstep);
    } catch (const std::exception& e) {
      error = e.what();
    }
    if (parallel_ && !parallel_->agree(error.empty())) error = parallel_->failure_text(error);
    if (!error.empty()) tfx_fail(ctx, error.c_str());
  }

  // Collective: the monitor from global sums; snapshots and VTK files from the particles gathered
  // on rank 0 when one is due (rank 0's clocks decide).
  void write_outputs_parallel(double time, double dt, long nstep) {
    const parallel::DemTotals totals = parallel_->totals(*solver_);
    // Rank 0's clocks decide: bit 1 a snapshot (written collectively by every rank), bit 2 a
    // VTK file (written by rank 0 from the particles gathered there, as MFIX does).
    int due = 0;
    std::string temporary;
    if (parallel_->root()) {
      if (snapshots_->clock().due(time, dt)) {
        due |= 1;
        temporary = snapshots_->next_temporary_path().string();
      }
      for (const des::io::VtpSeries& series : vtp_->series())
        if (series.clock().due(time, dt)) due |= 2;
    }
    MPI_Bcast(&due, 1, MPI_INT, 0, MPI_COMM_WORLD);
    if (due & 1) {
      long length = static_cast<long>(temporary.size());
      MPI_Bcast(&length, 1, MPI_LONG, 0, MPI_COMM_WORLD);
      temporary.resize(static_cast<std::size_t>(length));
      MPI_Bcast(temporary.data(), static_cast<int>(length), MPI_CHAR, 0, MPI_COMM_WORLD);
      std::string error;
      des::io::SnapshotRecord record;
      try {
        record = parallel::write_snapshot_collective(MPI_COMM_WORLD, temporary, solver_->particles(), parallel_->owned(),
                                                     time, nstep, snapshot_run_name_, snapshot_grid_);
      } catch (const std::exception& e) {
        error = e.what();
      }
      if (!parallel_->agree(error.empty())) throw std::runtime_error(parallel_->failure_text(error));
      if (parallel_->root()) snapshots_->commit_written(std::move(record), time, dt);
    }
    if (due & 2) parallel_->gather(solver_->particles(), gathered_);
    if (!parallel_->root()) return;
    if (due & 2) vtp_->maybe_write(gathered_, time, dt);
    monitor_->set("particles", totals.particles);
    monitor_->set("kinetic_energy", totals.kinetic_energy);
    monitor_->set("max_overlap_over_diameter", 0.5 * totals.max_overlap_ratio);
    monitor_->set("contacts", totals.contacts);
    monitor_->set("escapes", totals.escapes);
    monitor_->set("outflows", totals.outflows);
    monitor_->set("rank_imbalance",
                  totals.particles > 0.0 ? totals.particles_max * parallel_->ranks() / totals.particles : 1.0);
    // The modules publish global sums and maxima (tfx_allreduce_*): rank 0's values.
    if (ctx_)
      for (const auto& [column, value] : ctx_->monitor_values) monitor_->set(column, value);
    monitor_->write_row(time);
  }


  // Snapshots and VTK files when their intervals say so; a monitor row every step.
  void write_outputs(double time, double dt, long nstep) {
    const des::ParticleStore& particles = solver_->particles();
    snapshots_->maybe_write(particles, time, dt, nstep);
    vtp_->maybe_write(particles, time, dt);
    const des::DemStats& stats = solver_->stats();
    monitor_->set("particles", static_cast<double>(particles.size()));
    monitor_->set("kinetic_energy", solver_->kinetic_energy());
    monitor_->set("max_overlap_over_diameter", 0.5 * stats.max_overlap_ratio);
    monitor_->set("contacts", static_cast<double>(stats.contacts));
    monitor_->set("escapes", static_cast<double>(stats.escapes));
    monitor_->set("outflows", static_cast<double>(stats.outflows));
    monitor_->set("rank_imbalance", 1.0);
    if (ctx_)
      for (const auto& [column, value] : ctx_->monitor_values) monitor_->set(column, value);
    monitor_->write_row(time);
  }

  // No hooks at all: the NFACTOR settling substeps.
  class SettlingHooks final : public des::DesHooks {
   public:
    bool call(des::DesCallPoint, double, double) override { return true; }
    bool wants_contact_events() const override { return false; }
    bool contact_events(std::span<const tfx_contact_event>) override { return true; }
    bool acts_at(des::DesCallPoint) const override { return false; }
  };

  // Several ranks: the NFACTOR settling substeps still refresh the ghosts (or rebuild) after
  // each substep; nothing else acts.
  class ParallelSettlingHooks final : public des::DesHooks {
   public:
    ParallelSettlingHooks(parallel::DemParallel& parallel, des::DemSolver& solver)
        : parallel_(parallel), solver_(solver) {}
    bool call(des::DesCallPoint point, double, double) override {
      return point != des::DesCallPoint::Usr2 || parallel_.after_substep(solver_);
    }
    bool wants_contact_events() const override { return false; }
    bool contact_events(std::span<const tfx_contact_event>) override { return true; }
    bool acts_at(des::DesCallPoint point) const override { return point == des::DesCallPoint::Usr2; }
    void start_pair_force_exchange(bool failed) override { parallel_.start_pair_force_exchange(solver_, failed); }
    void progress_pair_force_exchange() override { parallel_.progress_pair_force_exchange(); }
    bool finish_pair_force_exchange() override { return parallel_.finish_pair_force_exchange(solver_); }

   private:
    parallel::DemParallel& parallel_;
    des::DemSolver& solver_;
  };

  // The modules' usrN_des hooks and contact events, with ctx updated for them.
  class Hooks final : public des::DesHooks {
   public:
    Hooks(tfx_context& ctx, StageServices& services, CfdDemLink* link, parallel::DemParallel* parallel,
          des::DemSolver* solver)
        : ctx_(ctx), services_(services), link_(link), parallel_(parallel), solver_(solver) {}
    bool call(des::DesCallPoint point, double des_time, double dtsolid) override {
      ctx_.des_time = des_time;
      ctx_.dtsolid = dtsolid;
      // The gas forces (CFD-DEM) at MFIX's points, before the modules' hooks.
      switch (point) {
        case des::DesCallPoint::Usr0: {
          if (link_) link_->begin_fluid_step();
          const bool ok = services_.call_hooks(&usr::Module::usr0_des);
          // Parallel: every rank knows before the substeps (the reverse message of a substep is
          // non-blocking and would not meet a failed rank's agreement).
          return parallel_ ? parallel_->agree_before_substeps(ok) && ok : ok;
        }
        case des::DesCallPoint::Usr1:
          if (link_ && !gas_forces_added_) link_->add_particle_forces();
          gas_forces_added_ = false;
          return services_.call_hooks(&usr::Module::usr1_des);
        case des::DesCallPoint::Usr2:
          if (link_ && !parallel_) link_->end_substep();
          if (!services_.call_hooks(&usr::Module::usr2_des)) return false;
          if (!parallel_) return true;
          // Parallel: the ghosts' update (or the global rebuild) after every substep. CFD-DEM
          // re-bins after it: its deposit sum is collective, and a rank whose substep failed
          // meets the others in after_substep's message (DemParallel::agree), never in the sum.
          if (!parallel_->after_substep(*solver_)) return false;
          if (link_) link_->end_substep();
          return true;
        case des::DesCallPoint::Usr3: return services_.call_hooks(&usr::Module::usr3_des);
      }
      return true;
    }
    bool wants_contact_events() const override { return services_.wants_contact_events(); }
    bool acts_at(des::DesCallPoint point) const override {
      return link_ != nullptr || services_.has_modules() || (parallel_ && point == des::DesCallPoint::Usr2);
    }
    // The parallel DEM's usr2_des work (ghost refresh, global rebuild) reads no forces.
    bool reads_forces_after_substep() const override { return link_ != nullptr || services_.has_modules(); }
    // Parallel: the global rebuilds follow the list's own skin/2 rule (DemParallel::after_substep).
    bool rebuilds_neighbors() const override { return parallel_ != nullptr; }
    // Parallel: the ghosts' reactions (and the modules' reverse columns) to their owners.
    void start_pair_force_exchange(bool failed) override {
      if (parallel_) parallel_->start_pair_force_exchange(*solver_, failed);
    }
    void progress_pair_force_exchange() override {
      if (parallel_) parallel_->progress_pair_force_exchange();
    }
    bool finish_pair_force_exchange() override { return !parallel_ || parallel_->finish_pair_force_exchange(*solver_); }
    // CFD-DEM on N ranks: the gas forces (owned rows only, GasParticleCoupling) while the
    // reactions travel, instead of at usr1_des just after them.
    void while_pair_forces_travel() override {
      if (!link_) return;
      link_->add_particle_forces();
      gas_forces_added_ = true;
    }
    bool contact_events(std::span<const tfx_contact_event> events) override {
      return services_.deliver_contact_events(events.data(), events.size());
    }

   private:
    tfx_context& ctx_;
    StageServices& services_;
    CfdDemLink* link_;
    bool gas_forces_added_ = false;  // this substep's, by while_pair_forces_travel
    parallel::DemParallel* parallel_;
    des::DemSolver* solver_;
  };

  std::shared_ptr<CfdDemLink> link_;
  const input::Deck& deck_;
  std::filesystem::path input_file_;
  std::filesystem::path run_dir_;
  des::ParticleStore restored_;
  ContactHistorySection history_;
  des::WallCharges wall_charges_;
  des::io::ParticleRestartSection read_section_;
  std::unique_ptr<des::io::ParticleRestartSection> write_section_;  // 1 rank
  std::unique_ptr<ParallelParticleSection> parallel_write_section_;  // N ranks
  std::unique_ptr<des::DemSolver> solver_;
  std::unique_ptr<des::io::SnapshotWriter> snapshots_;
  std::string snapshot_run_name_;             // for the collective snapshots (every rank)
  des::io::GridSource snapshot_grid_;    // CFD-DEM: the gas fields of the snapshots (every rank)
  std::unique_ptr<des::io::VtpOutput> vtp_;
  std::unique_ptr<des::io::MonitorCsv> monitor_;
  std::unique_ptr<des::PairLists> pair_lists_;
  // Several ranks (else null): the decomposition, and rank 0's gathered particles for the VTK files.
  std::unique_ptr<parallel::DemParallel> parallel_;
  std::shared_ptr<parallel::ReplicatedGrid> replicated_;  // CFD-DEM on several ranks: the deposit sums
  des::ParticleStore gathered_;
  tfx_context* ctx_ = nullptr;
  StageServices* services_ = nullptr;
};

}  // namespace

std::unique_ptr<StepStage> make_dem_step(const input::Deck& deck, const std::filesystem::path& input_file,
                                         const std::filesystem::path& run_dir, std::shared_ptr<CfdDemLink> link) {
  if (!des::dem_requested(deck)) return nullptr;
  return std::make_unique<DemStep>(deck, input_file, run_dir, std::move(link));
}

}  // namespace tribofix::run
