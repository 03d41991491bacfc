// thicket sweep: plan the grid, run its points as child processes on a shared thread budget, resume what a
// killed sweep left, record failures and go on; --plan slurm and --collect for clusters.
#include "engine/sweep/sweep.h"

#include <fcntl.h>
#include <sched.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>

#include "engine/core/thread_environment.h"
#include "engine/files/atomic_file.h"
#include "engine/io/h5_repair.h"
#include "engine/files/json.h"
#include "engine/core/errors.h"
#include "engine/core/timing.h"

namespace thicket {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

std::atomic<int> gStop{0};
extern "C" void onSweepSignal(int sig) { gStop = sig; }

int availableCores() {
  cpu_set_t set;
  if (sched_getaffinity(0, sizeof set, &set) == 0) return std::max(1, CPU_COUNT(&set));
  return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

std::string shortKey(const std::string& key) { return key.substr(key.rfind('.') + 1); }


// The base scene every point overrides: the named file, or the inline [scene] written into the sweep
// directory (base.toml).
std::string baseScenePath(const SweepSpec& spec, const std::string& outDir) {
  if (!spec.sceneFile.empty()) return spec.sceneFile;
  const fs::path p = fs::absolute(fs::path(outDir) / "base.toml");
  writeFileAtomically(p.string(), "# the [scene] of " + spec.source + " (written by thicket sweep)\n" + spec.sceneText);
  return p.string();
}

bool finalStatus(const std::string& status) {
  return status != "pending" && status != "started" && status != "interrupted" && status != "crashed";
}

struct Child {
  pid_t pid;
  size_t point;
  Clock::time_point start;
};

class SweepRunner {
 public:
  SweepRunner(const SweepRequest& q, std::vector<SweepPoint> points, std::string base)
      : q_(q), points_(std::move(points)), base_(std::move(base)) {
    const int cores = q.threads > 0 ? q.threads : availableCores();
    jobs_ = std::max(1, q.jobs);
    perPoint_ = std::max(1, cores / jobs_);
    if (jobs_ > cores)  // --threads is the whole sweep's budget, easy to read as each point's
      std::fprintf(stderr, "warning: -j %d on %d cores: the points share cores (1 thread each)%s\n", jobs_, cores,
                   q.threads > 0 ? "; --threads counts the cores of the whole sweep, not of each point" : "");
  }

  // Runs the points not yet final; returns 0 when every point has a final status, 130 when stopped.
  int run(const std::vector<size_t>& which) {
    std::signal(SIGINT, onSweepSignal);
    std::signal(SIGTERM, onSweepSignal);
    std::vector<size_t> todo;
    for (size_t k : which) {
      bool checkpoint = false;
      const std::string st = pointStatus(dir(k), &checkpoint);
      if (finalStatus(st)) ++done_, failed_ += st != "completed";
      else todo.push_back(k);
    }
    total_ = static_cast<long>(which.size());
    std::fprintf(stderr, "sweep: %ld points, %ld already finished, %zu to run, %d at a time, %d thread%s each\n",
                 total_, done_, todo.size(), jobs_, perPoint_, perPoint_ > 1 ? "s" : "");
    size_t next = 0;
    while ((next < todo.size() && !gStop) || !children_.empty()) {
      while (!gStop && next < todo.size() && static_cast<int>(children_.size()) < jobs_) launch(todo[next++]);
      reap();
      progress(todo.size() - next);
    }
    writeSweepSummary(q_.outDir);
    progress(todo.size() - next, true);
    return gStop ? 130 : 0;
  }

 private:
  std::string dir(size_t k) const { return (fs::path(q_.outDir) / points_[k].dir).string(); }

  void launch(size_t k) {
    const std::string d = dir(k);
    fs::create_directories(d);
    bool checkpoint = false;
    const std::string st = pointStatus(d, &checkpoint);
    std::vector<std::string> args = {q_.executable, "run"};
    if (checkpoint) {
      args.insert(args.end(), {"--resume", d});
    } else {
      args.insert(args.end(), {base_, "--out", d});
      if (st != "pending") args.push_back("--overwrite");  // started, but killed before its first checkpoint
      for (const auto& s : points_[k].sets) args.insert(args.end(), {"--set", s});
    }
    args.insert(args.end(), {"--threads", std::to_string(perPoint_), "--solver-threads",
                             std::to_string(std::max(1, q_.solverThreads))});
    fs::remove(fs::path(d) / "sweep_status.json");
    const pid_t parent = getpid();
    const pid_t pid = fork();
    if (pid < 0) throw std::runtime_error("fork failed");
    if (pid == 0) {
      prctl(PR_SET_PDEATHSIG, SIGTERM);  // a killed sweep stops its runs, which checkpoint on SIGTERM
      if (getppid() != parent) _exit(130);
      const int log = open((d + "/run.log").c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
      if (log >= 0) {
        dup2(log, STDOUT_FILENO);
        dup2(log, STDERR_FILENO);
        close(log);
      }
      forgetSettledThreadEnvironment();  // the child settles its own budget from its arguments
      std::vector<char*> argv;
      for (auto& a : args) argv.push_back(a.data());
      argv.push_back(nullptr);
      execv(q_.executable.c_str(), argv.data());
      _exit(127);
    }
    children_.push_back({pid, k, Clock::now()});
  }

  // Collects one finished child if there is one (polling, so progress lines and signals are seen).
  void reap() {
    if (gStop && !forwarded_) {
      forwarded_ = true;
      std::fprintf(stderr, "\nsweep: signal %d: stopping the running points (they checkpoint)\n", gStop.load());
      for (const Child& c : children_) kill(c.pid, SIGTERM);
    }
    int status = 0;
    const pid_t pid = waitpid(-1, &status, WNOHANG);
    if (pid <= 0) {
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
      return;
    }
    auto it = std::find_if(children_.begin(), children_.end(), [&](const Child& c) { return c.pid == pid; });
    if (it == children_.end()) return;
    const size_t k = it->point;
    const double seconds = std::chrono::duration<double>(Clock::now() - it->start).count();
    children_.erase(it);
    const int code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    bool checkpoint = false;
    std::string st = pointStatus(dir(k), &checkpoint);
    if (code == 1 || (code != 0 && code != 2 && code != 130)) {
      st = code == 1 ? "bad_input" : "crashed";
      JsonObject j;
      j.string("status", st).integer("exit_code", code).string("message", lastLine(dir(k) + "/run.log"));
      try {
        j.writeAtomically(dir(k) + "/sweep_status.json");
      } catch (const std::exception& e) {  // the point's own files say the rest
        std::fprintf(stderr, "warning: %s\n", e.what());
      }
    }
    if (finalStatus(st)) {
      ++done_;
      ++finishedHere_;
      secondsHere_ += seconds;
      if (st != "completed") {
        ++failed_;
        std::fprintf(stderr, "\nsweep: point %s: %s\n", points_[k].dir.c_str(), st.c_str());
      }
    }
    writeSweepSummary(q_.outDir);
  }

  static std::string lastLine(const std::string& path) {
    std::ifstream f(path);
    std::string line, last;
    while (std::getline(f, line))
      if (!line.empty()) last = line;
    return last;
  }

  void progress(size_t waiting, bool final = false) {
    const double now = std::chrono::duration<double>(Clock::now() - t0_).count();
    if (!final && now - lastProgress_ < 10) return;
    lastProgress_ = now;
    const double perPoint = finishedHere_ ? secondsHere_ / finishedHere_ : 0;
    const double left = perPoint * (waiting + 0.5 * children_.size()) / jobs_;
    std::fprintf(stderr, "sweep: %ld/%ld done (%ld failed or stopped), %zu running, %zu waiting; elapsed %s%s%s\n",
                 done_, total_, failed_, children_.size(), waiting, humanSeconds(now).c_str(),
                 finishedHere_ ? ", left about " : "", finishedHere_ ? humanSeconds(left).c_str() : "");
  }

  SweepRequest q_;
  std::vector<SweepPoint> points_;
  std::string base_;
  int jobs_ = 1, perPoint_ = 1;
  std::vector<Child> children_;
  long done_ = 0, failed_ = 0, total_ = 0, finishedHere_ = 0;
  double secondsHere_ = 0, lastProgress_ = -100;
  bool forwarded_ = false;
  Clock::time_point t0_ = Clock::now();
};

void writeSlurmScript(const SweepRequest& q, size_t points) {
  const fs::path script = fs::path(q.outDir) / "sweep.slurm";
  const std::string out = fs::absolute(q.outDir).string(), sweep = fs::absolute(q.sweepFile).string();
  std::ofstream f(script);
  f << "#!/bin/bash\n"
    << "# One state point per array task (written by thicket sweep --plan slurm). Submit with\n"
    << "#   sbatch " << script.string() << "\n"
    << "# then merge the finished points with\n"
    << "#   " << q.executable << " sweep --collect " << out << "\n"
    << "#SBATCH --job-name=thicket-sweep\n"
    << "#SBATCH --array=0-" << points - 1 << "\n"
    << "#SBATCH --cpus-per-task=" << std::max(1, q.threads) << "\n"
    << "#SBATCH --output=" << out << "/slurm-%A_%a.log\n"
    << "exec " << q.executable << " sweep " << sweep << " --out " << out
    << " --point \"$SLURM_ARRAY_TASK_ID\" --threads \"${SLURM_CPUS_PER_TASK:-1}\" --solver-threads "
    << std::max(1, q.solverThreads) << "\n";
  if (!f) throw InputError(script.string() + ": cannot write");
  fs::permissions(script, fs::perms::owner_exec | fs::perms::group_exec, fs::perm_options::add);
  std::printf("wrote %s: %zu array tasks; submit with sbatch, then thicket sweep --collect %s\n", script.c_str(), points,
              out.c_str());
}

}  // namespace

std::vector<SweepPoint> sweepPoints(const SweepSpec& spec, const std::string& baseScene) {
  size_t count = 1;
  for (const auto& v : spec.literals) count *= v.size();
  if (count > 100000) throw InputError(spec.source + ": the grid has " + std::to_string(count) + " points (more than 100000)");
  std::vector<SweepPoint> points;
  for (size_t n = 0; n < count; ++n) {
    SweepPoint p;
    p.index = static_cast<long>(n);
    char b[16];
    std::snprintf(b, sizeof b, "p%03zu", n);
    p.dir = b;
    size_t rest = n;
    std::vector<size_t> pick(spec.keys.size());
    for (size_t k = spec.keys.size(); k-- > 0;) {  // the first key varies slowest
      pick[k] = rest % spec.literals[k].size();
      rest /= spec.literals[k].size();
    }
    for (size_t k = 0; k < spec.keys.size(); ++k) {
      p.sets.push_back(spec.keys[k] + "=" + spec.literals[k][pick[k]]);
      p.labels.push_back(spec.labels[k][pick[k]]);
      p.dir += "_" + shortKey(spec.keys[k]) + spec.labels[k][pick[k]];
    }
    try {
      const Scene s = loadScene(baseScene, p.sets);
      p.d = s.dimension;
      p.mu = s.friction.mu;
      p.phi = s.phi;
      p.stress = s.control == Control::kStress ? s.stress : s.rate;
    } catch (const InputError& e) {
      throw InputError(spec.source + ": grid point " + std::to_string(n) + " (" + p.dir + "): " + e.what());
    }
    points.push_back(std::move(p));
  }
  return points;
}

// The points' files left open by a killed run, repaired before the sweep reads or resumes them; a point a
// live run holds is left alone.
static void repairPoints(const std::string& dir) {
  if (!fs::exists(fs::path(dir) / "points.csv")) return;
  std::vector<std::string> keys;
  for (const SweepPoint& p : readPointTable(dir, &keys)) {
    const fs::path d = fs::path(dir) / p.dir;
    if (!fs::exists(d / "rheo.h5")) continue;
    try {
      repairOnTheWay(d.string(), "sweep");
    } catch (const InputError& e) {
      std::fprintf(stderr, "warning: %s\n", e.what());
    }
  }
}

int sweepCommand(const SweepRequest& q) {
  if (!q.collectDir.empty()) {
    if (!q.sweepFile.empty()) throw InputError("thicket sweep --collect DIR takes no sweep file");
    repairPoints(q.collectDir);
    const long rows = writeSweepSummary(q.collectDir);
    std::printf("wrote %s/summary.csv: %ld points\n", q.collectDir.c_str(), rows);
    return 0;
  }
  if (q.sweepFile.empty()) throw InputError("thicket sweep: give a sweep file (or --collect DIR)");
  if (q.jobs < 1) throw InputError("thicket sweep: -j must be at least 1");
  const SweepSpec spec = loadSweep(q.sweepFile);
  SweepRequest r = q;
  if (r.outDir.empty()) r.outDir = fs::path(q.sweepFile).stem().string();
  std::error_code ec;
  const bool created = !fs::exists(r.outDir);
  fs::create_directories(r.outDir, ec);
  if (ec || access(r.outDir.c_str(), W_OK) != 0) throw InputError(r.outDir + ": cannot create or write the sweep directory");
  std::string base;
  std::vector<SweepPoint> points;
  try {
    base = baseScenePath(spec, r.outDir);
    points = sweepPoints(spec, base);
  } catch (const InputError&) {
    if (created) fs::remove_all(r.outDir, ec);  // a refused sweep leaves nothing behind
    throw;
  }
  if (fs::exists(fs::path(r.outDir) / "points.csv")) {
    std::vector<std::string> keys;
    const std::vector<SweepPoint> old = readPointTable(r.outDir, &keys);
    bool same = old.size() == points.size() && keys == spec.keys;
    for (size_t k = 0; same && k < old.size(); ++k) same = old[k].dir == points[k].dir && old[k].sets == points[k].sets;
    if (!same)
      throw InputError(r.outDir + ": holds another sweep's points (points.csv differs); use a new --out directory");
  }
  writePointTable(r.outDir, spec, points);
  if (r.plan == "slurm") {
    writeSlurmScript(r, points.size());
    return 0;
  }
  if (!r.plan.empty()) throw InputError("thicket sweep --plan: unknown plan '" + r.plan + "' (expected slurm)");
  std::vector<size_t> which;
  if (r.point >= 0) {
    if (r.point >= static_cast<long>(points.size()))
      throw InputError("thicket sweep --point " + std::to_string(r.point) + ": the grid has " +
                       std::to_string(points.size()) + " points (0 to " + std::to_string(points.size() - 1) + ")");
    which.push_back(static_cast<size_t>(r.point));
    r.jobs = 1;
  } else {
    for (size_t k = 0; k < points.size(); ++k) which.push_back(k);
  }
  if (r.point < 0) repairPoints(r.outDir);  // an array task touches only its own point (its run repairs it)
  SweepRunner runner(r, points, base);
  const int code = runner.run(which);
  std::printf("wrote %s/summary.csv\n", r.outDir.c_str());
  return code;
}

}  // namespace thicket
