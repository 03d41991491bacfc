// summary.json of a run: how it ended, the steady-state values over the window after the transient, and
// the solver's work. Written atomically at the end of every invocation.
#pragma once
#include <string>
#include <utility>
#include <vector>
#include <string>

#include "engine/analysis/analyzer.h"
#include "engine/analysis/flow_watch.h"
#include "engine/analysis/steady_state.h"
#include "engine/config/scene.h"
#include "engine/run/run_status.h"

namespace thicket {

struct SolverWork {
  long pairListBuilds = 0, symbolicAnalyses = 0, listsBuiltAhead = 0;
  long factorisations = 0, iterativeSolves = 0, iterations = 0, fallbacks = 0;  // this invocation's share
  double factorNonzeros = 0, knFinal = 0;
};

struct RunSummary {
  RunStatus status = RunStatus::kCompleted;
  std::string reason;
  long checkpointStep = -1;  // a failed run: the step its checkpoint was taken at (-1: none written)
  double checkpointStrain = 0;
  double strain = 0;  // run since its start
  long steps = 0;
  double wallSeconds = 0;
  double strain0 = 0, eps = 0;  // where the run's strain starts; the strain tolerance of the schedules
  ChiWeights weights;
  FlowWatch watch;  // the negative-rate count and time, the samples of the run's start
  SolverWork work;
  std::vector<std::pair<std::string, long>> stepLimits;  // what set this invocation's steps, and how often
};

void writeRunSummary(const std::string& path, const Scene& s, const History& h, const RunSummary& r);

}  // namespace thicket
