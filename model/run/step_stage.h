// A solver part advanced once per fluid time step (the gas solver, the DEM substep loop).
// The run loop drives stages in MFIX's order (design.md §2): usr1, then the outer iterations of
// every iterating stage (usr2 before each), then the non-iterating stages, then TIME += DT.
#pragma once

#include "usr/tribofix_usr.h"

namespace tribofix::run {

enum class IterationResult { Converged, NotConverged, Diverged };

class StepStage {
 public:
  virtual ~StepStage() = default;
  virtual const char* name() const = 0;
  // Stages with outer iterations (SIMPLE) return true; iterate() is then called up to the
  // iteration limit, with usr2 before each call.
  virtual bool iterates() const { return false; }
  virtual IterationResult iterate(tfx_context*) { return IterationResult::Converged; }
  // One step of a non-iterating stage (the DEM loop over substeps).
  virtual void advance(tfx_context*) {}
};

}  // namespace tribofix::run
