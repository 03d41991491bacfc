// Whole runs through runScene: short frictionless runs in 2D and 3D, the strain-0 evaluation, a physics
// stop that keeps its files, and a regression against stored numbers (tests/data/regression.csv).
#include <gtest/gtest.h>

#include <csignal>
#include <cmath>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <vector>

#include <unistd.h>
#include <sstream>

#include "engine/run/signal_guard.h"
#include "engine/run/step_control.h"
#include "engine/config/config.h"
#include "engine/run/run.h"
#include "engine/io/h5_writer.h"
#include "h5_read.h"
#include "test_data.h"

using namespace thicket;
namespace fs = std::filesystem;

namespace {

// The run directories of this process, removed at exit when every test passed (kept to look at otherwise).
struct RunDirs {
  std::vector<fs::path> made;
  ~RunDirs() {
    if (!::testing::UnitTest::GetInstance()->Passed()) return;
    std::error_code ec;
    for (const fs::path& d : made) fs::remove_all(d, ec);
  }
};
RunDirs runDirs;

std::string freshDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("thicket_run_" + std::to_string(getpid()) + "_" + name);
  fs::remove_all(d);
  runDirs.made.push_back(d);
  return d.string();
}

int run(const std::vector<std::string>& sets, const std::string& dir) {
  RunOptions o;
  o.outDir = dir;
  o.threads = 2;
  return runScene(sceneFromOverrides(sets), o);
}

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

double jsonNumber(const std::string& json, const std::string& key) {
  const auto p = json.find("\"" + key + "\": ");
  return p == std::string::npos ? NAN : std::stod(json.substr(p + key.size() + 4));
}

}  // namespace

TEST(Run, ShortFrictionless2DAnd3D) {
  for (int d : {2, 3}) {
    const std::string dir = freshDir("short" + std::to_string(d));
    const std::vector<std::string> sets = {"system.dimension=" + std::to_string(d), "system.n=150",
                                           std::string("system.phi=") + (d == 2 ? "0.76" : "0.50"),
                                           "flow.stress=5", "run.strain_end=0.3", "output.progress_seconds=0",
                                           "contact.mu=0"};
    ASSERT_EQ(run(sets, dir), 0);
    const std::string summary = slurp(dir + "/summary.json");
    EXPECT_NE(summary.find("\"status\": \"completed\""), std::string::npos) << summary;
    const auto overlap = fixture::readSeries(dir + "/rheo.h5", "/observables/max_overlap/value");
    const auto strain = fixture::readSeries(dir + "/rheo.h5", "/observables/strain/value");
    ASSERT_GE(strain.size(), 30u);
    EXPECT_EQ(strain.front(), 0.0);
    EXPECT_NEAR(strain.back(), 0.3, 1e-9);
    EXPECT_LT(*std::max_element(overlap.begin(), overlap.end()), 0.05);
    const auto eta = fixture::readSeries(dir + "/rheo.h5", "/observables/viscosity/value");
    for (double e : eta) EXPECT_GT(e, 1.0);
    EXPECT_TRUE(fs::exists(dir + "/scene.resolved.toml"));
  }
}

// Critical load model: at sigma = 100 sigma0 the suspension is much more viscous than at sigma0, overlaps stay
// small with the default stiffness, and both runs complete (2D and 3D). 2D at phi = 0.76 (eta_r 63 -> 347):
// at 0.78, with nearly every contact frictional at sigma = 100, the N = 150 run sits at the jamming edge: it
// jams within 0.25 strain or not depending on round-off (the nested-dissection ordering changed the outcome).
TEST(Run, CriticalLoadThickens2DAnd3D) {
  for (int d : {2, 3}) {
    double eta[2];
    for (int k = 0; k < 2; ++k) {
      const std::string stress = k == 0 ? "1" : "100";
      const std::string dir = freshDir("clm" + std::to_string(d) + "_" + stress);
      const std::vector<std::string> sets = {"system.dimension=" + std::to_string(d),
                                             d == 2 ? "system.n=150" : "system.n=120",
                                             d == 2 ? "system.phi=0.76" : "system.phi=0.55", "contact.mu=1",
                                             "flow.stress=" + stress, d == 2 ? "run.strain_end=0.25" : "run.strain_end=0.3",
                                             "output.progress_seconds=0",
                                             // stiffer than the default (53.05): from a fresh packing its
                                             // frictional network builds up within these short runs
                                             "contact.kn=200"};
      ASSERT_EQ(run(sets, dir), 0) << d << "D stress " << stress;
      EXPECT_NE(slurp(dir + "/summary.json").find("\"status\": \"completed\""), std::string::npos);
      const auto overlap = fixture::readSeries(dir + "/rheo.h5", "/observables/max_overlap/value");
      EXPECT_LT(*std::max_element(overlap.begin(), overlap.end()), 0.05);
      const auto strain = fixture::readSeries(dir + "/rheo.h5", "/observables/strain/value");
      const auto time = fixture::readSeries(dir + "/rheo.h5", "/observables/strain/time");
      const std::size_t from = strain.size() / 2;  // time-averaged rate over the second half
      eta[k] = std::stod(stress) * (time.back() - time[from]) / (strain.back() - strain[from]);
    }
    EXPECT_GT(eta[1], 4 * eta[0]) << d << "D: eta_r(1) = " << eta[0] << ", eta_r(100) = " << eta[1];
  }
}

TEST(Run, StrainEndZeroEvaluatesTheInitialStateOnce) {
  const std::string dir = freshDir("zero");
  ASSERT_EQ(run({"system.n=100", "system.phi=0.7", "run.strain_end=0", "output.progress_seconds=0"}, dir), 0);
  const auto strain = fixture::readSeries(dir + "/rheo.h5", "/observables/strain/value");
  ASSERT_EQ(strain.size(), 1u);
  EXPECT_EQ(strain[0], 0.0);
  EXPECT_EQ(jsonNumber(slurp(dir + "/summary.json"), "steps"), 0);
}

// solver.linear = "auto" resolves to conjugate gradients in 3D, to
// Cholesky in 2D; the choice is written into scene.resolved.toml and the evaluation counts follow it. The
// ordering, supernode relax and pair skin resolve per dimension too.
TEST(Run, AutoSolverIsConjugateGradientsIn3DAndCholeskyIn2D) {
  struct Case {
    const char* dimension;
    const char* expect;
  };
  for (const Case& c : {Case{"system.dimension=3", "linear = 'cg'"}, Case{"system.dimension=2", "linear = 'cholesky'"}}) {
    const std::string dir = freshDir("auto_solver");
    ASSERT_EQ(run({c.dimension, "system.n=300", "system.phi=0.5", "run.strain_end=0", "output.progress_seconds=0"}, dir), 0);
    const std::string resolved = slurp(dir + "/scene.resolved.toml");
    EXPECT_NE(resolved.find(c.expect), std::string::npos) << c.dimension;
    // the dimension's solver defaults (bench/README.md, "sixth pass"): 2D nested dissection, relax 1.5,
    // skin 0.2; 3D CHOLMOD's default ordering, relax 1, skin 0.1
    const bool twoD = std::string(c.dimension) == "system.dimension=2";
    EXPECT_NE(resolved.find(twoD ? "ordering = 'nesdis'" : "ordering = 'default'"), std::string::npos) << resolved;
    EXPECT_NE(resolved.find(twoD ? "supernode_relax = 1.5" : "supernode_relax = 1.0"), std::string::npos) << resolved;
    EXPECT_NE(resolved.find(twoD ? "pair_skin = 0.2" : "pair_skin = 0.1"), std::string::npos) << resolved;
    const std::string summary = slurp(dir + "/summary.json");
    const bool cg = std::string(c.expect) == "linear = 'cg'";
    EXPECT_EQ(jsonNumber(summary, "pcg_solves") > 0, cg) << summary;
    EXPECT_EQ(jsonNumber(summary, "factorisations") > 0, !cg) << summary;
  }
}

TEST(Run, OverlapBeyondTheLimitStopsWithStatusTwoAndKeepsTheFiles) {
  const std::string dir = freshDir("overlap");
  const int code = run({"system.n=150", "system.phi=0.78", "flow.stress=50", "contact.kn=20", "run.strain_end=2",
                        "run.overlap_limit=0.02", "output.progress_seconds=0", "contact.kn_scaling=none"},
                       dir);
  EXPECT_EQ(code, 2);
  const std::string summary = slurp(dir + "/summary.json");
  EXPECT_NE(summary.find("\"status\": \"overlap\""), std::string::npos) << summary;
  EXPECT_NE(summary.find("beyond run.overlap_limit"), std::string::npos);
  EXPECT_GE(fixture::readSeries(dir + "/rheo.h5", "/observables/strain/value").size(), 1u);
}

// Stored numbers from this engine on fixed inputs: a change in the physics shows up here.
// Format: name, overrides, eta_r of the last record, relative tolerance.
TEST(Run, RegressionAgainstStoredNumbers) {
  std::ifstream in(fixture::dataDir() + "/regression.csv");
  ASSERT_TRUE(in);
  std::string line;
  int checked = 0;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::stringstream row(line);
    std::string name, sets, value, tol;
    std::getline(row, name, ',');
    std::getline(row, sets, ',');
    std::getline(row, value, ',');
    std::getline(row, tol, ',');
    std::vector<std::string> overrides = {"system.configuration=" + fixture::dataDir() +
                                              "/lfdem_regression/D3N200VF0.45Bidi1.4_0.5Cubic_1.dat",
                                          "system.n=200", "system.phi=0.45", "system.dimension=3",
                                          "run.strain_end=0", "output.progress_seconds=0"};
    std::stringstream ss(sets);
    for (std::string kv; ss >> kv;) overrides.push_back(kv);
    const std::string dir = freshDir("regression_" + name);
    ASSERT_EQ(run(overrides, dir), 0) << name;
    const auto eta = fixture::readSeries(dir + "/rheo.h5", "/observables/viscosity/value");
    ASSERT_GE(eta.size(), 1u);
    EXPECT_NEAR(eta.back(), std::stod(value), std::stod(tol) * std::stod(value)) << name;
    ++checked;
  }
  EXPECT_GE(checked, 3);
}

// The step rule (docs/physics.md §4.7, §7): disp_max over the largest speed, strain per step at most disp_max,
// run.dt_max, the landing on the next output strain; under stress control a non-positive rate divides
// disp_max by 1.1 down to a tenth of the scene's and a positive one restores it, without ever stopping the run;
// a step below run.dt_min stops it; with implicit springs the step never exceeds the one the springs were
// linearised over, nor (run.step_cap) disp_max over the mean rate or 1e4 contact times.
TEST(StepControl, AdaptiveStepNegativeRatesCollapseLandingAndSprings) {
  EXPECT_DOUBLE_EQ(adaptiveStep(1e-3, 2.0, 0.5, 0.1), 5e-4);     // the speed sets it
  EXPECT_DOUBLE_EQ(adaptiveStep(1e-3, 0.1, 0.0, 10.0), 1e-4);    // strain per step at most disp_max
  EXPECT_DOUBLE_EQ(adaptiveStep(1e-3, 0.0, 0.0, 0.0), 1e-3);     // nothing moves
  Scene s = sceneFromOverrides({"contact.springs=\"explicit\""});
  LoopState L;
  L.dispMax = L.sceneDispMax = 1e-3;
  const StepControl control(s);
  StepChoice c = control.choose(L, {1.0, 2.0, 0.0, 0.0, 0.0, 1.0, 1e3});
  ASSERT_TRUE(c.ok);
  EXPECT_DOUBLE_EQ(c.dt, 5e-4);
  c = control.choose(L, {1.0, 2.0, 0.0, 0.0, 0.9998, 1.0, 1e3});  // lands on the output strain 1.0
  EXPECT_NEAR(c.dt, 2e-4, 1e-15);
  // 200 negative evaluations in a row at the same time: disp_max falls to its floor, the run goes on
  double negativeTime = 0;
  for (int k = 0; k < 200; ++k) {
    c = control.choose(L, {-1.0, 2.0, 0.0, 0.0, 0.0, 1.0, 1e3});
    ASSERT_TRUE(c.ok) << k << ": " << c.reason;
    negativeTime += std::max(1e-3 * std::pow(1.1, -(k + 1)), 1e-4) / 2;
  }
  EXPECT_DOUBLE_EQ(L.dispMax, 1e-4);
  EXPECT_EQ(L.watch.negativeEvaluations, 200);
  EXPECT_NEAR(L.watch.negativeTime, negativeTime, 1e-15);
  c = control.choose(L, {1.0, 2.0, 0.0, 0.0, 0.0, 1.0, 1e3});  // positive again: the scene's step is back
  EXPECT_DOUBLE_EQ(L.dispMax, 1e-3);
  EXPECT_DOUBLE_EQ(c.dt, 5e-4);
  Scene tiny = sceneFromOverrides({"run.dt_min=1e-3"});
  LoopState M;
  M.dispMax = M.sceneDispMax = 1e-3;
  c = StepControl(tiny).choose(M, {1.0, 10.0, 0.0, 0.0, 0.0, 1.0, 1e3});
  EXPECT_FALSE(c.ok);
  EXPECT_EQ(c.stop, RunStatus::kTimestepCollapse);
  Scene springs = sceneFromOverrides({"contact.springs=\"implicit\"", "run.dt_max=1e-2"});
  LoopState P;
  P.dispMax = P.sceneDispMax = 1e-3;
  const StepControl implicitControl(springs);
  c = implicitControl.choose(P, {0.01, 0.5, 0.0, 0.0, 0.0, 10.0, 1e3});  // first step: linearised over nothing yet
  EXPECT_DOUBLE_EQ(c.dt, 2e-3);
  EXPECT_DOUBLE_EQ(P.springDt, 2e-3);
  c = implicitControl.choose(P, {0.01, 0.1, 0.0, 0.0, 0.0, 10.0, 1e3});  // the rule allows 1e-2, the springs 2e-3
  EXPECT_DOUBLE_EQ(c.dt, 2e-3);
  EXPECT_DOUBLE_EQ(P.springDt, 1e-2);
  // a slow spell: speeds and rate near zero would make the step huge; the cap holds it at disp_max over the
  // mean rate (strain 1 over time 10: 1e-2), then at 1e4 contact times (kn = 1e7: 1e-3)
  Scene slow = sceneFromOverrides({"contact.springs=\"implicit\""});
  LoopState S;
  S.dispMax = S.sceneDispMax = 1e-3;
  const StepControl slowControl(slow);
  ASSERT_TRUE(slowControl.choose(S, {0.1, 1.0, 0.0, 0.0, 0.0, 10.0, 1e3}).ok);
  c = slowControl.choose(S, {1e-12, 1e-15, 0.0, 10.0, 1.0, 10.0, 1e3});
  ASSERT_TRUE(c.ok) << c.reason;
  EXPECT_DOUBLE_EQ(S.springDt, 1e-2);
  c = slowControl.choose(S, {1e-12, 1e-15, 0.0, 10.0, 1.0, 10.0, 1e7});
  EXPECT_DOUBLE_EQ(S.springDt, 1e-3);
  Scene uncapped = sceneFromOverrides({"contact.springs=\"implicit\"", "run.step_cap=false"});
  LoopState U = S;
  c = StepControl(uncapped).choose(U, {1e-12, 1e-15, 0.0, 10.0, 1.0, 10.0, 1e7});
  EXPECT_DOUBLE_EQ(U.springDt, 1e-3 / 1e-12);  // the adaptive rule alone
}

// The stopped-flow rule (docs/physics.md §7) on synthetic strain histories: a steady flow, one with
// negative-rate excursions and a slow spell all pass; a flow whose strain stops advancing is stopped within
// twice the time it had flowed; a flow that never advanced stops after two shortest windows.
TEST(StoppedFlowRule, PassesExcursionsAndSlowSpellsAndStopsAStoppedFlow) {
  const StoppedFlowRule rule(1.0);
  auto runUntilStopped = [&](auto strainOf, double tEnd, double dt) {
    FlowWatch w;
    for (double t = 0; t <= tEnd; t += dt) {
      rule.add(w, t, strainOf(t));
      if (rule.verdict(w).stopped) return t;
    }
    return -1.0;
  };
  EXPECT_LT(runUntilStopped([](double t) { return 0.02 * t; }, 1000, 0.05), 0);  // steady
  // a rate of 0.02 with excursions to -0.005 a fifth of the time, spells shorter than the shortest window
  EXPECT_LT(runUntilStopped([](double t) { return 0.02 * t + 0.008 * std::sin(M_PI * t); }, 1000, 0.01), 0);
  // a slow spell at a tenth of the rate over 40 time units (0.8 strain at the mean rate)
  EXPECT_LT(runUntilStopped([](double t) { return t < 100 ? 0.02 * t : t < 140 ? 2 + 0.002 * (t - 100) : 2.08 + 0.02 * (t - 140); },
                            1000, 0.05),
            0);
  // a flow that creeps to strain 0.03 with time constant 1: stopped once the second half of its time
  // advanced 1 % of the first, exp(-t/2) = 0.01 at t = 9.2
  const double stop = runUntilStopped([](double t) { return 0.03 * (1 - std::exp(-t)); }, 100, 0.01);
  EXPECT_NEAR(stop, 2 * std::log(100.0), 0.05);
  // a long flow that stops at strain 50 (time 2500): stopped within the time the mean flow takes for one strain
  const double late = runUntilStopped([](double t) { return 0.02 * std::min(t, 2500.0); }, 1e4, 0.05);
  EXPECT_GT(late, 2500.0);
  EXPECT_LT(late, 2500.0 + 1.0 / 0.02 + 1);
  // never advanced (creeps backward): stopped after two shortest windows
  const double never = runUntilStopped([](double t) { return -1e-4 * t; }, 10, 0.01);
  EXPECT_NEAR(never, 2.0, 0.011);
  // the memory stays small
  FlowWatch w;
  for (double t = 0; t < 1e4; t += 0.01) rule.add(w, t, 0.02 * t);
  EXPECT_LT(w.time.size(), 3u * StoppedFlowRule::kSamples);
  EXPECT_DOUBLE_EQ(w.time.front(), 0.0);
}

// A run puts back the SIGINT and SIGTERM handlers the process had before it.
TEST(SignalGuard, RestoresTheHandlersItReplaced) {
  struct sigaction mine {};
  mine.sa_handler = SIG_IGN;
  sigemptyset(&mine.sa_mask);
  struct sigaction before {};
  sigaction(SIGTERM, &mine, &before);
  {
    const SignalGuard guard;
    struct sigaction during {};
    sigaction(SIGTERM, nullptr, &during);
    EXPECT_NE(during.sa_handler, SIG_IGN);
    raise(SIGTERM);
    EXPECT_EQ(SignalGuard::signal(), SIGTERM);
  }
  struct sigaction after {};
  sigaction(SIGTERM, nullptr, &after);
  EXPECT_EQ(after.sa_handler, SIG_IGN);
  sigaction(SIGTERM, &before, nullptr);
}

// A run started by a thicket that streamed fewer observables resumes: the streams it lacks are NaN for the
// records before the resume, the others keep their values.
TEST(Run, ResumedStreamGainsTheObservablesItLacked) {
  const std::string path = (std::filesystem::temp_directory_path() / ("thicket_resume_" + std::to_string(getpid()) + ".h5")).string();
  const std::vector<SeriesInfo> older = {{"strain", "1", "shear strain"}, {"viscosity", "eta0", "eta_r"}};
  {
    ObservableWriter w(path, older, "[run]\n", "test");
    w.append(0, 0.0, {0.0, 10.0});
    w.append(5, 0.5, {0.1, 11.0});
    w.flush();
  }
  std::vector<SeriesInfo> newer = older;
  newer.push_back({"stress_repulsion", "sigma0", "a stream added later"});
  {
    auto w = ObservableWriter::resume(path, newer, "[run]\n", "test", 2);
    w->append(9, 0.9, {0.2, 12.0, 3.0});
    w->flush();
  }
  EXPECT_EQ(fixture::readSeries(path, "/observables/viscosity/value"), (std::vector<double>{10.0, 11.0, 12.0}));
  const std::vector<double> added = fixture::readSeries(path, "/observables/stress_repulsion/value");
  ASSERT_EQ(added.size(), 3u);
  EXPECT_TRUE(std::isnan(added[0]) && std::isnan(added[1]));
  EXPECT_EQ(added[2], 3.0);
  std::filesystem::remove(path);
}
