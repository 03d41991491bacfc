#include "engine/run/run_loop.h"
#include "engine/io/checkpoint.h"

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
#include "engine/io/atomic_file.h"
#include "engine/io/json.h"
#include "engine/linalg/openmp_inline.h"
#include "engine/core/errors.h"
#include "engine/analysis/pebble_game.h"
#include "engine/run/records.h"
#include "engine/run/schedule.h"
#include "engine/physics/spatial_order.h"
#include "engine/analysis/steady_state.h"
#include "engine/run/summary_fields.h"
#include "engine/physics/stiffness.h"

namespace thicket {
namespace {

std::atomic<int> gSignal{0};
extern "C" void onSignal(int sig) { gSignal = sig; }

std::string engineNotes(const Scene& s, const Model& m, int D, const RunOptions& o) {
  char b[1536];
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
                s.solver_linear == "cg" ? "block-Jacobi conjugate gradients (solver.linear), Cholesky when a solve misses solver.cg_tolerance"
                                        : "CHOLMOD Cholesky (solver.method, solver.ordering), symbolic analysis reused while the pair list lasts",
                m.kn,
                s.kn_scaling.c_str(),
                !m.friction ? "off (mu = 0: no tangential springs, all contacts state 1)"
                : m.frictionLaw.law == friction::Law::kCriticalLoad
                    ? "on; a contact pays for its stretch only while its spring force is at least F0"
                    : "on (Coulomb: every contact)",
                D == 3 ? "dropped (monolayer: u_y, omega_x, omega_z are exactly zero)" : "solved (3D)");
  return b;
}


template <int D>
class RunLoop {
 public:
  RunLoop(const Scene& s, Packing packing, const Model& model, const ChiWeights& w, const RunOptions& o,
          const Checkpoint* resume)
      : s_(s), weights_(w), o_(o), t0_(Clock::now()),
        dyn_(std::move(packing), model, makeCholmodSolver({s.solver_method, s.solver_ordering, s.supernode_relax}), s.pair_skin, &timers_),
        flow_{s.control == "stress", s.stress / (6 * M_PI), s.rate},
        stiffness_{model.kn, s.target_overlap} {
    dyn_.setIterativeSolve(IterativeSolve{s.solver_linear == "cg", s.cg_tolerance, static_cast<int>(s.cg_max_iterations)});
    const std::string resolved = resolvedToml(s) + engineNotes(s, model, D, o);
    writeFileAtomically(o.outDir + "/scene.resolved.toml", resolved);
    if (resume) {
      dyn_.restoreState(resume->dyn);
      L_ = resume->loop;
      if (s.disp_max != L_.sceneDispMax) {  // continued with another step size (e.g. after a failure)
        L_.dispMax = L_.sceneDispMax = s.disp_max;
        L_.sceneDispMax = s.disp_max;
      }
      stiffness_.kn = resume->dyn.kn;
      stiffness_.average = L_.stiffnessAverage;
      out_ = ObservableWriter::resume(o.outDir + "/rheo.h5", observableNames(), resolved, o.version, L_.records);
      if (rigidityOn(s))
        rigidity_ = ObservableWriter::resume(o.outDir + "/rigidity.h5", rigidityNames(), resolved, o.version,
                                             L_.rigidityRecords);
      if (s.snapshot_interval > 0)
        traj_ = TrajectoryWriter::resume(o.outDir + "/traj.h5", inInputOrder(dyn_.packing(), dyn_.packing().radius),
                                         o.version, L_.snapshots);
    } else {
      L_.strain0 = L_.nextOut = L_.nextSnapshot = L_.lastRecordStrain = dyn_.packing().strain;
      L_.nextOut = L_.nextSnapshot = -1;  // strain 0 always writes
      L_.dispMax = s.disp_max;
      out_ = std::make_unique<ObservableWriter>(o.outDir + "/rheo.h5", observableNames(), resolved, o.version);
      if (rigidityOn(s))
        rigidity_ = std::make_unique<ObservableWriter>(o.outDir + "/rigidity.h5", rigidityNames(), resolved, o.version);
      if (s.snapshot_interval > 0)
        traj_ = std::make_unique<TrajectoryWriter>(o.outDir + "/traj.h5", inInputOrder(dyn_.packing(), dyn_.packing().radius),
                                                   o.version);
    }
    startStrain_ = dyn_.packing().strain;
    records_ = Schedule{Schedule::kindOf(s.schedule), s.interval, s.step_interval, s.per_decade};
    snapshots_ = Schedule{Schedule::kindOf(s.snapshot_schedule), s.snapshot_interval, s.snapshot_step_interval,
                          s.snapshot_per_decade};
    strainEnd_ = L_.strain0 + s.strain_end;
    eps_ = 1e-9 * std::max(1.0, strainEnd_);
  }

  int run() {
    std::signal(SIGINT, onSignal);
    std::signal(SIGTERM, onSignal);
    const long firstStep = L_.step;
    lastCheckpointWall_ = wall();
    try {
      loop(firstStep);
    } catch (const std::runtime_error& e) {  // a file could not be written (disk full, file system gone)
      stop("write_failed", std::string(e.what()));
    }
    return finish();
  }

 private:
  void loop(long firstStep) {
    while (true) {
      periodicCheckpoint(firstStep);
      if (!rollback_.valid || L_.step - rollback_.loop.step >= kRollbackSteps) keepRollback();
      if (implicitSprings_) dyn_.setSpringStep(L_.springDt);
      const double strain = dyn_.packing().strain;  // the evaluation does not move the particles
      const bool atEnd = strain >= strainEnd_ - eps_;
      const bool recordedHere = L_.records > 0 && std::abs(strain - L_.lastRecordStrain) <= eps_;
      const bool recordNow =
          L_.nextOut < 0 || records_.due(L_.nextOut, strain, L_.step, eps_) || (atEnd && !recordedHere);
      // between records the stress controller reads the x z entries of the stress alone (the S2 stress
      // region 1.4x cheaper, the same bits; docs/performance.md)
      const Evaluation ev = dyn_.evaluate(flow_, recordNow);
      if (!ev.ok) {
        stop(ev.failure.rfind("factorisation", 0) == 0 ? "factorisation_failed" : "diverged", ev.failure);
        break;
      }
      if (recordNow) record(ev, strain);
      if (atEnd) break;
      if (gSignal) {
        stop("interrupted", "signal " + std::to_string(gSignal.load()));
        break;
      }
      if (!step(ev, strain)) break;
      progress(firstStep);
    }
  }

  using Clock = std::chrono::steady_clock;
  double wall() const { return std::chrono::duration<double>(Clock::now() - t0_).count(); }

  void stop(const std::string& status, const std::string& why) {
    status_ = status;
    reason_ = why + " at step " + std::to_string(L_.step);
  }

  static bool rigidityOn(const Scene& s) { return D == 3 && s.rigidity_interval > 0; }
  // The (3,3) pebble game on the live frictional contacts (docs/analysis.md §5), on its own strain schedule.
  void recordRigidity(double strain) {
    std::vector<RigidContact> contacts;
    const PairSet& p = dyn_.pairs();
    for (int k = 0; k < p.size(); ++k)
      if (p.kind[k] == PairKind::kContact && bondsOfState(p.state[k]) > 0)
        contacts.push_back({p.list.first[k], p.list.second[k], bondsOfState(p.state[k])});
    const int n = dyn_.packing().size();
    const RigidityResult r = playPebbleGame(n, contacts);
    const std::vector<double> values = rigidityValues(strain, r, n);
    const double fraction = values[2];
    rigidity_->append(L_.step, dyn_.time(), values);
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
      c = contactCensus(p.list.first, p.list.second, p.state, dyn_.packing().size(), census_);
      if (rigidity_ && (L_.nextRigidity < 0 || strain >= L_.nextRigidity - eps_)) recordRigidity(strain);
    }
    Timers::Scope t(&timers_, Region::kOutput);
    const std::vector<double> values =
        recordValues({&ev, &dyn_.pairs(), dyn_.packing().size(), strain, L_.lastDt, dyn_.model().kn, c});
    out_->append(L_.step, dyn_.time(), values);
    ++L_.records;
    History& h = L_.hist;
    for (auto [series, v] : {std::pair{&h.strain, strain}, {&h.time, dyn_.time()}, {&h.shearRate, ev.shearRate},
                             {&h.viscosity, values[2]}, {&h.ZL, c.ZL}, {&h.ZNL, c.ZNL}, {&h.chi, c.chi},
                             {&h.activation, c.activation}, {&h.sliding, c.slidingFraction}})
      series->push_back(v);
    if (s_.kn_scaling == "adaptive") {
      const double kn = stiffness_.update(maxOverlap(dyn_.pairs()), strain - L_.lastRecordStrain);
      dyn_.setStiffness(kn, s_.kt_ratio * kn);
      L_.stiffnessAverage = stiffness_.average;
    }
    L_.lastRecordStrain = strain;
    if (traj_ && (L_.nextSnapshot < 0 || snapshots_.due(L_.nextSnapshot, strain, L_.step, eps_) ||
                  strain >= strainEnd_ - eps_)) {
      const Box& b = dyn_.packing().box;
      const double edges[3] = {b.lx, b.ly, b.lz};
      const Packing& q = dyn_.packing();  // every per-particle record in input order (engine/physics/spatial_order.h)
      traj_->append(L_.step, dyn_.time(), strain, edges, b.offset, flatten(inInputOrder(q, q.position)),
                    flatten(inInputOrder(q, dyn_.velocity())), flatten(inInputOrder(q, dyn_.angularVelocity())),
                    contactSnapshot(dyn_.pairs(), q.radius, dyn_.model().kn, q.label));
      L_.snapshots = traj_->snapshots();
      L_.nextSnapshot = L_.nextSnapshot < 0 ? snapshots_.first(L_.strain0, L_.step)
                                            : snapshots_.after(L_.nextSnapshot, L_.strain0, strain, L_.step);
    }
    if (wall() - lastFlush_ > 1.0 || strain >= strainEnd_ - eps_) {
      out_->flush();
      if (rigidity_) rigidity_->flush();
      lastFlush_ = wall();
    }
    L_.nextOut = L_.nextOut < 0 ? records_.first(L_.strain0, L_.step)
                                : records_.after(L_.nextOut, L_.strain0, strain, L_.step);
  }

  // One time step from the evaluation at X_n; false when the physics stops the run.
  bool step(const Evaluation& ev, double strain) {
    if (flow_.stressControlled && ev.shearRate <= 0) {  // LF_DEM's shear-jamming handler (docs/physics.md §7)
      L_.dispMax /= 1.1;
      if (L_.dispMax < 1e-6) {
        stop("jammed", "the shear rate stayed non-positive under stress control (disp_max fell below 1e-6)");
        return false;
      }
    }
    double dt = adaptiveStep(L_.dispMax, ev.maxSpeed, ev.maxSliding, ev.shearRate);
    if (s_.dt_max > 0) dt = std::min(dt, s_.dt_max);
    if (implicitSprings_) {
      // The springs of this evaluation were linearised over L_.springDt (0 at the start: explicit). Never
      // step further than that; the next evaluation linearises over this one's adaptive step.
      const double rule = dt;
      if (L_.springDt > 0) dt = std::min(dt, L_.springDt);
      L_.springDt = rule;
    }
    if (s_.dt_min > 0 && dt < s_.dt_min) {
      stop("timestep_collapse", "the time step " + std::to_string(dt) + " fell below run.dt_min");
      return false;
    }
    const double target = std::min(records_.landing(L_.nextOut), strainEnd_);
    if (ev.shearRate > 0 && strain + ev.shearRate * dt > target) dt = (target - strain) / ev.shearRate;
    if (s_.integrator == "predictor-corrector") {
      dyn_.predict(dt, ev.shearRate);
      const Evaluation plus = dyn_.evaluate(flow_, false);  // the corrector reads its shear rate alone
      if (!plus.ok) {
        stop(plus.failure.rfind("factorisation", 0) == 0 ? "factorisation_failed" : "diverged",
             plus.failure + " (corrector)");
        return false;
      }
      dyn_.correct(dt, ev.shearRate, plus.shearRate);
    } else {
      dyn_.advance(dt, ev.shearRate);
    }
    L_.lastDt = dt;
    ++L_.step;
    const double overlap = maxOverlap(dyn_.pairs());
    if (overlap > s_.overlap_limit) {
      stop("overlap", "overlap " + std::to_string(overlap) + " beyond run.overlap_limit");
      return false;
    }
    return true;
  }

  void periodicCheckpoint(long firstStep) {
    const bool bySteps = s_.checkpoint_steps > 0 && L_.step > firstStep && L_.step % s_.checkpoint_steps == 0;
    const bool byWall = s_.checkpoint_minutes > 0 && wall() - lastCheckpointWall_ > 60 * s_.checkpoint_minutes;
    if (bySteps || byWall) checkpoint();
  }

  // The state a failed run's checkpoint is written from: the loop top at most kRollbackSteps steps before
  // the failure (the failing state itself would fail again on resume).
  static constexpr long kRollbackSteps = 200;
  struct Rollback {
    bool valid = false;
    LoopState loop;
    DynamicsState dyn;
  };
  void keepRollback() {
    rollback_.loop = L_;
    rollback_.dyn = dyn_.saveState();
    rollback_.valid = true;
  }

  void checkpoint() {
    Timers::Scope t(&timers_, Region::kOutput);
    out_->flush();
    if (rigidity_) rigidity_->flush();
    writeCheckpoint(o_.outDir + "/checkpoint.h5", Checkpoint{checkpointSceneKey(s_), L_, dyn_.saveState()});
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
    attempt("flushing rheo.h5", [&] {
      out_->flush();
      if (rigidity_) rigidity_->flush();
    });
    // a completed or interrupted run continues from here; a failed one from the state kept before the failure
    // (written atomically: if the disk is full the previous checkpoint stays as it was)
    if (status_ == "completed" || status_ == "interrupted") {
      attempt("writing checkpoint.h5", [&] { checkpoint(); });
    } else if (rollback_.valid) {
      Timers::Scope t(&timers_, Region::kOutput);
      if (attempt("writing checkpoint.h5", [&] {
            writeCheckpoint(o_.outDir + "/checkpoint.h5",
                            Checkpoint{checkpointSceneKey(s_), rollback_.loop, rollback_.dyn});
          })) {
        checkpointStep_ = rollback_.loop.step;
        checkpointStrain_ = rollback_.dyn.packing.strain - L_.strain0;
      }
    }
    if (status_ == "write_failed")
      std::fprintf(stderr,
                   "error: the run could not write its files (%s); %s: free space, then continue with thicket run "
                   "--resume %s\n", reason_.c_str(),
                   checkpointStep_ >= 0 ? ("checkpoint.h5 holds step " + std::to_string(checkpointStep_)).c_str()
                                        : "the checkpoint.h5 already there (if any) is left as it was",
                   o_.outDir.c_str());
    const double seconds = wall();
    attempt("writing summary.json", [&] { writeSummary(seconds); });
    const std::string table = timers_.table(seconds);
    attempt("writing timing.txt", [&] { writeFileAtomically(o_.outDir + "/timing.txt", table); });
    std::printf("%s", table.c_str());
    std::printf("status: %s%s%s\nsteps: %ld, strain %.4g, %.1f steps/s\noutput: %s\n", status_.c_str(),
                reason_.empty() ? "" : " (", reason_.empty() ? "" : (reason_ + ")").c_str(), L_.step,
                dyn_.packing().strain - L_.strain0, L_.step / std::max(seconds, 1e-9), o_.outDir.c_str());
    if (status_ == "completed") return 0;
    return status_ == "interrupted" ? 130 : 2;
  }

  void writeSummary(double seconds) {
    const History& h = L_.hist;
    const double transientEnd = L_.strain0 + s_.transient;
    const SteadyValue eta = steadyViscosity(h, transientEnd, flow_.stressControlled, s_.stress);
    JsonObject j;
    j.string("status", status_).string("reason", reason_);
    if (checkpointStep_ >= 0)
      j.integer("checkpoint_step", checkpointStep_).number("checkpoint_strain", checkpointStrain_);
    j.number("strain", dyn_.packing().strain - L_.strain0).integer("steps", L_.step).number("wall_seconds", seconds);
    putViscosity(j, eta);
    putCensusAverages(j, h, transientEnd);
    putSMaxMedian(j, h.rigidityStrain, h.sMaxFraction, transientEnd, eps_);
    j.number("alpha", weights_.alpha).number("beta", weights_.beta).string("z_average", s_.z_average);
    j.integer("rattler_contacts", s_.rattler_contacts).number("kn_final", dyn_.model().kn);
    j.integer("pair_list_builds", dyn_.rebuilds()).integer("symbolic_analyses", dyn_.analyses());
    rusage use{};
    getrusage(RUSAGE_SELF, &use);
    j.number("factor_nonzeros", dyn_.factorNonzeros()).number("peak_rss_mb", use.ru_maxrss / 1024.0);
    const SolverCounts& sc = dyn_.solverCounts();  // this process's share (a resumed run counts from the resume)
    j.integer("factorisations", sc.factorisations).integer("pcg_solves", sc.iterativeSolves);
    j.integer("pair_lists_built_ahead", dyn_.listsBuiltAhead());
    j.integer("pcg_fallbacks", sc.fallbacks);
    j.number("pcg_iterations_mean", sc.iterativeSolves ? static_cast<double>(sc.iterations) / sc.iterativeSolves : 0.0);
    j.writeAtomically(o_.outDir + "/summary.json");
  }

  const Scene& s_;
  const bool implicitSprings_ = s_.springs == "implicit";  // contact.springs, read once
  ChiWeights weights_;
  CensusOptions census_{weights_, s_.sliding_is_locked, zAverageOf(s_.z_average), static_cast<int>(s_.rattler_contacts)};
  RunOptions o_;
  Clock::time_point t0_;
  Timers timers_;
  Dynamics<D> dyn_;
  FlowControl flow_;
  StiffnessController stiffness_;
  std::unique_ptr<ObservableWriter> out_, rigidity_;
  std::unique_ptr<TrajectoryWriter> traj_;
  LoopState L_;
  Schedule records_, snapshots_;
  double strainEnd_ = 0, eps_ = 0, lastFlush_ = 0, lastProgress_ = 0, lastCheckpointWall_ = 0;
  double startStrain_ = 0;
  std::string status_ = "completed", reason_;
  Rollback rollback_;
  long checkpointStep_ = -1;  // a failed run: the step its checkpoint was taken at
  double checkpointStrain_ = 0;
};

}  // namespace

std::string checkpointSceneKey(const Scene& s) {
  std::istringstream in(resolvedToml(s));
  std::string out, line;
  while (std::getline(in, line))  // keys a continued run may change
    if (line.rfind("strain_end =", 0) != 0 && line.rfind("progress_seconds =", 0) != 0 &&
        line.rfind("checkpoint_", 0) != 0 && line.rfind("disp_max =", 0) != 0 && line.rfind("dt_max =", 0) != 0 &&
        line.rfind("dt_min =", 0) != 0 && line.rfind("overlap_limit =", 0) != 0)
      out += line + "\n";
  return out;
}

double adaptiveStep(double dispMax, double maxSpeed, double maxSliding, double rate) {
  const double r = std::abs(rate), v = std::max(maxSpeed, maxSliding);
  double dt = v > 0 ? dispMax / v : (r > 0 ? dispMax / r : dispMax);
  if (dt * r > dispMax) dt = dispMax / r;
  return dt;
}

template <int D>
int runLoop(const Scene& s, Packing packing, const Model& model, const ChiWeights& weights, const RunOptions& o) {
  RunLoop<D> loop(s, std::move(packing), model, weights, o, o.resume);
  return loop.run();
}

template int runLoop<3>(const Scene&, Packing, const Model&, const ChiWeights&, const RunOptions&);
template int runLoop<6>(const Scene&, Packing, const Model&, const ChiWeights&, const RunOptions&);

}  // namespace thicket
