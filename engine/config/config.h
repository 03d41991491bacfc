// The doorway to toml++: scene files and --set overrides into a typed Scene; unknown keys and wrong types
// are errors naming the file, line and key (and the nearest known key).
#pragma once
#include <string>
#include <vector>

#include "engine/config/scene.h"

namespace thicket {

// Parses the file, applies "key=value" overrides, the preset, and validates. Throws InputError.
Scene loadScene(const std::string& path, const std::vector<std::string>& overrides);
// A scene from TOML text (`where` names it in messages), e.g. the resolved scene a checkpoint holds.
Scene sceneFromText(const std::string& text, const std::string& where);
// A scene from defaults plus overrides only (tests, sweeps).
Scene sceneFromOverrides(const std::vector<std::string>& overrides);
// Range and consistency checks with messages naming the key; called by loadScene.
void validateScene(Scene& s);
// The ranges of the key table (the checks that hold whatever the other keys are); part of validateScene.
void checkKeyRanges(const Scene& s);
// Every key with its value, as TOML.
// withoutResumable: without the keys a resume may change (the key table's resumable ones): what a checkpoint
// records of its scene.
std::string resolvedToml(const Scene& s, bool withoutResumable = false);
// All known dotted keys.
std::vector<std::string> knownKeys();
// The word a key that takes one of a few words holds (e.g. "non_rattler" for analysis.z_average).
std::string choiceText(const Scene& s, const std::string& key);
// The strings a key accepts (empty: any value of its type).
std::vector<std::string> keyChoices(const std::string& key);

}  // namespace thicket

namespace thicket {

// The known key nearest to a misspelt one (for messages).
std::string nearestSceneKey(const std::string& key);

// A sweep file (docs/outputs.md, docs/commands.md): a base scene ([scene] inline, or scene = "base.toml") and a
// [grid] whose keys
// are dotted scene keys with lists of values; the points are their product, the first key varying slowest.
struct SweepSpec {
  std::string source;      // the sweep file
  std::string sceneFile;   // scene = "file" (absolute), or empty for an inline [scene]
  std::string sceneText;   // the inline scene as TOML (relative configuration paths made absolute)
  std::vector<std::string> keys;
  std::vector<std::vector<std::string>> literals;  // per key: each value as a TOML literal, for --set
  std::vector<std::vector<std::string>> labels;    // per key: each value for directory names and tables
};
// Throws InputError naming the file, line and key (unknown keys, empty or missing grid, wrong types).
SweepSpec loadSweep(const std::string& path);

}  // namespace thicket
