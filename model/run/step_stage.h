// A solver part advanced once per fluid time step (the gas solver, the DEM substep loop).
// The run loop drives stages in MFIX's order (design.md §2): usr1, then the outer iterations of
// every iterating stage (usr2 before each), then the non-iterating stages, then TIME += DT.
#pragma once

#include <cstddef>
#include <vector>

#include "model/run/restart_file.h"
#include "usr/tribofix_module.h"
#include "usr/tribofix_usr.h"

namespace tribofix::run {

enum class IterationResult { Converged, NotConverged, Diverged };

// What the run loop offers a stage: the selected modules' hooks.
class StageServices {
 public:
  virtual ~StageServices() = default;
  // Calls one hook of every selected module; false when one failed (the run stops).
  virtual bool call_hooks(void (usr::Module::*hook)(tfx_context*)) = 0;
  virtual bool wants_contact_events() const = 0;
  // False when no module is selected (every hook call does nothing): lets the DEM fuse its steps.
  virtual bool has_modules() const { return true; }
  virtual bool deliver_contact_events(const tfx_contact_event* events, std::size_t count) = 0;
  virtual void log(int level, const std::string& message) = 0;
};

class StepStage {
 public:
  virtual ~StepStage() = default;
  virtual const char* name() const = 0;
  // Once, after the restart (if any) is read and before usr0. A failure is reported with
  // tfx_fail(ctx, ...).
  virtual void initialize(tfx_context*, StageServices&, bool /*restarted*/) {}
  // The stage's parts of the restart file; prepare_restart() runs just before each write.
  virtual std::vector<RestartSection*> restart_sections() { return {}; }
  virtual void prepare_restart() {}
  // Stages with outer iterations (SIMPLE) return true; iterate() is then called up to the
  // iteration limit, with usr2 before each call.
  virtual bool iterates() const { return false; }
  virtual IterationResult iterate(tfx_context*) { return IterationResult::Converged; }
  // One step of a non-iterating stage (the DEM loop over substeps).
  virtual void advance(tfx_context*) {}
  // After TIME += DT: outputs of the step (ctx->time is the new time).
  virtual void end_step(tfx_context*) {}
};

}  // namespace tribofix::run
