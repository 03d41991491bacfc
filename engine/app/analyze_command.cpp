// thicket analyze PATH: which kind of run PATH is, the settings analyze accepts, and where it writes; the
// analysis itself is engine/run/analyze_run (docs/outputs.md, docs/commands.md).
#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "engine/app/commands.h"
#include "engine/config/config.h"
#include "engine/core/errors.h"
#include "engine/io/h5_repair.h"
#include "engine/io/lfdem_output.h"
#include "engine/run/analyze_run.h"

namespace fs = std::filesystem;

namespace thicket {
namespace {

// The keys analyze takes: the analysis section, the transient, and (LF_DEM runs) mu.
void checkSets(const std::vector<std::string>& sets, bool lfdem) {
  for (const std::string& s : sets) {
    const std::string key = s.substr(0, s.find('='));
    if (key.rfind("analysis.", 0) == 0 || key == "run.transient" || (lfdem && key == "contact.mu")) continue;
    throw InputError("thicket analyze --set " + s + ": analyze takes analysis.* keys and run.transient" +
                     (lfdem ? " (and contact.mu for an LF_DEM run)" : "") + ", not '" + key + "'");
  }
}

std::string asLiteral(double v) {
  char b[64];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

}  // namespace

int analyzeCommand(const AnalyzeRequest& q) {
  std::error_code ec;
  const fs::path path = q.path;
  if (!fs::exists(path, ec)) throw InputError(q.path + ": no such file or directory");
  const bool thicketRun = fs::is_directory(path, ec) && fs::exists(path / "rheo.h5", ec);
  if (thicketRun) {
    checkSets(q.sets, false);
    const std::string out = q.outDir.empty() ? (path / "analysis").string() : q.outDir;
    if (fs::exists(out, ec) && fs::equivalent(out, path, ec))
      throw InputError(out + ": is the run directory itself; analyze writes beside it (--out another directory)");
    const Scene s = loadScene((path / "scene.resolved.toml").string(), q.sets);
    if (!repairOnTheWay(path.string(), "analyze"))
      std::fprintf(stderr, "analyze: a run is writing %s now: reading what it has flushed so far\n", q.path.c_str());
    return analyzeFinishedRun(finishedThicketRun(path.string(), s), s, out, q.version);
  }
  if (!isLfdemOutput(q.path))
    throw InputError(q.path + ": neither a thicket run directory (rheo.h5) nor an LF_DEM output (data_*.dat)");
  checkSets(q.sets, true);
  const LfdemRun l = readLfdemRun(q.path);
  std::vector<std::string> sets = {"system.dimension=" + std::to_string(l.dimension),
                                   "system.n=" + std::to_string(l.particles), "flow.control=\"stress\"",
                                   "flow.stress=" + asLiteral(l.stress)};
  if (l.fraction > 0) sets.push_back("system.phi=" + asLiteral(l.fraction));
  if (l.mu >= 0) sets.push_back("contact.mu=" + asLiteral(l.mu));
  sets.insert(sets.end(), q.sets.begin(), q.sets.end());
  if (!(l.stress > 0)) throw InputError(l.interactionFile + ": no positive '# target stress' (a stress-controlled run is needed)");
  Scene s = sceneFromOverrides(sets);
  const bool muGiven = std::any_of(q.sets.begin(), q.sets.end(), [](const std::string& x) { return x.rfind("contact.mu=", 0) == 0; });
  if (l.mu < 0 && !muGiven)  // the scene's mu stays at 1, LF_DEM's default
    std::fprintf(stderr, "warning: %s: no input_ file with mu_static; using LF_DEM's default mu = 1 (--set contact.mu=...)\n",
                 l.dataFile.c_str());
  // Measured in docs/physics-choices.md ("Sliding contacts in LF_DEM's output"): the trajectory is right,
  // the int_ file's sliding labels are not those its friction law acted on.
  std::fprintf(stderr,
               "note: LF_DEM writes its int_ contact states after a zero-length step that applies the friction law "
               "again to springs already at the Coulomb cap, so about two thirds of its sliding contacts are written "
               "as non-sliding: Z_L and chi come out higher than thicket's live count of the same trajectory "
               "(docs/physics-choices.md)\n");
  const fs::path data = l.dataFile;
  const std::string out = q.outDir.empty()
                              ? (data.parent_path() / ("analysis_" + data.stem().string().substr(5))).string()
                              : q.outDir;
  return analyzeFinishedRun(finishedLfdemRun(l), s, out, q.version);
}

}  // namespace thicket
