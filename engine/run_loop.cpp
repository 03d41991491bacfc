#include "engine/run_loop.h"

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>

#include "engine/config.h"
#include "engine/dynamics.h"
#include "engine/h5_writer.h"
#include "engine/json.h"
#include "engine/packing_io.h"
#include "engine/records.h"
#include "engine/steady_state.h"
#include "engine/stiffness.h"

namespace thicket {
namespace {

std::atomic<int> gSignal{0};
extern "C" void onSignal(int sig) { gSignal = sig; }



std::string engineNotes(const Scene& s, const Model& m, int D, const RunOptions& o) {
  char b[1024];
  std::snprintf(b, sizeof b,
                "\n# --- chosen by the engine (comments; not keys) ---\n"
                "# unknowns per particle: %d\n# threads: %d (TBB), OpenMP limit %s, BLAS %s\n"
                "# solver: CHOLMOD supernodal Cholesky, symbolic analysis reused while the pair list lasts\n"
                "# stiffness used: kn = %.10g F0/a (kn_scaling = \"%s\")\n"
                "# friction machinery: %s\n"
                "# out-of-plane unknowns: %s\n",
                D, o.threads, std::getenv("OMP_THREAD_LIMIT") ? std::getenv("OMP_THREAD_LIMIT") : "unset",
                std::getenv("OPENBLAS_NUM_THREADS") ? std::getenv("OPENBLAS_NUM_THREADS") : "unset", m.kn,
                s.kn_scaling.c_str(),
                !m.friction ? "off (mu = 0: no tangential springs, all contacts state 1)"
                : m.frictionLaw.law == friction::Law::kCriticalLoad
                    ? "on; a contact pays for its stretch only while its spring force is at least F0"
                    : "on (Coulomb: every contact)",
                D == 3 ? "dropped (monolayer: u_y, omega_x, omega_z are exactly zero)" : "solved (3D)");
  return b;
}

std::string humanSeconds(double s) {
  char b[32];
  if (s < 120) std::snprintf(b, sizeof b, "%.0fs", s);
  else if (s < 7200) std::snprintf(b, sizeof b, "%.0fm%02.0fs", std::floor(s / 60), std::fmod(s, 60));
  else std::snprintf(b, sizeof b, "%.1fh", s / 3600);
  return b;
}

}  // namespace

double adaptiveStep(double dispMax, double maxSpeed, double maxSliding, double rate) {
  const double r = std::abs(rate), v = std::max(maxSpeed, maxSliding);
  double dt = v > 0 ? dispMax / v : (r > 0 ? dispMax / r : dispMax);
  if (dt * r > dispMax) dt = dispMax / r;
  return dt;
}

template <int D>
int runLoop(const Scene& s, Packing packing, const Model& model, const ChiWeights& weights, const RunOptions& o) {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  auto wall = [&] { return std::chrono::duration<double>(Clock::now() - t0).count(); };
  const std::string dir = o.outDir;
  const std::string resolved = resolvedToml(s) + engineNotes(s, model, D, o);
  {
    std::ofstream f(dir + "/scene.resolved.toml");
    f << resolved;
    if (!f) throw InputError(dir + "/scene.resolved.toml: cannot write");
  }
  Timers timers;
  Dynamics<D> dyn(std::move(packing), model, makeCholmodSolver(), s.pair_skin, &timers);
  ObservableWriter out(dir + "/rheo.h5", observableNames(), resolved, o.version);
  std::unique_ptr<TrajectoryWriter> traj;
  if (s.snapshot_interval > 0)
    traj = std::make_unique<TrajectoryWriter>(dir + "/traj.h5", dyn.packing().radius, o.version);
  const bool stressControl = s.control == "stress";
  const bool predictorCorrector = s.integrator == "predictor-corrector";
  FlowControl flow{stressControl, s.stress / (6 * M_PI), s.rate};
  History hist;
  StiffnessController stiffness{model.kn, s.target_overlap};
  double lastRecordStrain = dyn.packing().strain;
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);

  const double eps = 1e-9 * std::max(1.0, s.strain_end);
  const double strain0 = dyn.packing().strain;
  const double strainEnd = strain0 + s.strain_end;
  double nextSnapshot = strain0;
  double nextOut = strain0, dispMax = s.disp_max, lastDt = 0, lastFlush = 0, lastProgress = 0;
  long step = 0;
  std::string status = "completed", reason;
  const bool tty = isatty(STDERR_FILENO);
  while (true) {
    const Evaluation ev = dyn.evaluate(flow);
    const double strain = dyn.packing().strain;
    if (!ev.ok) {
      status = ev.failure.rfind("factorisation", 0) == 0 ? "factorisation_failed" : "diverged";
      reason = ev.failure + " at step " + std::to_string(step);
      break;
    }
    if (strain >= nextOut - eps || strain >= strainEnd - eps) {
      Timers::Scope t(&timers, Region::kOutput);
      const ContactCensus census = contactCensus(dyn.pairs().state, dyn.packing().size(), weights,
                                                 s.sliding_is_locked);
      const std::vector<double> values =
          recordValues({&ev, &dyn.pairs(), dyn.packing().size(), strain, lastDt, dyn.model().kn, census});
      out.append(step, dyn.time(), values);
      const double eta = values[2];
      hist.ZL.push_back(census.ZL);
      hist.ZNL.push_back(census.ZNL);
      hist.chi.push_back(census.chi);
      hist.activation.push_back(census.activation);
      hist.sliding.push_back(census.slidingFraction);
      if (s.kn_scaling == "adaptive") {
        const double kn = stiffness.update(maxOverlap(dyn.pairs()), strain - lastRecordStrain);
        dyn.setStiffness(kn, s.kt_ratio * kn);
      }
      lastRecordStrain = strain;
      if (traj && (strain >= nextSnapshot - eps || strain >= strainEnd - eps)) {
        const Box& b = dyn.packing().box;
        const double edges[3] = {b.lx, b.ly, b.lz};
        traj->append(step, dyn.time(), strain, edges, b.offset, flatten(dyn.packing().position),
                     flatten(dyn.velocity()), flatten(dyn.angularVelocity()),
                     contactSnapshot(dyn.pairs(), dyn.packing().radius, dyn.model().kn));
        nextSnapshot = strain0 + (std::floor((strain - strain0) / s.snapshot_interval + 1e-6) + 1) * s.snapshot_interval;
      }
      hist.strain.push_back(strain);
      hist.time.push_back(dyn.time());
      hist.shearRate.push_back(ev.shearRate);
      hist.viscosity.push_back(eta);
      if (wall() - lastFlush > 1.0 || strain >= strainEnd - eps) {
        out.flush();
        lastFlush = wall();
      }
      nextOut = strain0 + (std::floor((strain - strain0) / s.interval + 1e-6) + 1) * s.interval;
    }
    if (strain >= strainEnd - eps) break;
    if (gSignal) {
      status = "interrupted";
      reason = std::string("signal ") + std::to_string(gSignal.load()) + " at step " + std::to_string(step);
      break;
    }
    if (stressControl && ev.shearRate <= 0) {  // LF_DEM's shear-jamming handler (physics.md §7)
      dispMax /= 1.1;
      if (dispMax < 1e-6) {
        status = "jammed";
        reason = "the shear rate stayed non-positive under stress control (disp_max fell below 1e-6) at step " +
                 std::to_string(step);
        break;
      }
    }
    double dt = adaptiveStep(dispMax, ev.maxSpeed, ev.maxSliding, ev.shearRate);
    if (s.dt_max > 0) dt = std::min(dt, s.dt_max);
    if (s.dt_min > 0 && dt < s.dt_min) {
      status = "timestep_collapse";
      reason = "the time step " + std::to_string(dt) + " fell below run.dt_min at step " + std::to_string(step);
      break;
    }
    const double target = std::min(nextOut, strainEnd);
    if (ev.shearRate > 0 && strain + ev.shearRate * dt > target) dt = (target - strain) / ev.shearRate;
    if (predictorCorrector) {
      dyn.predict(dt, ev.shearRate);
      const Evaluation plus = dyn.evaluate(flow);
      if (!plus.ok) {
        status = plus.failure.rfind("factorisation", 0) == 0 ? "factorisation_failed" : "diverged";
        reason = plus.failure + " in the corrector of step " + std::to_string(step);
        break;
      }
      dyn.correct(dt, ev.shearRate, plus.shearRate);
    } else {
      dyn.advance(dt, ev.shearRate);
    }
    lastDt = dt;
    ++step;
    const double overlap = maxOverlap(dyn.pairs());
    if (overlap > s.overlap_limit) {
      status = "overlap";
      reason = "overlap " + std::to_string(overlap) + " beyond run.overlap_limit at step " + std::to_string(step);
      break;
    }
    if (s.progress_seconds > 0 && wall() - lastProgress > s.progress_seconds) {
      lastProgress = wall();
      const double done = dyn.packing().strain - strain0;
      const double left = done > 0 ? wall() * (s.strain_end - done) / done : 0;
      std::fprintf(stderr, "%sstrain %.3f/%.3f  eta_r %.4g  steps/s %.0f  time left %s%s",
                   tty ? "\r" : "", done, s.strain_end, hist.viscosity.empty() ? 0.0 : hist.viscosity.back(),
                   step / wall(), humanSeconds(left).c_str(), tty ? "   " : "\n");
    }
  }
  if (tty && s.progress_seconds > 0 && lastProgress > 0) std::fprintf(stderr, "\n");
  out.flush();
  const double seconds = wall();
  const SteadyValue eta = steadyViscosity(hist, strain0 + s.transient, stressControl, s.stress);
  JsonObject j;
  j.string("status", status).string("reason", reason);
  j.number("strain", dyn.packing().strain - strain0).integer("steps", step).number("wall_seconds", seconds);
  if (eta.ok) {
    j.number("eta_r", eta.value).number("eta_r_err", eta.error).integer("eta_r_blocks", eta.blocks);
  } else {
    j.null("eta_r").null("eta_r_err").string("eta_r_note", eta.note);
  }
  const std::pair<const char*, const std::vector<double>*> averaged[] = {
      {"Z_L", &hist.ZL}, {"Z_NL", &hist.ZNL}, {"chi", &hist.chi}, {"activation", &hist.activation},
      {"sliding_fraction", &hist.sliding}};
  for (const auto& [name, series] : averaged) {
    const SteadyValue v = steadyAverage(hist, *series, strain0 + s.transient);
    if (v.ok) j.number(name, v.value).number(std::string(name) + "_err", v.error);
    else j.null(name).null(std::string(name) + "_err");
  }
  j.number("alpha", weights.alpha).number("beta", weights.beta);
  j.number("kn_final", dyn.model().kn);
  j.integer("pair_list_builds", dyn.rebuilds()).integer("symbolic_analyses", dyn.analyses());
  j.writeAtomically(dir + "/summary.json");
  const std::string table = timers.table(seconds);
  std::ofstream(dir + "/timing.txt") << table;
  std::printf("%s", table.c_str());
  std::printf("status: %s%s%s\nsteps: %ld, strain %.4g, %.1f steps/s\noutput: %s\n", status.c_str(),
              reason.empty() ? "" : " (", reason.empty() ? "" : (reason + ")").c_str(), step,
              dyn.packing().strain - strain0, step / std::max(seconds, 1e-9), dir.c_str());
  if (status == "completed") return 0;
  if (status == "interrupted") return 130;
  return 2;
}

template int runLoop<3>(const Scene&, Packing, const Model&, const ChiWeights&, const RunOptions&);
template int runLoop<6>(const Scene&, Packing, const Model&, const ChiWeights&, const RunOptions&);

}  // namespace thicket
