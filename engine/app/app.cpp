// The command line (the doorway to CLI11): run, init, --version.
#include <CLI/CLI.hpp>
#include <tbb/version.h>

#include <dlfcn.h>

#include <cstdio>
#include <filesystem>
#include <functional>
#include <memory>
#include <iostream>
#include <sstream>

#include "engine/run/loop_state.h"
#include "engine/linalg/allocator.h"
#include "engine/core/parallel.h"
#include "engine/app/commands.h"
#include "engine/sweep/sweep.h"
#include "engine/config/config.h"
#include "engine/run/run_loop.h"
#include "engine/io/h5_repair.h"
#include "engine/io/h5_writer.h"
#include "engine/packing/packing_generator.h"
#include "engine/files/packing_io.h"
#include "engine/run/records.h"
#include "engine/run/run.h"
#include "engine/linalg/solver.h"
#include "engine/app/threads.h"
#include "engine/app/version.h"

namespace thicket {

// The BLAS library the process actually resolved (Debian's libblas.so.3 is an alternative), via dladdr.
std::string blasLibrary() {
  void* sym = dlsym(RTLD_DEFAULT, "dgemm_");
  Dl_info info;
  std::string name = sym && dladdr(sym, &info) && info.dli_fname ? info.dli_fname : "not resolved";
  using Config = char* (*)();
  if (auto cfg = reinterpret_cast<Config>(dlsym(RTLD_DEFAULT, "openblas_get_config"))) name += " (" + std::string(cfg()) + ")";
  return name;
}

std::string versionText() {
  return std::string("thicket ") + kVersion + " (git " + kGitRevision + ")\n" + "TBB " + TBB_VERSION_STRING +
         "\n" + cholmodVersion() + "\n" + hdf5Version() + "\nBLAS: " + blasLibrary() + ", threads " +
         (std::getenv("OPENBLAS_NUM_THREADS") ? std::getenv("OPENBLAS_NUM_THREADS") : "unset") + "\n";
}

// thicket run --resume DIR: the scene is DIR/scene.resolved.toml (plus --set, e.g. a longer run.strain_end),
// which must match the one the checkpoint was written under. A run stopped before its first checkpoint is
// started over in DIR from that scene, and says so (docs/commands.md).
int resumeRun(const std::string& dir, const std::vector<std::string>& sets, const std::string& outDir,
              const std::string& scenePath, RunOptions o) {
  if (!outDir.empty() || !scenePath.empty())
    throw InputError("thicket run --resume DIR takes neither a scene file nor --out: it continues DIR");
  Scene scene = loadScene(dir + "/scene.resolved.toml", sets);
  if (!repairOnTheWay(dir, "run --resume"))
    throw InputError(dir + ": another thicket process is writing this run directory");
  if (!std::filesystem::exists(dir + "/checkpoint.h5")) {
    std::fprintf(stderr,
                 "run --resume: %s has no checkpoint.h5 (the run stopped before its first one; output.checkpoint_minutes "
                 "= %g): starting it over from %s/scene.resolved.toml\n",
                 dir.c_str(), scene.checkpoint_minutes, dir.c_str());
    o.outDir = dir;
    o.overwrite = true;
    return runScene(scene, o);
  }
  const Checkpoint c = readCheckpoint(dir + "/checkpoint.h5");
  const std::string key = checkpointSceneKey(scene);
  if (!checkpointSceneMatches(c.scene, scene)) {
    std::istringstream a(key), b(c.scene);
    std::string la, lb;
    while (std::getline(a, la) && std::getline(b, lb) && la == lb) {}
    throw InputError(dir + "/checkpoint.h5: written under another scene (scene '" + la + "', checkpoint '" + lb + "')");
  }
  if (c.dyn.packing.size() != scene.n || c.dyn.packing.dimension != scene.dimension)
    throw InputError(dir + "/checkpoint.h5: its particles do not match the scene");
  o.outDir = dir;
  o.resume = &c;
  return runScene(scene, o);
}

// thicket streams: every streamed observable as a Markdown table (docs/outputs.md holds this output).
int streamsCommand() {
  auto table = [](const char* file, const std::vector<SeriesInfo>& series) {
    std::printf("| %s: `/observables/NAME` | unit | what |\n|---|---|---|\n", file);
    for (const SeriesInfo& s : series) std::printf("| `%s` | %s | %s |\n", s.name.c_str(), s.unit.c_str(), s.description.c_str());
  };
  table("rheo.h5", observableInfos());
  std::printf("\n");
  table("rigidity.h5", rigidityInfos());
  return 0;
}

// thicket repair DIR: says, file by file, what it found and what it did.
int repairCommand(const std::string& dir) {
  for (const RepairedFile& f : repairRunDirectory(dir)) {
    const char* what = f.state == Hdf5FileState::kClean      ? "closed cleanly, nothing to do"
                       : f.state == Hdf5FileState::kRepaired ? "left open by a killed writer: repaired, its flushed records kept"
                                                             : "not there";
    std::printf("%s/%s: %s\n", dir.c_str(), f.name.c_str(), what);
  }
  return 0;
}

// Each subcommand: its options on the command line, and what it does once they are parsed.
using Action = std::function<int()>;
struct Subcommand {
  CLI::App* cli;
  Action act;
};

Subcommand runSubcommand(CLI::App& app, const ThreadBudget& budget) {
  struct Args {
    std::string scenePath, outDir, resumeDir;
    std::vector<std::string> sets;
    int threads = 0, solverThreads = 1;
    long seed = -1;
    bool overwrite = false;
  };
  auto a = std::make_shared<Args>();
  auto* c = app.add_subcommand("run", "one simulation from a scene file");
  c->add_option("scene", a->scenePath, "scene file (TOML)");
  c->add_option("--resume", a->resumeDir, "continue the run in DIR from its checkpoint.h5, appending to its files");
  c->add_option("--set", a->sets, "override a scene key, e.g. --set contact.kn=5000")->take_all();
  c->add_option("--out", a->outDir, "output directory (default: the scene file's name)");
  c->add_option("--threads", a->threads, "threads for the TBB kernels (default: all cores)");
  c->add_option("--solver-threads", a->solverThreads, "threads for CHOLMOD's OpenMP and BLAS (default 1)");
  c->add_option("--seed", a->seed, "seed of the generated packing (overrides system.seed)");
  c->add_flag("--overwrite", a->overwrite, "replace an earlier run in the output directory");
  return {c, [a, budget] {
            if (a->seed >= 0) a->sets.push_back("system.seed=" + std::to_string(a->seed));
            RunOptions o;
            o.threads = budget.kernels;
            o.solverThreads = budget.solver;
            o.version = std::string(kVersion) + " (git " + kGitRevision + ")";
            o.overwrite = a->overwrite;
            if (!a->resumeDir.empty()) return resumeRun(a->resumeDir, a->sets, a->outDir, a->scenePath, o);
            if (a->scenePath.empty()) throw InputError("thicket run: give a scene file, or --resume DIR");
            Scene scene = loadScene(a->scenePath, a->sets);
            o.outDir = a->outDir.empty() ? std::filesystem::path(a->scenePath).stem().string() : a->outDir;
            return runScene(scene, o);
          }};
}

Subcommand initSubcommand(CLI::App& app) {
  struct Args {
    PackingRequest q;
    std::string out, format = "lfdem";
    double numberFraction = -1;
    int threads = 0;
  };
  auto a = std::make_shared<Args>();
  auto* c = app.add_subcommand("init", "write a random non-overlapping bidisperse packing");
  c->add_option("--dimension,-d", a->q.dimension, "2 (monolayer, x-z plane) or 3")->default_val(2);
  c->add_option("--n,-n", a->q.n, "number of particles")->default_val(500);
  c->add_option("--phi", a->q.phi, "area (2D) or volume (3D) fraction")->default_val(0.78);
  c->add_option("--size-ratio", a->q.sizeRatio, "radius ratio of large to small")->default_val(1.4);
  c->add_option("--number-fraction", a->numberFraction,
                "number fraction of large particles (default: equal area/volume fractions)");
  c->add_option("--seed", a->q.seed, "random seed")->default_val(1);
  c->add_option("--out,-o", a->out, "output file")->required();
  c->add_option("--format", a->format, "lfdem (LF_DEM text) or thicket")
      ->check(CLI::IsMember({"lfdem", "thicket"}))->default_val("lfdem");
  c->add_option("--threads", a->threads, "threads");
  return {c, [a] {
            PackingRequest& q = a->q;
            if (a->numberFraction >= 0) {
              q.numberMixing = true;
              q.numberFractionLarge = a->numberFraction;
            }
            const Packing p = generatePacking(q);
            if (a->format == "lfdem") writeLfdemPacking(p, a->out); else writeThicketPacking(p, a->out);
            std::printf("wrote %s: %dD, N = %d (%d large), phi = %.4f, box %.4f x %.4f x %.4f\n", a->out.c_str(),
                        p.dimension, p.size(), largeCount(q), p.fraction(), p.box.lx, p.box.ly, p.box.lz);
            return 0;
          }};
}

Subcommand rigiditySubcommand(CLI::App& app) {
  auto rq = std::make_shared<RigidityRequest>();
  auto* c = app.add_subcommand("rigidity", "the (3,3) pebble game on a 2D contact list; prints JSON");
  c->add_option("file", rq->path, "contact list: a traj.h5, or a RigidLibrary lattice or simulation file")->required();
  c->add_option("--format", rq->format, "rigidlibrary-lattice, rigidlibrary-sim or traj-h5 (default: from the file)")
      ->check(CLI::IsMember({"rigidlibrary-lattice", "rigidlibrary-sim", "traj-h5"}));
  c->add_option("--snapshot", rq->snapshot, "traj.h5: the snapshot (negative counts from the end; default -1, the last)");
  c->add_option("--particles", rq->particles, "number of disks (default: the largest index + 1)");
  c->add_flag("--members", rq->members, "also list the disks of each cluster");
  c->add_option("--labels", rq->labels, "traj.h5: the contact labels, law or lfdem_output (the friction law from the "
                                        "scene.resolved.toml beside it)")
      ->check(CLI::IsMember({"law", "lfdem_output"}));
  c->add_flag("--contacts", rq->contacts, "also list the frictional contacts played: i, j, state");
  return {c, [rq] { return rigidityCommand(*rq); }};
}

Subcommand sweepSubcommand(CLI::App& app, const char* argv0) {
  auto sq = std::make_shared<SweepRequest>();
  auto* c = app.add_subcommand("sweep", "run a grid of state points, several at once; writes summary.csv");
  c->add_option("sweep", sq->sweepFile, "sweep file (TOML: [scene] and [grid])");
  c->add_option("-j,--jobs", sq->jobs, "points run at once (default 1)");
  c->add_option("--out", sq->outDir, "sweep directory (default: the sweep file's name)");
  c->add_option("--threads", sq->threads, "cores shared by the points (default: all); each point gets threads/jobs");
  c->add_option("--plan", sq->plan, "slurm: write DIR/sweep.slurm (a job array, one point per task) instead of running");
  c->add_option("--point", sq->point, "run only this point (what a Slurm array task does)");
  c->add_option("--collect", sq->collectDir, "merge the finished points of DIR into DIR/summary.csv");
  c->add_option("--solver-threads", sq->solverThreads, "threads for CHOLMOD and BLAS in each point (default 1)");
  const std::string self = argv0;
  return {c, [sq, self] {
            std::error_code ec;
            sq->executable = std::filesystem::read_symlink("/proc/self/exe", ec).string();
            if (ec) sq->executable = self;
            return sweepCommand(*sq);
          }};
}

Subcommand fitSubcommand(CLI::App& app) {
  auto fq = std::make_shared<FitRequest>();
  auto* c = app.add_subcommand("fit", "the collapse fit of a sweep's summary.csv; writes fit.json and landscape.h5");
  c->add_option("summary", fq->summary, "summary.csv (columns d, mu, eta_r, Z_L, Z_NL; others ignored)")->required();
  c->add_option("--out", fq->outDir, "output directory (default: the summary's)");
  c->add_option("--grid", fq->grid, "grid points per axis (default 101)");
  c->add_option("--alpha-min", fq->alphaLo, "alpha range (default 1/(2d) - 0.05 to 1/(2d) + 0.05)");
  c->add_option("--alpha-max", fq->alphaHi);
  c->add_option("--beta-min", fq->betaLo, "beta range (default 1/(2d) - 0.03 to 1/(d+1) + 0.03)");
  c->add_option("--beta-max", fq->betaHi);
  c->add_option("--best-fraction", fq->bestFraction, "T = the loss spread of this best fraction of the grid (default 0.05)");
  c->add_option("--tail-quantile", fq->tailQuantile, "the diverging tail: log10 eta_r above this quantile per mu (default 0.9)");
  c->add_option("--tail-min-points", fq->tailMinPoints, "the diverging tail holds at least this many points per mu (default 3)");
  c->add_option("--status", fq->statusFilter, "use rows with this status only (default completed; \"\": all)");
  c->add_option("--restarts", fq->restarts, "restarts of the second-layer Nelder-Mead (default 8)");
  c->add_option("--seed", fq->seed, "seed of the restarts (default 1)");
  return {c, [fq] { return fitCommand(*fq); }};
}

Subcommand analyzeSubcommand(CLI::App& app) {
  auto aq = std::make_shared<AnalyzeRequest>();
  auto* c = app.add_subcommand("analyze", "the analyzer on a finished run (thicket or LF_DEM); writes rheo.h5 and summary.json");
  c->add_option("path", aq->path, "a thicket run directory, or an LF_DEM output (directory or data_ file)")->required();
  c->add_option("--out", aq->outDir, "output directory (default: PATH/analysis; LF_DEM: analysis_<run> beside it)");
  c->add_option("--set", aq->sets, "an analysis setting, e.g. --set analysis.z_average=\"all\"")->take_all();
  return {c, [aq] {
            aq->version = std::string(kVersion) + " (git " + kGitRevision + ")";
            return analyzeCommand(*aq);
          }};
}

Subcommand streamsSubcommand(CLI::App& app) {
  auto* c = app.add_subcommand("streams", "list every streamed observable of rheo.h5 and rigidity.h5 (a Markdown table)");
  return {c, [] { return streamsCommand(); }};
}

Subcommand repairSubcommand(CLI::App& app) {
  auto dir = std::make_shared<std::string>();
  auto* c = app.add_subcommand("repair", "make the HDF5 files of a killed run open in every reader (h5py, h5dump, HDFView)");
  c->add_option("dir", *dir, "a run directory")->required();
  return {c, [dir] { return repairCommand(*dir); }};
}

int appMain(int argc, char** argv) {
  const ThreadBudget budget = settleThreadEnvironment(argc, argv);
  hdf5NoCleanupAtExit();
  keepFreedMemory();
  CLI::App app{"thicket: task-parallel LF-DEM for dense suspensions under shear"};
  app.require_subcommand(0, 1);
  bool version = false;
  app.add_flag("--version", version, "version, git revision and library versions");
  const std::vector<Subcommand> commands = {runSubcommand(app, budget), initSubcommand(app), rigiditySubcommand(app),
                                            sweepSubcommand(app, argv[0]), fitSubcommand(app), analyzeSubcommand(app),
                                            streamsSubcommand(app), repairSubcommand(app)};
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 1;
  }
  if (version) {
    std::cout << versionText();
    return 0;
  }
  const ThreadLimit limit(budget.kernels);
  try {
    for (const Subcommand& c : commands)
      if (*c.cli) return c.act();
    std::cout << app.help();
    return 0;
  } catch (const InputError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 3;
  }
}

}  // namespace thicket
