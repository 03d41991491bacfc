// Scene parsing: defaults, presets, overrides, and messages that name the key and line.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <fstream>

#include <unistd.h>

#include "engine/config/config.h"
#include "engine/files/packing_io.h"
#include "engine/run/run_loop.h"
#include <sstream>

using namespace thicket;

namespace {

std::string sceneFile(const std::string& text) {
  static int k = 0;
  // ctest runs tests as parallel processes: the pid keeps their files apart
  const auto p = std::filesystem::temp_directory_path() /
                 ("thicket_scene_" + std::to_string(getpid()) + "_" + std::to_string(k++) + ".toml");
  std::ofstream(p) << text;
  return p.string();
}

std::string errorOf(const std::string& text, const std::vector<std::string>& sets = {}) {
  try {
    loadScene(sceneFile(text), sets);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace

TEST(Config, DefaultsAndPresets) {
  const Scene paper = loadScene(sceneFile("[system]\nn = 100\n"), {});
  EXPECT_EQ(paper.n, 100);
  EXPECT_TRUE(paper.einstein);
  EXPECT_EQ(paper.rotational_stresslet, RotationalStresslet::kYH);
  EXPECT_EQ(choiceText(paper, "model.rotational_stresslet"), "YH");
  const Scene lfdem = loadScene(sceneFile("[model]\npreset = \"lfdem\"\n"), {});
  EXPECT_FALSE(lfdem.einstein);
  EXPECT_EQ(lfdem.rotational_stresslet, RotationalStresslet::kYM);
  const Scene mixed = loadScene(sceneFile("[model]\npreset = \"lfdem\"\neinstein = true\n"), {});
  EXPECT_TRUE(mixed.einstein);  // an explicit key wins over the preset
  // the stiffness per unit stress follows the preset: 800 in 2D and 3D (paper), LF_DEM's 1000/(6 pi)
  // (lfdem); a given kn wins
  EXPECT_EQ(paper.kn_scaling, KnScaling::kStress);
  EXPECT_EQ(paper.dimension, 2);
  EXPECT_DOUBLE_EQ(paper.kn, 800.0);
  EXPECT_DOUBLE_EQ(loadScene(sceneFile("[system]\ndimension = 3\nphi = 0.5\n"), {}).kn, 800.0);
  EXPECT_NEAR(lfdem.kn, 53.051647697298, 1e-9);
  EXPECT_DOUBLE_EQ(loadScene(sceneFile("[model]\npreset = \"lfdem\"\n[contact]\nkn = 80\n"), {}).kn, 80.0);
  EXPECT_DOUBLE_EQ(loadScene(sceneFile("[flow]\ncontrol = \"rate\"\nrate = 1.0\n"), {}).kn, 2000.0);
}

TEST(Config, OverridesAndIntegersAsNumbers) {
  const Scene s = loadScene(sceneFile("[flow]\nstress = 3\n"), {"flow.control=rate", "flow.rate=0.5", "system.n=64"});
  EXPECT_EQ(s.control, Control::kRate);
  EXPECT_DOUBLE_EQ(s.rate, 0.5);
  EXPECT_DOUBLE_EQ(s.stress, 3.0);
  EXPECT_EQ(s.n, 64);
}

TEST(Config, UnknownKeySuggestsTheNearest) {
  const std::string e = errorOf("[contact]\nmuu = 0.3\n");
  EXPECT_NE(e.find(":2: unknown key 'contact.muu' (did you mean 'contact.mu'?)"), std::string::npos) << e;
  const std::string s = errorOf("[sytem]\nn = 3\n");
  EXPECT_NE(s.find("unknown section '[sytem]' (did you mean '[system]'?)"), std::string::npos) << s;
}

TEST(Config, WrongTypesAndRangesNameTheKey) {
  EXPECT_NE(errorOf("[system]\nn = \"many\"\n").find("key 'system.n' expects an integer, got a string"),
            std::string::npos);
  EXPECT_NE(errorOf("[system]\ndimension = 4\n").find("'system.dimension' must be 2 or 3"), std::string::npos);
  EXPECT_NE(errorOf("[system]\nphi = 0.9\n").find("'system.phi' must be in (0, 0.835]"), std::string::npos);
  EXPECT_NE(errorOf("[flow]\ncontrol = \"strain\"\n").find("must be one of \"stress\", \"rate\""), std::string::npos);
  EXPECT_NE(errorOf("[contact]\nkn = -1.0\n").find(":2: key 'contact.kn' must be > 0"), std::string::npos);
  EXPECT_NE(errorOf("", {"run.disp_max=0"}).find("--set run.disp_max"), std::string::npos);
  EXPECT_NE(errorOf("[run\n").find(".toml:1"), std::string::npos);
}

TEST(Config, ResolvedSceneReadsBackTheSame) {
  const Scene s = loadScene(sceneFile("[system]\nn = 321\nphi = 0.7\n[flow]\nstress = 2.5\n"), {});
  const Scene t = loadScene(sceneFile(resolvedToml(s)), {});
  EXPECT_EQ(resolvedToml(s), resolvedToml(t));
  EXPECT_EQ(t.n, 321);
  EXPECT_DOUBLE_EQ(t.stress, 2.5);
}

// Numbers are written in the shortest form that reads back as the same double: 0.2 stays 0.2, a whole number
// keeps its ".0" (a TOML float), and a value with all 17 digits comes back bit for bit.
TEST(Config, ResolvedNumbersAreShortAndExact) {
  const Scene s = loadScene(sceneFile("[system]\nphi = 0.7\n[run]\npair_skin = 0.2\ndisp_max = 0.0012345678901234567\n"
                                      "[contact]\nkn = 300\n"),
                            {});
  const std::string text = resolvedToml(s);
  EXPECT_NE(text.find("pair_skin = 0.2\n"), std::string::npos) << text;
  EXPECT_NE(text.find("kn = 300.0\n"), std::string::npos) << text;
  EXPECT_NE(text.find("dt_min = 1e-12\n"), std::string::npos) << text;
  const Scene t = loadScene(sceneFile(text), {});
  EXPECT_EQ(t.disp_max, s.disp_max);
  EXPECT_EQ(t.pair_skin, 0.2);
}

// docs/scene-keys.md lists every key of the engine's key table, once, with every string the key accepts,
// and no key the engine does not know.
TEST(SceneKeysPage, ListsEveryKeyWithItsChoices) {
  std::ifstream f(std::string(THICKET_SOURCE_DIR) + "/docs/scene-keys.md");
  ASSERT_TRUE(f) << "docs/scene-keys.md is missing";
  std::map<std::string, std::string> rows;  // key -> the rest of its table row
  std::string line;
  while (std::getline(f, line)) {
    if (line.rfind("| `", 0) != 0) continue;
    const std::size_t end = line.find('`', 3);
    ASSERT_NE(end, std::string::npos) << line;
    const std::string key = line.substr(3, end - 3);
    EXPECT_EQ(rows.count(key), 0u) << key << " is listed twice";
    rows[key] = line.substr(end + 1);
  }
  const std::vector<std::string> known = knownKeys();
  for (const std::string& key : known) {
    ASSERT_EQ(rows.count(key), 1u) << key << " is not on docs/scene-keys.md";
    for (const std::string& choice : keyChoices(key))
      EXPECT_NE(rows[key].find("\"" + choice + "\""), std::string::npos)
          << key << ": the page does not name \"" << choice << "\"";
  }
  for (const auto& [key, row] : rows)
    EXPECT_NE(std::find(known.begin(), known.end(), key), known.end()) << key << " is on the page but not a key";
  EXPECT_EQ(rows.size(), known.size());
}

// Every word-valued key: each of its words read into the scene's enum and written back as the same word
// ("auto" resolves to a word of the dimension, so it comes back as that one).
TEST(Config, EveryChoiceRoundTripsThroughItsEnum) {
  int checked = 0;
  for (const std::string& key : knownKeys())
    for (const std::string& word : keyChoices(key)) {
      if (word == "auto" && (key == "solver.ordering" || key == "solver.linear" || key == "solver.preconditioner")) continue;
      const Scene s = sceneFromOverrides({key + "=\"" + word + "\""});
      EXPECT_EQ(choiceText(s, key), word) << key;
      ++checked;
    }
  EXPECT_GT(checked, 30);
  const Scene s = sceneFromOverrides({"solver.linear=\"auto\"", "system.dimension=3", "system.phi=0.5"});
  EXPECT_EQ(s.solver_linear, LinearSolve::kCg);
  EXPECT_EQ(choiceText(s, "solver.linear"), "cg");
}

// solver.linear = "auto": Cholesky in 2D below kConjugateGradientsFrom2D particles, conjugate gradients from
// there on and in 3D; a key the user gave stays.
TEST(Config, AutoLinearSolverFollowsTheDimensionAndN) {
  EXPECT_EQ(sceneFromOverrides({"system.n=2000"}).solver_linear, LinearSolve::kCholesky);
  EXPECT_EQ(sceneFromOverrides({"system.n=6999"}).solver_linear, LinearSolve::kCholesky);
  EXPECT_EQ(sceneFromOverrides({"system.n=7000"}).solver_linear, LinearSolve::kCg);
  EXPECT_EQ(sceneFromOverrides({"system.n=32000", "solver.linear=\"cholesky\""}).solver_linear, LinearSolve::kCholesky);
  EXPECT_EQ(sceneFromOverrides({"system.dimension=3", "system.phi=0.5", "system.n=500"}).solver_linear, LinearSolve::kCg);
}

// The conjugate gradients' tolerance: 1e-8 in 2D, 1e-6 in 3D (docs/performance.md, the solve's tolerance); a
// tolerance the user gave stays.
TEST(Config, CgToleranceFollowsTheDimension) {
  EXPECT_DOUBLE_EQ(sceneFromOverrides({"system.n=8000"}).cg_tolerance, 1e-8);
  EXPECT_DOUBLE_EQ(sceneFromOverrides({"system.dimension=3", "system.phi=0.5", "system.n=500"}).cg_tolerance, 1e-6);
  EXPECT_DOUBLE_EQ(sceneFromOverrides({"system.n=8000", "solver.cg_tolerance=1e-6"}).cg_tolerance, 1e-6);
}

// The conjugate gradients' preconditioner: block Jacobi in 2D and 3D (block DILU is faster at one thread,
// slower at two: docs/performance.md, the 3D solve); a preconditioner the user gave stays.
TEST(Config, PreconditionerResolvesToBlockJacobi) {
  EXPECT_EQ(sceneFromOverrides({"system.n=8000"}).cg_preconditioner, Preconditioner::kBlockJacobi);
  EXPECT_EQ(sceneFromOverrides({"system.dimension=3", "system.phi=0.5", "system.n=500"}).cg_preconditioner,
            Preconditioner::kBlockJacobi);
  EXPECT_EQ(sceneFromOverrides({"system.dimension=3", "system.phi=0.5", "solver.preconditioner=\"dilu\""}).cg_preconditioner,
            Preconditioner::kDilu);
  EXPECT_THROW(sceneFromOverrides({"solver.preconditioner=\"ilu\""}), InputError);
}

// The step (docs/performance.md, the step): implicit springs with Euler at disp_max 2e-3 in 2D and 1e-3 in 3D
// (2e-3 leaves chi 0.02 low there at sigma/sigma0 = 100); explicit springs (the predictor-corrector) at 1e-3;
// the lfdem preset at most LF_DEM's 1e-3; a step the user gave stays.
TEST(Config, DefaultStepFollowsTheSpringsTheDimensionAndTheStiffness) {
  // implicit springs: 2e-3 in 2D, 1e-3 in 3D at 200 per unit stress or softer, times sqrt(200 / kn) above
  const Scene twoD = sceneFromOverrides({});
  EXPECT_EQ(twoD.springs, Springs::kImplicit);
  EXPECT_DOUBLE_EQ(twoD.disp_max, 1e-3);  // the 2D default stiffness, 800
  EXPECT_DOUBLE_EQ(sceneFromOverrides({"model.preset=\"lfdem\""}).disp_max, 1e-3);  // at most LF_DEM's step
  EXPECT_DOUBLE_EQ(sceneFromOverrides({"contact.kn=200"}).disp_max, 2e-3);
  EXPECT_DOUBLE_EQ(sceneFromOverrides({"contact.kn=3200"}).disp_max, 5e-4);
  const Scene threeD = sceneFromOverrides({"system.dimension=3", "system.phi=0.5"});
  EXPECT_EQ(threeD.springs, Springs::kImplicit);
  EXPECT_DOUBLE_EQ(threeD.disp_max, 5e-4);  // the default stiffness, 800
  EXPECT_DOUBLE_EQ(sceneFromOverrides({"system.dimension=3", "system.phi=0.5", "contact.kn=200"}).disp_max, 1e-3);
  // no stress scale: the stiffness is in F0/a, and the step is the dimension's own
  EXPECT_DOUBLE_EQ(sceneFromOverrides({"flow.control=\"rate\"", "flow.rate=1.0"}).disp_max, 2e-3);
  EXPECT_DOUBLE_EQ(sceneFromOverrides({"contact.springs=\"explicit\""}).disp_max, 1e-3);
  EXPECT_DOUBLE_EQ(sceneFromOverrides({"system.dimension=3", "system.phi=0.5", "run.disp_max=4e-3"}).disp_max, 4e-3);
}

// A checkpoint written before some keys existed resumes: its scene text lacks them, and read with those keys
// at their defaults it gives the same key; a changed value, or a key this thicket does not know, does not.
TEST(Config, CheckpointFromBeforeNewKeysStillMatches) {
  const Scene s = sceneFromOverrides({"system.n=200", "contact.mu=0.5"});
  const std::string key = checkpointSceneKey(s);
  EXPECT_TRUE(checkpointSceneMatches(key, s));
  std::istringstream in(key);
  std::string line, older;
  while (std::getline(in, line))  // as a thicket before the rolling-friction keys wrote it
    if (line.rfind("mu_rolling", 0) != 0 && line.rfind("kr_ratio", 0) != 0 && line.rfind("rolling_cap", 0) != 0)
      older += line + "\n";
  ASSERT_NE(older, key);
  EXPECT_TRUE(checkpointSceneMatches(older, s));
  EXPECT_FALSE(checkpointSceneMatches(older, sceneFromOverrides({"system.n=200", "contact.mu=0.5", "contact.mu_rolling=0.1"})));
  EXPECT_FALSE(checkpointSceneMatches(key, sceneFromOverrides({"system.n=200", "contact.mu=0.6"})));
  std::string unknown = key;
  unknown.insert(unknown.find("[contact]\n") + 10, "mu_spin = 0.2\n");
  EXPECT_FALSE(checkpointSceneMatches(unknown, s));
}
