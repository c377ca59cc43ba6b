#include "model/run/run_loop.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <limits>
#include <string>
#include <system_error>

#include "des/io/atomic_file.h"
#include "model/run/collective_restart.h"
#include "model/run/module_state.h"
#include "model/run/module_table.h"
#include "model/run/parallel_support.h"
#include "model/run/restart_file.h"
#include "model/run/run_validation.h"
#include "model/run/usr_context.h"

namespace tribofix::run {
namespace {

volatile std::sig_atomic_t g_signal = 0;

// Every SIGINT/SIGTERM only asks for the clean stop, a repeated one too: a Ctrl-C on `tribofix
// batch` reaches its runs twice (from the terminal and forwarded), and must still end them with a
// restart. SIGKILL ends a run at once and loses nothing either (docs/robustness.md §3).
extern "C" void remember_signal(int signal_number) { g_signal = signal_number; }

// SIGINT/SIGTERM end the run cleanly after the current step (restart written, exit 0).
class SignalGuard {
 public:
  SignalGuard() {
    g_signal = 0;
    previous_int_ = std::signal(SIGINT, remember_signal);
    previous_term_ = std::signal(SIGTERM, remember_signal);
  }
  ~SignalGuard() {
    std::signal(SIGINT, previous_int_);
    std::signal(SIGTERM, previous_term_);
  }
  SignalGuard(const SignalGuard&) = delete;
  SignalGuard& operator=(const SignalGuard&) = delete;

 private:
  void (*previous_int_)(int) = SIG_DFL;
  void (*previous_term_)(int) = SIG_DFL;
};

std::string clock_text(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "--:--:--";
  const long s = std::lround(seconds);
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%02ld:%02ld:%02ld", s / 3600, (s / 60) % 60, s % 60);
  return buffer;
}

std::string sci(double value, int digits = 4) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.*E", digits, value);
  return buffer;
}

// Files in a folder (0 when it does not exist).
std::size_t count_entries(const std::filesystem::path& folder) {
  std::size_t n = 0;
  std::error_code ec;
  for (auto it = std::filesystem::directory_iterator(folder, ec); !ec && it != std::filesystem::directory_iterator();
       it.increment(ec))
    ++n;
  return n;
}

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

}  // namespace

double initial_dt(const input::Deck& deck) {
  if (deck.defined("DT")) return deck.real("DT");
  return 0.0;  // pure granular runs without DT: the DEM stage sets DT = DTSOLID (MFIX)
}

std::vector<std::filesystem::path> previous_outputs(const std::filesystem::path& run_dir,
                                                    const std::string& run_name) {
  std::vector<std::filesystem::path> found;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(run_dir, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.size() > run_name.size() && name.compare(0, run_name.size(), run_name) == 0 &&
        (name[run_name.size()] == '.' || name[run_name.size()] == '_'))
      found.push_back(entry.path());
  }
  std::sort(found.begin(), found.end());
  return found;
}

int run_simulation(const input::Deck& deck, const RunOptions& options,
                   std::vector<std::unique_ptr<StepStage>> stages,
                   std::vector<std::unique_ptr<usr::Module>> extra_modules) {
  const Clock::time_point wall_start = Clock::now();
  const std::string run_name = deck.string("RUN_NAME");
  const bool restart = deck.string("RUN_TYPE") == "RESTART_1";
  const std::filesystem::path restart_file = restart_path(options.run_dir, run_name);
  RunLog log(options.console_level);
  std::string fault_error;
  if (!des::io::configure_fault_injection(fault_error)) {
    log.write(LogLevel::Error, fault_error);
    return 1;
  }
  // Several ranks: rank 0 writes the log and decides what the file system says (the others would
  // see rank 0's new files); every decision that ends the run is taken on all ranks alike.
  const WorldRanks world = world_ranks();
  const bool root = world.rank == 0;
  if (!root) log.quiet();
  if (world.size > 1) {
    const std::vector<std::string> blockers = parallel_blockers(deck);
    if (!blockers.empty()) {
      std::string text;
      for (const std::string& b : blockers) text += "\n  " + b;
      log.write(LogLevel::Error, "this case cannot run on " + std::to_string(world.size) +
                                     " MPI ranks:" + text + "\nrun it on 1 rank (docs/parallel.md lists what is parallel)");
      return 1;
    }
  }

  if (!restart) {
    const std::vector<std::filesystem::path> previous =
        root ? previous_outputs(options.run_dir, run_name) : std::vector<std::filesystem::path>{};
    if (value_of_rank0(previous.empty() ? 0 : 1) != 0) {
      std::string list;
      for (std::size_t i = 0; i < previous.size() && i < 5; ++i) list += " " + previous[i].filename().string();
      if (previous.size() > 5) list += " ... (" + std::to_string(previous.size()) + " files)";
      log.write(LogLevel::Error, "RUN_TYPE = 'NEW' but " + options.run_dir.string() +
                                     " holds outputs of a previous run named " + run_name + ":" + list +
                                     ". Nothing was overwritten: delete them, choose another RUN_NAME, or "
                                     "continue with RUN_TYPE = 'RESTART_1'.");
      return 1;
    }
  }
  ModuleStateSection module_state;
  std::vector<RestartSection*> sections{&module_state};
  for (const auto& stage : stages)
    for (RestartSection* section : stage->restart_sections()) sections.push_back(section);
  RunState state{deck.real("TIME"), initial_dt(deck), 0};
  if (restart) {
    // A run killed while writing an output leaves <file>.tmp.<pid> (RUN_NAME_RES.h5.tmp.<pid>, an
    // index, a snapshot); the file itself is the previous, complete one (written by rename only).
    // Writers in other folders (VTU_DIR) remove their own.
    if (root) {  // the files are rank 0's
      des::io::remove_stale_temporaries(options.run_dir, run_name + "_");
      des::io::remove_stale_temporaries(options.run_dir, run_name + ".");
    }
    try {
      state = read_restart(restart_file, sections);
    } catch (const RestartError& e) {
      log.write(LogLevel::Error, std::string("RUN_TYPE = 'RESTART_1' needs the restart file of the previous run: ") +
                                     e.what());
      return 1;
    }
  }

  int log_opened = 1;
  try {
    if (root) log.open_file(options.run_dir / (run_name + ".LOG"), restart);
  } catch (const std::exception& e) {
    log.write(LogLevel::Error, e.what());
    log_opened = 0;
  }
  if (value_of_rank0(log_opened) == 0) return 1;
  log.write(LogLevel::Status, std::string("TriboFIX ") + TRIBOFIX_VERSION + "  run " + run_name + "  " +
                                  (restart ? "RESTART_1 from t = " + sci(state.time) + " s, step " +
                                                 std::to_string(state.nstep)
                                           : std::string("NEW")) +
                                  "  input " + options.input_file.string());
  if (deck.defined("DESCRIPTION")) log.write(LogLevel::Status, "  " + deck.string("DESCRIPTION"));

  tfx_context ctx;
  ctx.deck = &deck;
  ctx.log = &log;
  ctx.time = state.time;
  ctx.dt = state.dt;
  ctx.tstop = deck.real("TSTOP");
  ctx.nstep = state.nstep;
  ctx.gravity = gravity_vector(deck);
  ctx.run_name = run_name;
  ctx.run_dir = std::filesystem::absolute(options.run_dir).string();
  const std::filesystem::path case_dir = std::filesystem::absolute(options.input_file).parent_path();
  ctx.case_dir = case_dir.string();
  ctx.restarted = restart;
  for (const auto& stage : stages)
    if (std::string_view(stage->name()) == "DEM") ctx.dem_enabled = true;

  const auto failed = [&](const std::string& where) {
    if (!ctx.failed) return false;
    // The failure may quote a compiler's output over several lines: the note goes on its own.
    log.write(LogLevel::Error, where + ": " + ctx.failure);
    log.write(LogLevel::Error, "the run stopped; the last restart file, if any, is kept");
    return true;
  };

  if (world.size > 1) {
    // The electrostatics modules work on owned + ghost rows (docs/parallel.md "Electrostatics on
    // N ranks"); case plugins still see one rank's store as if it were the whole run.
    std::string selected;
    for (const usr::ModuleEntry& entry : builtin_modules())
      if (entry.selected(&ctx) && !parallel_module(entry.name))
        selected += std::string(selected.empty() ? "" : ", ") + entry.name;
    if (!selected.empty() || !extra_modules.empty()) {
      log.write(LogLevel::Error, "this case cannot run on " + std::to_string(world.size) + " MPI ranks: the module(s) " +
                                     (selected.empty() ? std::string("given by the caller") : selected) +
                                     " (case plugins) are not parallel yet; run it on 1 rank (docs/parallel.md lists "
                                     "what is parallel)");
      return 1;
    }
  }
  std::vector<std::unique_ptr<usr::Module>> modules;
  for (const usr::ModuleEntry& entry : builtin_modules()) {
    if (!entry.selected(&ctx)) continue;
    std::unique_ptr<usr::Module> module = entry.create(&ctx);
    if (failed(std::string("module ") + entry.name) || !module) {
      if (!ctx.failed) log.write(LogLevel::Error, std::string("module ") + entry.name + " could not be created");
      return 1;
    }
    log.write(LogLevel::Info, std::string("module ") + entry.name + ": " + entry.doc);
    if (restart && (!module->restore(&ctx, module_state.saved(entry.name)) || failed(std::string("module ") + entry.name))) {
      if (!ctx.failed) log.write(LogLevel::Error, std::string("module ") + entry.name + " could not restore its state");
      return 1;
    }
    module_state.add(entry.name, module.get());
    modules.push_back(std::move(module));
  }
  for (auto& module : extra_modules) modules.push_back(std::move(module));
  const auto call = [&](void (usr::Module::*hook)(tfx_context*), const char* hook_name) {
    for (const auto& module : modules) {
      (module.get()->*hook)(&ctx);
      if (failed(hook_name)) return false;
    }
    return true;
  };

  // The services stages use to reach the modules.
  class Services final : public StageServices {
   public:
    Services(std::vector<std::unique_ptr<usr::Module>>& modules, tfx_context& ctx, RunLog& log)
        : modules_(modules), ctx_(ctx), log_(log) {
      for (const auto& m : modules_) wants_events_ = wants_events_ || m->wants_contact_events();
    }
    bool call_hooks(void (usr::Module::*hook)(tfx_context*)) override {
      for (const auto& module : modules_) {
        (module.get()->*hook)(&ctx_);
        if (ctx_.failed) return false;
      }
      return true;
    }
    bool wants_contact_events() const override { return wants_events_; }
    bool has_modules() const override { return !modules_.empty(); }
    bool deliver_contact_events(const tfx_contact_event* events, std::size_t count) override {
      for (const auto& module : modules_) {
        if (!module->wants_contact_events()) continue;
        module->contact_events(&ctx_, events, count);
        if (ctx_.failed) return false;
      }
      return true;
    }
    void log(int level, const std::string& message) override {
      log_.write(static_cast<LogLevel>(std::clamp(level, 0, 3)), message);
    }

   private:
    std::vector<std::unique_ptr<usr::Module>>& modules_;
    tfx_context& ctx_;
    RunLog& log_;
    bool wants_events_ = false;
  };
  Services services(modules, ctx, log);
  const std::filesystem::path superseded = des::io::superseded_folder(options.run_dir, run_name);
  const std::size_t superseded_before = count_entries(superseded);
  for (const auto& stage : stages) {
    stage->initialize(&ctx, services, restart);
    if (failed(std::string("initialising ") + stage->name())) return 1;
  }
  if (const std::size_t moved = count_entries(superseded) - superseded_before; restart && moved > 0)
    log.write(LogLevel::Warning, std::to_string(moved) + " output file(s) written after t = " + sci(state.time) +
                                     " s by the run that stopped are kept in " + superseded.filename().string() +
                                     "/ (this run writes those times again)");
  const SignalGuard signals;
  const std::optional<double> res_dt = deck.real_if_defined("RES_DT");
  double next_restart = res_dt ? state.time + *res_dt : std::numeric_limits<double>::infinity();
  const long nlog = deck.integer("NLOG");
  const bool full_log = deck.logical("FULL_LOG");
  const double progress_interval = deck.real("PROGRESS_INTERVAL");
  const long max_steps = deck.defined("MAX_STEPS") ? deck.integer("MAX_STEPS") : -1;  // -1: no limit
  const bool check_wallclock = deck.logical("CHK_BATCHQ_END");
  const double wallclock_budget = deck.real("BATCH_WALLCLOCK") - deck.real("TERM_BUFFER");
  const std::filesystem::path stop_file = options.run_dir / kStopFileName;

  const auto save_restart = [&] {
    // prepare_restart is collective in a parallel run. One rank: the serial writer. Several: every
    // rank writes its particles into the file collectively (collective_restart.h), rank 0 the rest.
    int written = 1;
    try {
      std::vector<const RestartSection*> parts{&module_state};
      for (const auto& stage : stages) {
        stage->prepare_restart();
        for (const RestartSection* section : stage->restart_sections()) parts.push_back(section);
      }
      if (world.size > 1) {
        write_restart_collective(MPI_COMM_WORLD, restart_file, RunState{ctx.time, ctx.dt, ctx.nstep}, run_name, parts);
        log.write(LogLevel::Info, "restart written collectively by " + std::to_string(world.size) + " ranks at t = " +
                                      sci(ctx.time) + " s: " + restart_file.filename().string());
      } else if (root) {
        write_restart(restart_file, RunState{ctx.time, ctx.dt, ctx.nstep}, run_name, parts);
        log.write(LogLevel::Info, "restart written at t = " + sci(ctx.time) + " s: " + restart_file.filename().string());
      }
    } catch (const RestartError& e) {
      log.write(LogLevel::Error, e.what());
      written = 0;
    }
    return value_of_rank0(written) != 0;
  };

  try {
    if (!call(&usr::Module::usr0, "usr0")) return 1;

    const double start_time = ctx.time;
    double last_restart_time = -1.0;  // the final restart is not written twice at the same time
    const Clock::time_point loop_start = Clock::now();
    Clock::time_point last_progress = loop_start;
    long steps_this_run = 0;
    std::string stop_reason = "reached TSTOP";
    while (ctx.time + 0.1 * ctx.dt < ctx.tstop) {
      // The last step lands on TSTOP rather than overshooting it; an overshoot of round-off size
      // is not corrected, so that a run stopped at T and continued takes the same steps as one
      // that ran through T (bit-identical restarts).
      const double dt_nominal = ctx.dt;
      if (ctx.time + ctx.dt > ctx.tstop + 1e-9 * ctx.dt) ctx.dt = ctx.tstop - ctx.time;

      const double dt_step = ctx.dt;  // an iterating stage may lower it (the gas redoes a step with DT * DT_FAC)

      if (!call(&usr::Module::usr1, "usr1")) return 1;
      for (const auto& stage : stages) {
        if (!stage->iterates()) continue;
        IterationResult result = IterationResult::NotConverged;
        // max_outer_iterations <= 0: the stage bounds its own iterations (the gas: MAX_NIT per try).
        for (int it = 1; (options.max_outer_iterations <= 0 || it <= options.max_outer_iterations) &&
                         result == IterationResult::NotConverged;
             ++it) {
          ctx.outer_iteration = it;
          if (!call(&usr::Module::usr2, "usr2")) return 1;
          result = stage->iterate(&ctx);
        }
        ctx.outer_iteration = 0;
        if (result != IterationResult::Converged) {
          log.write(LogLevel::Error, std::string(stage->name()) + " did not converge at t = " + sci(ctx.time) +
                                         " s (" + (result == IterationResult::Diverged ? "diverged" : "iteration limit") +
                                         "); the last restart file is kept");
          return 1;
        }
      }
      for (const auto& stage : stages)
        if (!stage->iterates()) stage->advance(&ctx);
      if (failed("step")) return 1;

      ctx.time += ctx.dt;
      // A DT lowered by a stage is the next step's DT; stages may raise it again in end_step.
      ctx.dt = ctx.dt != dt_step ? ctx.dt : dt_nominal;
      ++ctx.nstep;
      ++steps_this_run;
      for (const auto& stage : stages) stage->end_step(&ctx);
      if (failed("output")) return 1;

      if (ctx.nstep % nlog == 0)
        log.write(full_log ? LogLevel::Status : LogLevel::Info,
                  "t = " + sci(ctx.time) + " s  dt = " + sci(ctx.dt, 3) + " s  nstep = " + std::to_string(ctx.nstep));
      if (seconds_since(last_progress) >= progress_interval) {
        last_progress = Clock::now();
        const double elapsed = seconds_since(loop_start);
        const double rate = (ctx.time - start_time) / elapsed;  // simulated s per wall s
        log.progress("t = " + sci(ctx.time) + " s  dt = " + sci(ctx.dt, 3) + " s  " +
                     sci(static_cast<double>(steps_this_run) / elapsed, 3) + " steps/s  elapsed " +
                     clock_text(seconds_since(wall_start)) + "  ETA " + clock_text((ctx.tstop - ctx.time) / rate));
      }
      if (ctx.time >= next_restart * (1.0 - 1e-12)) {
        if (!save_restart()) return 1;
        last_restart_time = ctx.time;
        while (next_restart <= ctx.time * (1.0 + 1e-12)) next_restart += *res_dt;
      }

      // Rank 0's answer counts on every rank (signals, the stop file and the clock differ).
      int stop = 0;
      if (g_signal != 0) {
        stop = 1;
      } else {
        std::error_code ec;
        if (root && std::filesystem::exists(stop_file, ec)) {
          std::filesystem::remove(stop_file, ec);
          stop = 2;
        } else if (ctx.stop_requested) {
          stop = 3;
        } else if (max_steps >= 0 && steps_this_run >= max_steps) {
          stop = 4;
        } else if (check_wallclock && seconds_since(wall_start) >= wallclock_budget) {
          stop = 5;
        }
      }
      stop = value_of_rank0(stop);
      if (stop == 1) {
        stop_reason = std::string("signal ") + (g_signal == SIGINT ? "SIGINT" : "SIGTERM") + " received";
        break;
      }
      if (stop == 2) {
        stop_reason = std::string(kStopFileName) + " found (and removed)";
        break;
      }
      if (stop == 3) {
        stop_reason = "stop requested by a hook: " + ctx.stop_reason;
        break;
      }
      if (stop == 4) {
        stop_reason = "MAX_STEPS = " + std::to_string(max_steps) + " steps done";
        break;
      }
      if (stop == 5) {
        stop_reason = "wall-clock limit BATCH_WALLCLOCK - TERM_BUFFER reached";
        break;
      }
    }

    if (!call(&usr::Module::usr3, "usr3")) return 1;
    if (last_restart_time != ctx.time && !save_restart()) return 1;
    log.write(LogLevel::Status, "run " + run_name + " ended at t = " + sci(ctx.time) + " s after " +
                                    std::to_string(ctx.nstep) + " steps: " + stop_reason + "; wall time " +
                                    clock_text(seconds_since(wall_start)));
  } catch (const std::exception& e) {
    log.write(LogLevel::Error, std::string("the run stopped: ") + e.what() + " (the last restart file is kept)");
    return 1;
  }
  return 0;
}

}  // namespace tribofix::run
