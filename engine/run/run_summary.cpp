#include "engine/run/run_summary.h"

#include <sys/resource.h>

#include "engine/config/config.h"
#include "engine/files/json.h"
#include "engine/run/summary_fields.h"

namespace thicket {

void writeRunSummary(const std::string& path, const Scene& s, const History& h, const RunSummary& r) {
  const double transientEnd = r.strain0 + s.transient;
  const SteadyValue eta = steadyViscosity(h, transientEnd, s.control == Control::kStress, s.stress);
  JsonObject j;
  j.string("status", statusName(r.status)).string("reason", r.reason);
  if (r.checkpointStep >= 0) j.integer("checkpoint_step", r.checkpointStep).number("checkpoint_strain", r.checkpointStrain);
  j.number("strain", r.strain).integer("steps", r.steps).number("wall_seconds", r.wallSeconds);
  putViscosity(j, eta);
  if (s.control == Control::kStress) {
    const FlowWatch& w = r.watch;
    const double elapsed = w.time.size() > 1 ? w.time.back() - w.time.front() : 0;
    j.integer("negative_rate_evaluations", w.negativeEvaluations)
        .number("negative_rate_time_fraction", elapsed > 0 ? w.negativeTime / elapsed : 0.0);
  }
  putCensusAverages(j, h, transientEnd);
  putSMaxMedian(j, h.rigidityStrain, h.sMaxFraction, transientEnd, r.eps);
  j.number("alpha", r.weights.alpha).number("beta", r.weights.beta).string("z_average", choiceText(s, "analysis.z_average"));
  const SolverWork& w = r.work;
  j.integer("rattler_contacts", s.rattler_contacts).number("kn_final", w.knFinal);
  j.integer("pair_list_builds", w.pairListBuilds).integer("symbolic_analyses", w.symbolicAnalyses);
  rusage use{};
  getrusage(RUSAGE_SELF, &use);
  j.number("factor_nonzeros", w.factorNonzeros).number("peak_rss_mb", use.ru_maxrss / 1024.0);
  j.integer("factorisations", w.factorisations).integer("pcg_solves", w.iterativeSolves);
  j.integer("pair_lists_built_ahead", w.listsBuiltAhead);
  j.integer("pcg_fallbacks", w.fallbacks);
  j.number("pcg_iterations_mean", w.iterativeSolves ? static_cast<double>(w.iterations) / w.iterativeSolves : 0.0);
  JsonObject limits;
  for (const auto& [name, count] : r.stepLimits) limits.integer(name, count);
  j.object("step_limits", limits);
  j.writeAtomically(path);
}

}  // namespace thicket
