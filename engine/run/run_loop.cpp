#include "engine/run/run_loop.h"
#include "engine/run/loop_state.h"

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "engine/config/config.h"
#include "engine/physics/dynamics.h"
#include "engine/io/h5_writer.h"
#include "engine/files/atomic_file.h"
#include "engine/files/json.h"
#include "engine/linalg/openmp_inline.h"
#include "engine/core/errors.h"
#include "engine/analysis/pebble_game.h"
#include "engine/run/checkpoints.h"
#include "engine/run/records.h"
#include "engine/run/run_outputs.h"
#include "engine/run/run_summary.h"
#include "engine/run/signal_guard.h"
#include "engine/run/step_control.h"
#include "engine/run/schedule.h"
#include "engine/packing/spatial_order.h"
#include "engine/analysis/steady_state.h"
#include "engine/physics/stiffness.h"

namespace thicket {
namespace {

std::string engineNotes(const Scene& s, const Model& m, int D, const RunOptions& o) {
  char b[1792];
  std::snprintf(b, sizeof b,
                "\n# --- chosen by the engine (comments; not keys) ---\n"
                "# unknowns per particle: %d\n# threads: %d (TBB kernels), %d (--solver-threads); CHOLMOD OpenMP limit %s, BLAS %s\n"
                "# CHOLMOD's OpenMP regions: %s\n"
                "# solver: %s\n"
                "# stiffness used: kn = %.10g F0/a (kn_scaling = \"%s\")\n"
                "# friction machinery: %s\n"
                "# out-of-plane unknowns: %s\n",
                D, o.threads, o.solverThreads, std::getenv("OMP_THREAD_LIMIT") ? std::getenv("OMP_THREAD_LIMIT") : "unset",
                std::getenv("OPENBLAS_NUM_THREADS") ? std::getenv("OPENBLAS_NUM_THREADS") : "unset", openmpRegionsPath().c_str(),
                s.solver_linear != LinearSolve::kCg ? "CHOLMOD Cholesky (solver.method, solver.ordering), symbolic analysis reused while the pair list lasts"
                : s.cg_preconditioner == Preconditioner::kDilu
                    ? "conjugate gradients preconditioned by block DILU, Eisenstat's trick (solver.linear, solver.preconditioner), Cholesky when a solve misses solver.cg_tolerance"
                    : "block-Jacobi conjugate gradients (solver.linear, solver.preconditioner), Cholesky when a solve misses solver.cg_tolerance",
                m.kn,
                choiceText(s, "contact.kn_scaling").c_str(),
                !m.friction ? "off (mu = 0: no tangential springs, all contacts state 1)"
                : m.frictionLaw.law == friction::Law::kCriticalLoad
                    ? "on; a contact pays for its stretch only while its spring force is at least F0"
                    : "on (Coulomb: every contact)",
                D == 3 ? "dropped (monolayer: u_y, omega_x, omega_z are exactly zero)" : "solved (3D)");
  std::string notes = b;
  if (m.friction && m.rolling.on() && m.rolling.cap == rolling::Cap::kLfdem &&
      m.frictionLaw.law == friction::Law::kCriticalLoad)
    notes += "# rolling friction: uncapped (contact.rolling_cap = \"lfdem\" under the critical load law, as LF_DEM HEAD); "
             "its eta_r depends on the step (docs/models.md)\n";
  return notes;
}


template <int D>
class RunLoop {
 public:
  RunLoop(const Scene& s, Packing packing, const Model& model, const ChiWeights& w, const RunOptions& o,
          const Checkpoint* resume)
      : s_(s), weights_(w), o_(o), t0_(Clock::now()),
        dyn_(std::move(packing), model, makeCholmodSolver({choiceText(s, "solver.method"), choiceText(s, "solver.ordering"), s.supernode_relax}),
             s.pair_skin, &timers_),
        flow_{s.control == Control::kStress, s.stress / (6 * M_PI), s.rate},
        stiffness_{model.kn, s.target_overlap},
        steps_(s),
        checkpoints_(o.outDir + "/checkpoint.h5", checkpointSceneKey(s)) {
    dyn_.setIterativeSolve(IterativeSolve{s.solver_linear == LinearSolve::kCg, s.cg_preconditioner == Preconditioner::kDilu,
                                          s.cg_tolerance, static_cast<int>(s.cg_max_iterations)});
    const std::string resolved = resolvedToml(s) + engineNotes(s, model, D, o);
    writeFileAtomically(o.outDir + "/scene.resolved.toml", resolved);
    if (resume) {
      dyn_.restoreState(resume->dyn);
      L_ = resume->loop;
      // continued with another step: start from it; with the same one keep the step the run had reached (the
      // shear-jamming handler lowers it). A checkpoint that holds no scene step (0, written before it was
      // stored) keeps its step as well.
      if (L_.sceneDispMax == 0) L_.sceneDispMax = s.disp_max;
      if (s.disp_max != L_.sceneDispMax) L_.dispMax = L_.sceneDispMax = s.disp_max;
      stiffness_.kn = resume->dyn.kn;
      stiffness_.average = L_.stiffnessAverage;
    } else {
      L_.strain0 = L_.lastRecordStrain = dyn_.packing().strain;
      L_.nextOut = L_.nextSnapshot = -1;  // strain 0 always writes
      L_.dispMax = L_.sceneDispMax = s.disp_max;
    }
    outputs_ = std::make_unique<RunOutputs>(s, o.outDir, resolved, o.version,
                                            inInputOrder(dyn_.packing(), dyn_.packing().radius), D == 3,
                                            resume ? &L_ : nullptr);
    startStrain_ = dyn_.packing().strain;
    records_ = Schedule{s.schedule, s.interval, s.step_interval, s.per_decade};
    snapshots_ = Schedule{s.snapshot_schedule, s.snapshot_interval, s.snapshot_step_interval,
                          s.snapshot_per_decade};
    strainEnd_ = L_.strain0 + s.strain_end;
    eps_ = 1e-9 * std::max(1.0, strainEnd_);
  }

  int run() {
    const SignalGuard signals;  // the process's own handlers come back when the run ends
    const long firstStep = L_.step;
    lastCheckpointWall_ = wall();
    try {
      loop(firstStep);
    } catch (const std::runtime_error& e) {  // a file could not be written (disk full, file system gone)
      stop(RunStatus::kWriteFailed, std::string(e.what()));
    }
    return finish();
  }

 private:
  using Clock = std::chrono::steady_clock;
  double wall() const { return std::chrono::duration<double>(Clock::now() - t0_).count(); }

  void loop(long firstStep) {
    while (true) {
      // Checkpoints and the rollback state wait for a list built ahead to land (a few steps), so that they
      // hold the physics state alone; only the one at the end of a completed run may carry a list on its way.
      const bool settled = !dyn_.listOnItsWay();
      periodicCheckpoint(firstStep, settled);
      if (settled && checkpoints_.rollbackDue(L_.step)) checkpoints_.keepRollback(L_, dyn_.saveState());
      if (implicitSprings_) dyn_.setSpringStep(L_.springDt);
      const double strain = dyn_.packing().strain;  // the evaluation does not move the particles
      const bool atEnd = strain >= strainEnd_ - eps_;
      const bool recordedHere = L_.records > 0 && std::abs(strain - L_.lastRecordStrain) <= eps_;
      const bool recordNow =
          L_.nextOut < 0 || records_.due(L_.nextOut, strain, L_.step, eps_) || (atEnd && !recordedHere);
      // between records the stress controller reads the x z entries of the stress alone (the same bits)
      const Evaluation ev = dyn_.evaluate(flow_, recordNow);
      if (!ev.ok) {
        stopOnFailure(ev, "");
        break;
      }
      if (recordNow) record(ev, strain);
      if (atEnd) break;
      if (SignalGuard::signal() && settled) {  // a signal waits for a list on its way to land
        stop(RunStatus::kInterrupted, "signal " + std::to_string(SignalGuard::signal()));
        break;
      }
      if (!step(ev, strain)) break;
      progress(firstStep);
    }
  }

  void stop(RunStatus status, const std::string& why) {
    status_ = status;
    reason_ = why + " at step " + std::to_string(L_.step);
  }
  void stopOnFailure(const Evaluation& ev, const std::string& where) {
    stop(ev.failureKind == EvaluationFailure::kFactorisation ? RunStatus::kFactorisationFailed : RunStatus::kDiverged,
         ev.failure + where);
  }

  // How near the flow is to the stopped-flow rule (docs/physics.md §7), on the samples so far.
  double flowMargin() const {
    if (s_.control != Control::kStress) return NAN;
    const FlowVerdict v = StepControl::flowRule(dyn_.model().kn).verdict(L_.watch);
    return v.expected > 0 ? v.advance / v.expected : NAN;
  }

  // The states under LF_DEM's output labels (analysis.labels = "lfdem_output"): each sliding contact
  // relabelled by the law applied once more to its capped spring force.
  std::vector<int> lfdemOutputLabels() const {
    const PairSet& p = dyn_.pairs();
    return lfdemOutputStates(p.state, p.normalForce, p.tangential, dyn_.model().frictionLaw);
  }

  // The (3,3) pebble game on the live frictional contacts (docs/analysis.md §5), on its own strain schedule.
  void recordRigidity(double strain, const std::vector<int>& state) {
    std::vector<RigidContact> contacts;
    const PairSet& p = dyn_.pairs();
    for (int k = 0; k < p.size(); ++k)
      if (p.kind[k] == PairKind::kContact && bondsOfState(state[k]) > 0)
        contacts.push_back({p.list.first[k], p.list.second[k], bondsOfState(state[k])});
    const int n = dyn_.packing().size();
    const RigidityResult r = playPebbleGame(n, contacts);
    const std::vector<double> values = rigidityValues(strain, r, n);
    const double fraction = values[2];
    outputs_->rigidityRecord(L_.step, dyn_.time(), values);
    ++L_.rigidityRecords;
    L_.hist.rigidityStrain.push_back(strain);
    L_.hist.sMaxFraction.push_back(fraction);
    const double interval = s_.rigidity_interval;
    L_.nextRigidity = L_.strain0 + interval * (std::floor((strain - L_.strain0) / interval + 1e-6) + 1);
  }

  void record(const Evaluation& ev, double strain) {
    ContactCensus c;
    {
      Timers::Scope t(&timers_, Region::kAnalyzer);
      const PairSet& p = dyn_.pairs();
      std::vector<int> relabelled;
      const std::vector<int>& state = labels_ == ContactLabels::kLaw ? p.state : (relabelled = lfdemOutputLabels());
      c = contactCensus(p.list.first, p.list.second, state, dyn_.packing().size(), census_, &p.rollingState);
      if (outputs_->rigidity() && (L_.nextRigidity < 0 || strain >= L_.nextRigidity - eps_)) recordRigidity(strain, state);
    }
    Timers::Scope t(&timers_, Region::kOutput);
    const std::vector<double> values =
        recordValues({&ev, &dyn_.pairs(), dyn_.packing().size(), strain, L_.lastDt, dyn_.model().kn, c, flowMargin()});
    outputs_->record(L_.step, dyn_.time(), values);
    ++L_.records;
    History& h = L_.hist;
    for (auto [series, v] : {std::pair{&h.strain, strain}, {&h.time, dyn_.time()}, {&h.shearRate, ev.shearRate},
                             {&h.viscosity, values[2]}, {&h.ZL, c.ZL}, {&h.ZNL, c.ZNL}, {&h.chi, c.chi},
                             {&h.activation, c.activation}, {&h.sliding, c.slidingFraction}})
      series->push_back(v);
    if (s_.kn_scaling == KnScaling::kAdaptive) {
      const double kn = stiffness_.update(maxOverlap(dyn_.pairs()), strain - L_.lastRecordStrain);
      dyn_.setStiffness(kn, s_.kt_ratio * kn);
      L_.stiffnessAverage = stiffness_.average;
    }
    L_.lastRecordStrain = strain;
    if (outputs_->trajectory() && (L_.nextSnapshot < 0 || snapshots_.due(L_.nextSnapshot, strain, L_.step, eps_) ||
                                   strain >= strainEnd_ - eps_))
      snapshot(strain);
    outputs_->flushEverySecond(wall(), strain >= strainEnd_ - eps_);
    L_.nextOut = L_.nextOut < 0 ? records_.first(L_.strain0, L_.step)
                                : records_.after(L_.nextOut, L_.strain0, strain, L_.step);
  }

  // Every per-particle record in input order (engine/packing/spatial_order.h).
  void snapshot(double strain) {
    const Packing& q = dyn_.packing();
    const Box& b = q.box;
    const double edges[3] = {b.lx, b.ly, b.lz};
    TrajectoryWriter& traj = outputs_->traj();
    traj.append(L_.step, dyn_.time(), strain, edges, b.offset, flatten(inInputOrder(q, q.position)),
                flatten(inInputOrder(q, dyn_.velocity())), flatten(inInputOrder(q, dyn_.angularVelocity())),
                contactSnapshot(dyn_.pairs(), q.label));
    L_.snapshots = traj.snapshots();
    L_.nextSnapshot = L_.nextSnapshot < 0 ? snapshots_.first(L_.strain0, L_.step)
                                          : snapshots_.after(L_.nextSnapshot, L_.strain0, strain, L_.step);
  }

  // One time step from the evaluation at X_n; false when the physics stops the run.
  bool step(const Evaluation& ev, double strain) {
    const double target = std::min(records_.landing(L_.nextOut), strainEnd_);
    const StepChoice c =
        steps_.choose(L_, {ev.shearRate, ev.maxSpeed, ev.maxSliding, dyn_.time(), strain, target, dyn_.model().kn});
    if (!c.ok) {
      stop(c.stop, c.reason);
      return false;
    }
    ++stepLimits_[static_cast<int>(c.limit)];
    if (s_.integrator == Integrator::kPredictorCorrector) {
      dyn_.predict(c.dt, ev.shearRate);
      const Evaluation plus = dyn_.evaluate(flow_, false);  // the corrector reads its shear rate alone
      if (!plus.ok) {
        stopOnFailure(plus, " (corrector)");
        return false;
      }
      dyn_.correct(c.dt, ev.shearRate, plus.shearRate);
    } else {
      dyn_.advance(c.dt, ev.shearRate);
    }
    L_.lastDt = c.dt;
    ++L_.step;
    const double overlap = maxOverlap(dyn_.pairs());
    if (overlap > s_.overlap_limit) {
      stop(RunStatus::kOverlap, "overlap " + std::to_string(overlap) + " beyond run.overlap_limit");
      return false;
    }
    return true;
  }

  void periodicCheckpoint(long firstStep, bool settled) {
    const bool bySteps = s_.checkpoint_steps > 0 && L_.step > firstStep && L_.step % s_.checkpoint_steps == 0;
    const bool byWall = s_.checkpoint_minutes > 0 && wall() - lastCheckpointWall_ > 60 * s_.checkpoint_minutes;
    checkpointDue_ = checkpointDue_ || bySteps || byWall;
    if (checkpointDue_ && settled) {
      checkpoint();
      checkpointDue_ = false;
    }
  }

  void checkpoint() {
    Timers::Scope t(&timers_, Region::kOutput);
    outputs_->flush();
    checkpoints_.write(L_, dyn_.saveState());
    lastCheckpointWall_ = wall();
  }

  void progress(long firstStep) {
    if (s_.progress_seconds <= 0 || wall() - lastProgress_ < s_.progress_seconds) return;
    lastProgress_ = wall();
    const double done = dyn_.packing().strain - L_.strain0;
    const double rate = (dyn_.packing().strain - startStrain_) / wall();
    const double left = rate > 0 ? (strainEnd_ - dyn_.packing().strain) / rate : 0;
    const bool tty = isatty(STDERR_FILENO);
    const auto& h = L_.hist;
    std::fprintf(stderr, "%sstrain %.3f/%.3f  eta_r %.4g  chi %.3f  steps/s %.0f  time left %s%s", tty ? "\r" : "",
                 done, s_.strain_end, h.viscosity.empty() ? 0.0 : h.viscosity.back(), h.chi.empty() ? 0.0 : h.chi.back(),
                 (L_.step - firstStep) / wall(), humanSeconds(left).c_str(), tty ? "   " : "\n");
  }

  // One write at the end; a failure is reported, not thrown, so the other files still get their chance.
  template <class F>
  bool attempt(const char* what, F f) {
    try {
      f();
      return true;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "error: %s: %s\n", what, e.what());
      return false;
    }
  }

  int finish() {
    if (lastProgress_ > 0 && isatty(STDERR_FILENO)) std::fprintf(stderr, "\n");
    attempt("flushing rheo.h5", [&] { outputs_->flush(); });
    // a completed or interrupted run continues from here; a failed one from the state kept before the failure
    // (written atomically: if the disk is full the previous checkpoint stays as it was)
    if (resumesFromItsEnd(status_)) {
      attempt("writing checkpoint.h5", [&] { checkpoint(); });
    } else if (checkpoints_.haveRollback()) {
      Timers::Scope t(&timers_, Region::kOutput);
      if (attempt("writing checkpoint.h5", [&] { checkpoints_.writeRollback(); })) {
        summary_.checkpointStep = checkpoints_.rollbackLoop().step;
        summary_.checkpointStrain = checkpoints_.rollbackDynamics().packing.strain - L_.strain0;
      }
    }
    if (status_ == RunStatus::kWriteFailed)
      std::fprintf(stderr,
                   "error: the run could not write its files (%s); %s: free space, then continue with thicket run "
                   "--resume %s\n", reason_.c_str(),
                   summary_.checkpointStep >= 0 ? ("checkpoint.h5 holds step " + std::to_string(summary_.checkpointStep)).c_str()
                                                : "the checkpoint.h5 already there (if any) is left as it was",
                   o_.outDir.c_str());
    const double seconds = wall();
    attempt("writing summary.json", [&] { writeSummary(seconds); });
    const std::string table = timers_.table(seconds);
    attempt("writing timing.txt", [&] { writeFileAtomically(o_.outDir + "/timing.txt", table); });
    std::printf("%s", table.c_str());
    std::printf("status: %s%s%s\nsteps: %ld, strain %.4g, %.1f steps/s\noutput: %s\n", statusName(status_),
                reason_.empty() ? "" : " (", reason_.empty() ? "" : (reason_ + ")").c_str(), L_.step,
                dyn_.packing().strain - L_.strain0, L_.step / std::max(seconds, 1e-9), o_.outDir.c_str());
    return exitCodeOf(status_);
  }

  void writeSummary(double seconds) {
    RunSummary& r = summary_;
    r.status = status_;
    r.reason = reason_;
    r.strain = dyn_.packing().strain - L_.strain0;
    r.steps = L_.step;
    r.wallSeconds = seconds;
    r.strain0 = L_.strain0;
    r.eps = eps_;
    r.weights = weights_;
    r.watch = L_.watch;
    const SolverCounts& sc = dyn_.solverCounts();  // this process's share (a resumed run counts from the resume)
    r.work = SolverWork{dyn_.rebuilds(), dyn_.analyses(), dyn_.listsBuiltAhead(), sc.factorisations,
                        sc.iterativeSolves, sc.iterations, sc.fallbacks, dyn_.factorNonzeros(), dyn_.model().kn};
    r.stepLimits.clear();
    for (int k = 0; k < static_cast<int>(StepLimit::kCount); ++k)
      r.stepLimits.emplace_back(stepLimitName(static_cast<StepLimit>(k)), stepLimits_[k]);
    writeRunSummary(o_.outDir + "/summary.json", s_, L_.hist, r);
  }

  const Scene& s_;
  const bool implicitSprings_ = s_.springs == Springs::kImplicit;  // contact.springs, read once
  ChiWeights weights_;
  const ContactLabels labels_ = s_.labels;
  CensusOptions census_{weights_, s_.sliding_is_locked, s_.z_average, static_cast<int>(s_.rattler_contacts)};
  RunOptions o_;
  Clock::time_point t0_;
  Timers timers_;
  Dynamics<D> dyn_;
  FlowControl flow_;
  StiffnessController stiffness_;
  StepControl steps_;
  long stepLimits_[static_cast<int>(StepLimit::kCount)] = {};  // this process's steps by the rule that set them
  Checkpoints checkpoints_;
  std::unique_ptr<RunOutputs> outputs_;
  LoopState L_;
  Schedule records_, snapshots_;
  double strainEnd_ = 0, eps_ = 0, lastProgress_ = 0, lastCheckpointWall_ = 0;
  double startStrain_ = 0;
  bool checkpointDue_ = false;  // a scheduled checkpoint waiting for a list built ahead to land
  RunStatus status_ = RunStatus::kCompleted;
  std::string reason_;
  RunSummary summary_;
};

}  // namespace

std::string checkpointSceneKey(const Scene& s) { return resolvedToml(s, true); }

bool checkpointSceneMatches(const std::string& stored, const Scene& s) {
  const std::string key = checkpointSceneKey(s);
  if (stored == key) return true;
  // written before some keys existed: those take their defaults, which keep the physics it was run with
  try {
    return checkpointSceneKey(sceneFromText(stored, "the checkpoint's scene")) == key;
  } catch (const InputError&) {
    return false;  // a key this thicket does not know, or a value it refuses: another scene
  }
}

template <int D>
int runLoop(const Scene& s, Packing packing, const Model& model, const ChiWeights& weights, const RunOptions& o) {
  RunLoop<D> loop(s, std::move(packing), model, weights, o, o.resume);
  return loop.run();
}

template int runLoop<3>(const Scene&, Packing, const Model&, const ChiWeights&, const RunOptions&);
template int runLoop<6>(const Scene&, Packing, const Model&, const ChiWeights&, const RunOptions&);

}  // namespace thicket
