// Sweep files (part of the toml++ doorway): the base scene and the grid, checked key by key.
#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include "engine/config/config.h"
#include "engine/core/errors.h"

namespace thicket {
namespace {

namespace fs = std::filesystem;

std::string at(const std::string& file, const toml::node& n) {
  const auto line = n.source().begin.line;
  return line ? file + ":" + std::to_string(line) : file;
}

std::string absoluteFrom(const fs::path& dir, const std::string& p) {
  const fs::path path(p);
  return (path.is_relative() ? dir / path : path).lexically_normal().string();
}

std::string label(const std::string& s) {
  std::string out;
  for (char c : fs::path(s).stem().string())
    out += (std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-') ? c : '_';
  return out.empty() ? "x" : out;
}

// One grid value as a TOML literal (for --set) and a label (for names).
std::pair<std::string, std::string> literal(const toml::node& v, const std::string& key, const fs::path& dir,
                                            const std::string& where) {
  char b[64];
  if (auto i = v.as_integer()) return {std::to_string(i->get()), std::to_string(i->get())};
  if (auto d = v.as_floating_point()) {
    if (!std::isfinite(d->get())) throw InputError(where + ": grid key '" + key + "': values must be finite");
    for (int digits = 1; digits <= 17; ++digits) {  // the shortest form that reads back the same
      std::snprintf(b, sizeof b, "%.*g", digits, d->get());
      if (std::strtod(b, nullptr) == d->get()) break;
    }
    std::string lit = b;
    if (lit.find_first_of(".e") == std::string::npos) lit += ".0";
    std::snprintf(b, sizeof b, "%g", d->get());
    return {lit, b};
  }
  if (auto t = v.as_boolean()) return {t->get() ? "true" : "false", t->get() ? "true" : "false"};
  if (auto s = v.as_string()) {
    std::string value = s->get();
    if (key == "system.configuration" || key == "analysis.jamming_table") value = absoluteFrom(dir, value);
    std::ostringstream o;
    o << toml::value<std::string>(value);
    return {o.str(), label(value)};
  }
  throw InputError(where + ": grid key '" + key + "': each value must be a number, boolean or string");
}

}  // namespace

SweepSpec loadSweep(const std::string& path) {
  toml::table t;
  try {
    t = toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    const auto line = e.source().begin.line;
    throw InputError(path + (line ? ":" + std::to_string(line) : std::string()) + ": " + std::string(e.description()));
  }
  SweepSpec s;
  s.source = path;
  const fs::path dir = fs::absolute(path).parent_path();
  const std::vector<std::string> known = knownKeys();
  for (auto&& [k, v] : t) {
    const std::string key(k.str());
    if (key != "scene" && key != "grid")
      throw InputError(at(path, v) + ": unknown key '" + key + "' in a sweep file (expected [scene] and [grid])");
  }
  const toml::node* scene = t.get("scene");
  if (!scene) throw InputError(path + ": no [scene] (a table of scene keys, or scene = \"base.toml\")");
  if (auto file = scene->as_string()) {
    s.sceneFile = absoluteFrom(dir, file->get());
    if (!fs::exists(s.sceneFile)) throw InputError(at(path, *scene) + ": key 'scene': no file " + s.sceneFile);
  } else if (auto table = scene->as_table()) {
    toml::table copy = *table;
    if (auto* sys = copy["system"].as_table())
      if (auto* c = (*sys)["configuration"].as_string()) *c = absoluteFrom(dir, c->get());
    std::ostringstream o;
    o << toml::toml_formatter{copy};
    s.sceneText = o.str() + "\n";
  } else {
    throw InputError(at(path, *scene) + ": key 'scene' must be a table or a file name");
  }
  const toml::table* grid = t["grid"].as_table();
  if (!grid) throw InputError(path + ": no [grid] table (dotted scene keys, each with a list of values)");
  if (grid->empty()) throw InputError(at(path, *grid) + ": [grid] is empty: give at least one key with a list of values");
  std::vector<std::pair<std::string, const toml::node*>> entries;  // in file order (a toml table is sorted)
  for (auto&& [k, v] : *grid) entries.emplace_back(std::string(k.str()), &v);
  std::stable_sort(entries.begin(), entries.end(), [](const auto& a, const auto& b) {
    return a.second->source().begin.line < b.second->source().begin.line;
  });
  for (const auto& [key, node] : entries) {
    const toml::node& v = *node;
    const std::string where = at(path, v);
    if (std::find(known.begin(), known.end(), key) == known.end())
      throw InputError(where + ": unknown grid key '" + key + "' (did you mean '" + nearestSceneKey(key) +
                       "'? grid keys are quoted dotted scene keys, e.g. \"flow.stress\")");
    const toml::array* values = v.as_array();
    if (!values) throw InputError(where + ": grid key '" + key + "' must be a list of values");
    if (values->empty()) throw InputError(where + ": grid key '" + key + "' has an empty list: the grid has no points");
    s.keys.push_back(key);
    s.literals.emplace_back();
    s.labels.emplace_back();
    for (const toml::node& x : *values) {
      auto [lit, lab] = literal(x, key, dir, where);
      if (std::find(s.literals.back().begin(), s.literals.back().end(), lit) != s.literals.back().end())
        throw InputError(where + ": grid key '" + key + "' lists " + lit + " twice");
      s.literals.back().push_back(lit);
      s.labels.back().push_back(lab);
    }
  }
  return s;
}

}  // namespace thicket
