#include "engine/config/config.h"

#include "engine/config/defaults.h"

#include <toml++/toml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>
#include <variant>

#include "engine/core/errors.h"

namespace thicket {
namespace {

using Member = std::variant<long Scene::*, double Scene::*, bool Scene::*, std::string Scene::*, Mixing Scene::*,
                            Control Scene::*, FrictionLawChoice Scene::*, FrictionCap Scene::*, KnScaling Scene::*,
                            Springs Scene::*, LubricationChoice Scene::*, Preset Scene::*, RotationalStresslet Scene::*,
                            Integrator Scene::*, ParticleOrder Scene::*, SolverMethod Scene::*, SolverOrdering Scene::*,
                            LinearSolve Scene::*, ZAverageChoice Scene::*, LabelsChoice Scene::*, ScheduleKind Scene::*>;

// The range a numeric key must lie in whatever the other keys say (the checks that depend on other keys are
// validateScene's). Open bounds exclude the value; a missing bound is NaN.
struct Range {
  double lo = NAN, hi = NAN;
  bool loOpen = false, hiOpen = false;
  const char* why = nullptr;  // said after the range in the message
};

struct KeyInfo {
  const char* name;
  Member member;
  std::vector<std::string> choices;  // allowed strings (empty: any)
  Range range = {};                  // numbers: the values allowed (none: any finite value)
};

constexpr double kNone = NAN;
Range above(double lo, const char* why = nullptr) { return {lo, kNone, true, false, why}; }
Range atLeast(double lo, const char* why = nullptr) { return {lo, kNone, false, false, why}; }
Range atMost(double hi, const char* why = nullptr) { return {kNone, hi, false, false, why}; }
Range between(double lo, double hi, bool loOpen, bool hiOpen, const char* why = nullptr) {
  return {lo, hi, loOpen, hiOpen, why};
}

const std::vector<KeyInfo>& keyTable() {
  static const std::vector<KeyInfo> t = {
      {"system.dimension", &Scene::dimension, {}},
      {"system.n", &Scene::n, {}},
      {"system.phi", &Scene::phi, {}},
      {"system.size_ratio", &Scene::size_ratio, {}, between(1, 4, false, false)},
      {"system.configuration", &Scene::configuration, {}},
      {"system.seed", &Scene::seed, {}},
      {"system.mixing", &Scene::mixing, {"volume", "number"}},
      {"system.number_fraction_large", &Scene::number_fraction_large, {}, between(0, 1, false, false)},
      {"system.overlap_tolerance", &Scene::overlap_tolerance, {}, between(0, 1, false, true)},
      {"flow.control", &Scene::control, {"stress", "rate"}},
      {"flow.stress", &Scene::stress, {}},
      {"flow.rate", &Scene::rate, {}},
      {"contact.mu", &Scene::mu, {}, atLeast(0)},
      {"contact.friction_law", &Scene::friction_law, {"critical_load", "coulomb"}},
      {"contact.friction_cap", &Scene::friction_cap, {"mu_fn", "mu_fn_minus_f0"}},
      {"contact.kn", &Scene::kn, {}, above(0)},
      {"contact.kn_scaling", &Scene::kn_scaling, {"none", "stress", "adaptive"}},
      {"contact.target_overlap", &Scene::target_overlap, {}, between(0, 0.5, true, true)},
      {"contact.kt_ratio", &Scene::kt_ratio, {}, above(0)},
      {"contact.relaxation_time", &Scene::relaxation_time, {}},
      {"contact.springs", &Scene::springs, {"explicit", "implicit"}},
      {"lubrication.model", &Scene::model, {"tangential", "normal", "none"}},
      {"lubrication.max_gap", &Scene::max_gap, {}},
      {"lubrication.regularization", &Scene::regularization, {}, between(0, 1, true, false)},
      {"lubrication.drag", &Scene::drag, {}, above(0, "without drag R_FU is singular")},
      {"model.preset", &Scene::preset, {"paper", "lfdem"}},
      {"model.einstein", &Scene::einstein, {}},
      {"model.rotational_stresslet", &Scene::rotational_stresslet, {"YH", "YM"}},
      {"run.strain_end", &Scene::strain_end, {}, atLeast(0)},
      {"run.transient", &Scene::transient, {}, atLeast(0)},
      {"run.integrator", &Scene::integrator, {"euler", "predictor-corrector"}},
      {"run.disp_max", &Scene::disp_max, {}, between(0, 1, true, true)},
      {"run.dt_max", &Scene::dt_max, {}},
      {"run.dt_min", &Scene::dt_min, {}},
      {"run.step_cap", &Scene::step_cap, {}},
      {"run.overlap_limit", &Scene::overlap_limit, {}, between(0, 2, true, true)},
      {"run.pair_skin", &Scene::pair_skin, {}, atMost(5, "negative: the default for the dimension")},
      {"run.particle_order", &Scene::particle_order, {"spatial", "input"}},
      {"solver.method", &Scene::solver_method, {"supernodal", "simplicial", "auto"}},
      {"solver.ordering", &Scene::solver_ordering, {"auto", "default", "amd", "metis", "nesdis"}},
      {"solver.supernode_relax", &Scene::supernode_relax, {}},
      {"solver.linear", &Scene::solver_linear, {"auto", "cholesky", "cg"}},
      {"solver.cg_tolerance", &Scene::cg_tolerance, {}, between(0, 1e-4, true, false)},
      {"solver.cg_max_iterations", &Scene::cg_max_iterations, {}, between(1, 100000, false, false)},
      {"analysis.jamming_table", &Scene::jamming_table, {}},
      {"analysis.alpha", &Scene::alpha, {}},
      {"analysis.beta", &Scene::beta, {}},
      {"analysis.sliding_is_locked", &Scene::sliding_is_locked, {}},
      {"analysis.z_average", &Scene::z_average, {"all", "contacting", "non_rattler"}},
      {"analysis.labels", &Scene::labels, {"law", "lfdem_output"}},
      {"analysis.rattler_contacts", &Scene::rattler_contacts, {}, between(1, 12, false, false, "a particle with fewer contacts is a rattler; 2 by default")},
      {"analysis.rigidity_interval", &Scene::rigidity_interval, {}, atLeast(0, "0: off")},
      {"output.schedule", &Scene::schedule, {"strain", "steps", "log"}},
      {"output.interval", &Scene::interval, {}, above(0, "a schedule that never fires")},
      {"output.step_interval", &Scene::step_interval, {}, above(0, "a schedule that never fires")},
      {"output.per_decade", &Scene::per_decade, {}, above(0, "a schedule that never fires")},
      {"output.progress_seconds", &Scene::progress_seconds, {}, atLeast(0)},
      {"output.snapshot_schedule", &Scene::snapshot_schedule, {"strain", "steps", "log"}},
      {"output.snapshot_interval", &Scene::snapshot_interval, {}, atLeast(0, "0: no snapshots")},
      {"output.snapshot_step_interval", &Scene::snapshot_step_interval, {}, above(0)},
      {"output.snapshot_per_decade", &Scene::snapshot_per_decade, {}, above(0)},
      {"output.checkpoint_minutes", &Scene::checkpoint_minutes, {}, atLeast(0, "0: only at the end")},
      {"output.checkpoint_steps", &Scene::checkpoint_steps, {}, atLeast(0, "0: off")},
  };
  return t;
}

std::size_t editDistance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> d(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) d[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t prev = d[0];
    d[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t cur = d[j];
      d[j] = std::min({d[j] + 1, d[j - 1] + 1, prev + (a[i - 1] == b[j - 1] ? 0 : 1)});
      prev = cur;
    }
  }
  return d[b.size()];
}

std::string nearestKey(const std::string& key) {
  std::string best;
  std::size_t bestD = 1000;
  for (const auto& k : keyTable()) {
    const std::string name = k.name;
    // compare against the full key and, for a bare section, against the section names
    const std::string section = name.substr(0, name.find('.'));
    for (const std::string& cand : {name, section}) {
      const std::size_t d = editDistance(key, cand);
      if (d < bestD) {
        bestD = d;
        best = cand;
      }
    }
  }
  return best;
}

const char* typeName(const toml::node& v) {
  if (v.is_integer()) return "an integer";
  if (v.is_floating_point()) return "a number";
  if (v.is_boolean()) return "a boolean";
  if (v.is_string()) return "a string";
  if (v.is_table()) return "a table";
  if (v.is_array()) return "an array";
  return "a date or time";
}

void setLeaf(Scene& s, const std::string& key, const toml::node& v, const std::string& where) {
  auto it = std::find_if(keyTable().begin(), keyTable().end(), [&](const KeyInfo& k) { return key == k.name; });
  if (it == keyTable().end())
    throw InputError(where + ": unknown key '" + key + "' (did you mean '" + nearestKey(key) + "'?)");
  auto wrong = [&](const char* expected) {
    return InputError(where + ": key '" + key + "' expects " + expected + ", got " + typeName(v));
  };
  std::visit(
      [&](auto member) {
        using T = std::decay_t<decltype(s.*member)>;
        if constexpr (std::is_same_v<T, long>) {
          if (!v.is_integer()) throw wrong("an integer");
          s.*member = static_cast<long>(*v.value<int64_t>());
        } else if constexpr (std::is_same_v<T, double>) {
          if (!v.is_number()) throw wrong("a number");
          const double d = *v.value<double>();
          if (!std::isfinite(d)) throw InputError(where + ": key '" + key + "' must be finite");
          s.*member = d;
        } else if constexpr (std::is_same_v<T, bool>) {
          if (!v.is_boolean()) throw wrong("a boolean (true or false)");
          s.*member = *v.value<bool>();
        } else {
          if (!v.is_string()) throw wrong("a string");
          const std::string str = *v.value<std::string>();
          const auto choice = std::find(it->choices.begin(), it->choices.end(), str);
          if (!it->choices.empty() && choice == it->choices.end()) {
            std::string list;
            for (const auto& c : it->choices) list += (list.empty() ? "\"" : ", \"") + c + "\"";
            throw InputError(where + ": key '" + key + "' must be one of " + list + " (got \"" + str + "\")");
          }
          if constexpr (std::is_enum_v<T>) {
            s.*member = static_cast<T>(choice - it->choices.begin());  // the enumerators follow the words
          } else {
            s.*member = str;
          }
        }
      },
      it->member);
  s.given.insert(key);
  s.where[key] = where;
}

void walk(Scene& s, const toml::table& t, const std::string& prefix, const std::string& file) {
  for (auto&& [k, v] : t) {
    const std::string key = prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
    const auto line = v.source().begin.line;
    const std::string where = line ? file + ":" + std::to_string(line) : file;
    if (v.is_table() && prefix.empty()) {
      const bool known = std::any_of(keyTable().begin(), keyTable().end(), [&](const KeyInfo& ki) {
        return std::string(ki.name).rfind(key + ".", 0) == 0;
      });
      if (!known)
        throw InputError(where + ": unknown section '[" + key + "]' (did you mean '[" + nearestKey(key) + "]'?)");
      walk(s, *v.as_table(), key, file);
    } else {
      setLeaf(s, key, v, where);
    }
  }
}

void applyOverride(Scene& s, const std::string& kv) {
  const auto eq = kv.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError("--set " + kv + ": expected key=value (for example --set contact.mu=0.3)");
  const std::string key = kv.substr(0, eq), value = kv.substr(eq + 1);
  toml::table t;
  try {
    t = toml::parse(key + " = " + value);
  } catch (const toml::parse_error&) {
    try {
      t = toml::parse(key + " = \"" + value + "\"");  // a bare word is a string
    } catch (const toml::parse_error& e) {
      throw InputError("--set " + kv + ": cannot parse (" + std::string(e.description()) + ")");
    }
  }
  walk(s, t, "", "--set " + key);
}

std::string formatValue(const Scene& s, const KeyInfo& k) {
  std::ostringstream o;
  o.precision(17);
  std::visit(
      [&](auto member) {
        using T = std::decay_t<decltype(s.*member)>;
        if constexpr (std::is_same_v<T, bool>) {
          o << (s.*member ? "true" : "false");
        } else if constexpr (std::is_same_v<T, std::string>) {
          o << toml::value<std::string>(s.*member);
        } else if constexpr (std::is_enum_v<T>) {
          o << toml::value<std::string>(k.choices.at(static_cast<std::size_t>(s.*member)));
        } else if constexpr (std::is_same_v<T, double>) {
          // the shortest text that reads back as the same double (0.2, not 0.20000000000000001)
          char text[64];
          const auto end = std::to_chars(text, text + sizeof text, s.*member).ptr;
          const std::string t(text, end);
          o << t;
          if (t.find_first_of(".e") == std::string::npos && t.find("inf") == std::string::npos &&
              t.find("nan") == std::string::npos)
            o << ".0";
        } else {
          o << s.*member;
        }
      },
      k.member);
  return o.str();
}

}  // namespace

std::string nearestSceneKey(const std::string& key) { return nearestKey(key); }

std::vector<std::string> knownKeys() {
  std::vector<std::string> v;
  for (const auto& k : keyTable()) v.push_back(k.name);
  return v;
}

namespace {

// 1e-4 as "1e-4", 0.5 as "0.5", 100000 as "100000".
std::string boundText(double v) {
  char b[32];
  if (v != 0 && std::abs(v) < 1e-3) {
    std::snprintf(b, sizeof b, "%.0e", v);
    std::string t = b;
    const auto e = t.find("e-0");
    return e == std::string::npos ? t : t.substr(0, e + 2) + t.substr(e + 3);
  }
  std::snprintf(b, sizeof b, "%.10g", v);
  return b;
}

std::string rangeText(const Range& r) {
  std::string t;
  if (!std::isnan(r.lo) && !std::isnan(r.hi))
    t = std::string("must be in ") + (r.loOpen ? "(" : "[") + boundText(r.lo) + ", " + boundText(r.hi) + (r.hiOpen ? ")" : "]");
  else if (!std::isnan(r.lo))
    t = std::string("must be ") + (r.loOpen ? "> " : ">= ") + boundText(r.lo);
  else
    t = "must be at most " + boundText(r.hi);
  return r.why ? t + " (" + r.why + ")" : t;
}

}  // namespace

void checkKeyRanges(const Scene& s) {
  for (const KeyInfo& k : keyTable()) {
    const Range& r = k.range;
    if (std::isnan(r.lo) && std::isnan(r.hi)) continue;
    double v = 0;
    std::visit(
        [&](auto member) {
          using T = std::decay_t<decltype(s.*member)>;
          if constexpr (std::is_same_v<T, long> || std::is_same_v<T, double>) v = static_cast<double>(s.*member);
        },
        k.member);
    const bool ok = (std::isnan(r.lo) || (r.loOpen ? v > r.lo : v >= r.lo)) &&
                    (std::isnan(r.hi) || (r.hiOpen ? v < r.hi : v <= r.hi));
    if (!ok) throw InputError(s.locate(k.name) + ": key '" + k.name + "' " + rangeText(k.range));
  }
}

std::string choiceText(const Scene& s, const std::string& key) {
  for (const auto& k : keyTable())
    if (key == k.name) {
      std::string t = formatValue(s, k);
      if (t.size() >= 2 && (t.front() == '"' || t.front() == '\'')) t = t.substr(1, t.size() - 2);
      return t;
    }
  throw std::logic_error("choiceText: no key " + key);
}

std::vector<std::string> keyChoices(const std::string& key) {
  for (const auto& k : keyTable())
    if (key == k.name) return k.choices;
  return {};
}

Scene sceneFromOverrides(const std::vector<std::string>& overrides) {
  Scene s;
  s.source = "(defaults)";
  for (const auto& kv : overrides) applyOverride(s, kv);
  resolveDefaults(s);
  validateScene(s);
  return s;
}

Scene loadScene(const std::string& path, const std::vector<std::string>& overrides) {
  Scene s;
  s.source = path;
  toml::table t;
  try {
    t = toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    const auto line = e.source().begin.line;
    throw InputError(path + (line ? ":" + std::to_string(line) : std::string()) + ": " +
                     std::string(e.description()));
  }
  if (t.empty() && overrides.empty())
    throw InputError(path + ": the scene file is empty (every key would take its default: give at least one, "
                            "e.g. [run] strain_end, or --set)");
  walk(s, t, "", path);
  for (const auto& kv : overrides) applyOverride(s, kv);
  resolveDefaults(s);
  validateScene(s);
  return s;
}

std::string resolvedToml(const Scene& s) {
  std::string out, section;
  for (const auto& k : keyTable()) {
    const std::string name = k.name;
    const std::string sec = name.substr(0, name.find('.')), leaf = name.substr(name.find('.') + 1);
    if (sec != section) {
      out += (section.empty() ? "[" : "\n[") + sec + "]\n";
      section = sec;
    }
    if (name == "system.configuration" && s.configuration.empty()) {
      out += "# configuration = \"\"   (generated packing)\n";
      continue;
    }
    out += leaf + " = " + formatValue(s, k) + "\n";
  }
  return out;
}

}  // namespace thicket
