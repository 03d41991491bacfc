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

// Where a key's value lives in the Scene: a function that returns a reference to it, so that a key can reach
// into a parameter struct of the physics (contact.mu is Scene::friction.mu). FIELD(path) makes one.
template <class T>
using Field = T& (*)(Scene&);
#define FIELD(path) +[](Scene& s) -> decltype(auto) { return (s.path); }
using Member = std::variant<Field<long>, Field<double>, Field<bool>, Field<std::string>, Field<Mixing>, Field<Control>,
                            Field<friction::Law>, Field<friction::Cap>, Field<rolling::Cap>, Field<KnScaling>, Field<Springs>,
                            Field<LubricationModel>, Field<Preset>, Field<RotationalStresslet>, Field<Integrator>,
                            Field<ParticleOrder>, Field<SolverMethod>, Field<SolverOrdering>, Field<LinearSolve>, Field<Preconditioner>,
                            Field<ZAverage>, Field<ContactLabels>, Field<ScheduleKind>>;

// The range a numeric key must lie in whatever the other keys say (the checks that depend on other keys are
// validateScene's). Open bounds exclude the value; a missing bound is NaN.
struct Range {
  double lo = NAN, hi = NAN;
  bool loOpen = false, hiOpen = false;
  const char* why = nullptr;  // said after the range in the message
};

struct KeyInfo {
  const char* name;
  Member field;
  std::vector<std::string> choices;  // allowed strings (empty: any)
  Range range = {};                  // numbers: the values allowed (none: any finite value)
  const char* sameAs = nullptr;      // not given: the value of this key (of the same type)
  bool resumable = false;            // run --resume may change it (docs/commands.md)
};
constexpr bool kResumable = true;

constexpr double kNone = NAN;
Range above(double lo, const char* why = nullptr) { return {lo, kNone, true, false, why}; }
Range atLeast(double lo, const char* why = nullptr) { return {lo, kNone, false, false, why}; }
Range atMost(double hi, const char* why = nullptr) { return {kNone, hi, false, false, why}; }
Range between(double lo, double hi, bool loOpen, bool hiOpen, const char* why = nullptr) {
  return {lo, hi, loOpen, hiOpen, why};
}

const std::vector<KeyInfo>& keyTable() {
  static const std::vector<KeyInfo> t = {
      {"system.dimension", FIELD(dimension), {}},
      {"system.n", FIELD(n), {}},
      {"system.phi", FIELD(phi), {}},
      {"system.size_ratio", FIELD(size_ratio), {}, between(1, 4, false, false)},
      {"system.configuration", FIELD(configuration), {}},
      {"system.seed", FIELD(seed), {}},
      {"system.mixing", FIELD(mixing), {"volume", "number"}},
      {"system.number_fraction_large", FIELD(number_fraction_large), {}, between(0, 1, false, false)},
      {"system.overlap_tolerance", FIELD(overlap_tolerance), {}, between(0, 1, false, true)},
      {"flow.control", FIELD(control), {"stress", "rate"}},
      {"flow.stress", FIELD(stress), {}},
      {"flow.rate", FIELD(rate), {}},
      {"contact.mu", FIELD(friction.mu), {}, atLeast(0)},
      {"contact.mu_dynamic", FIELD(friction.muDynamic), {}, atLeast(0), "contact.mu"},
      {"contact.friction_law", FIELD(friction.law), {"critical_load", "coulomb"}},
      {"contact.friction_cap", FIELD(friction.cap), {"mu_fn", "mu_fn_minus_f0"}},
      {"contact.kn", FIELD(kn), {}, above(0)},
      {"contact.kn_scaling", FIELD(kn_scaling), {"none", "stress", "adaptive"}},
      {"contact.target_overlap", FIELD(target_overlap), {}, between(0, 0.5, true, true)},
      {"contact.kt_ratio", FIELD(kt_ratio), {}, above(0)},
      {"contact.mu_rolling", FIELD(rolling.mu), {}, atLeast(0)},
      {"contact.kr_ratio", FIELD(kr_ratio), {}, above(0)},
      {"contact.rolling_cap", FIELD(rolling.cap), {"load", "lfdem"}},
      {"contact.relaxation_time", FIELD(relaxation_time), {}},
      {"contact.springs", FIELD(springs), {"explicit", "implicit"}},
      {"repulsion.force", FIELD(repulsion.force), {}, atLeast(0)},
      {"repulsion.length", FIELD(repulsion.length), {}, above(0)},
      {"lubrication.model", FIELD(model), {"none", "normal", "tangential"}},
      {"lubrication.max_gap", FIELD(max_gap), {}},
      {"lubrication.regularization", FIELD(regularization), {}, between(0, 1, true, false)},
      {"lubrication.drag", FIELD(drag), {}, above(0, "without drag R_FU is singular")},
      {"model.preset", FIELD(preset), {"paper", "lfdem"}},
      {"model.einstein", FIELD(einstein), {}},
      {"model.rotational_stresslet", FIELD(rotational_stresslet), {"YH", "YM"}},
      {"run.strain_end", FIELD(strain_end), {}, atLeast(0), nullptr, kResumable},
      {"run.transient", FIELD(transient), {}, atLeast(0)},
      {"run.integrator", FIELD(integrator), {"euler", "predictor-corrector"}},
      {"run.disp_max", FIELD(disp_max), {}, between(0, 1, true, true), nullptr, kResumable},
      {"run.dt_max", FIELD(dt_max), {}, {}, nullptr, kResumable},
      {"run.dt_min", FIELD(dt_min), {}, {}, nullptr, kResumable},
      {"run.step_cap", FIELD(step_cap), {}, {}, nullptr, kResumable},
      {"run.overlap_limit", FIELD(overlap_limit), {}, between(0, 2, true, true), nullptr, kResumable},
      {"run.pair_skin", FIELD(pair_skin), {}, atMost(5, "negative: the default for the dimension")},
      {"run.particle_order", FIELD(particle_order), {"spatial", "input"}},
      {"solver.method", FIELD(solver_method), {"supernodal", "simplicial", "auto"}},
      {"solver.ordering", FIELD(solver_ordering), {"auto", "default", "amd", "metis", "nesdis"}},
      {"solver.supernode_relax", FIELD(supernode_relax), {}},
      {"solver.linear", FIELD(solver_linear), {"auto", "cholesky", "cg"}},
      {"solver.cg_tolerance", FIELD(cg_tolerance), {}, between(0, 1e-4, true, false)},
      {"solver.cg_max_iterations", FIELD(cg_max_iterations), {}, between(1, 100000, false, false)},
      {"solver.preconditioner", FIELD(cg_preconditioner), {"auto", "block-jacobi", "dilu"}},
      {"analysis.jamming_table", FIELD(jamming_table), {}},
      {"analysis.alpha", FIELD(alpha), {}},
      {"analysis.beta", FIELD(beta), {}},
      {"analysis.rolling_weight", FIELD(rolling_weight), {}, atLeast(0)},
      {"analysis.sliding_is_locked", FIELD(sliding_is_locked), {}},
      {"analysis.z_average", FIELD(z_average), {"all", "contacting", "non_rattler"}},
      {"analysis.labels", FIELD(labels), {"law", "lfdem_output"}},
      {"analysis.rattler_contacts", FIELD(rattler_contacts), {}, between(1, 12, false, false, "a particle with fewer contacts is a rattler; 2 by default")},
      {"analysis.rigidity_interval", FIELD(rigidity_interval), {}, atLeast(0, "0: off")},
      {"output.schedule", FIELD(schedule), {"strain", "steps", "log"}},
      {"output.interval", FIELD(interval), {}, above(0, "a schedule that never fires")},
      {"output.step_interval", FIELD(step_interval), {}, above(0, "a schedule that never fires")},
      {"output.per_decade", FIELD(per_decade), {}, above(0, "a schedule that never fires")},
      {"output.progress_seconds", FIELD(progress_seconds), {}, atLeast(0), nullptr, kResumable},
      {"output.snapshot_schedule", FIELD(snapshot_schedule), {"strain", "steps", "log"}},
      {"output.snapshot_interval", FIELD(snapshot_interval), {}, atLeast(0, "0: no snapshots")},
      {"output.snapshot_step_interval", FIELD(snapshot_step_interval), {}, above(0)},
      {"output.snapshot_per_decade", FIELD(snapshot_per_decade), {}, above(0)},
      {"output.checkpoint_minutes", FIELD(checkpoint_minutes), {}, atLeast(0, "0: only at the end"), nullptr, kResumable},
      {"output.checkpoint_steps", FIELD(checkpoint_steps), {}, atLeast(0, "0: off"), nullptr, kResumable},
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
      [&](auto field) {
        auto& value = field(s);
        using T = std::decay_t<decltype(value)>;
        if constexpr (std::is_same_v<T, long>) {
          if (!v.is_integer()) throw wrong("an integer");
          value = static_cast<long>(*v.value<int64_t>());
        } else if constexpr (std::is_same_v<T, double>) {
          if (!v.is_number()) throw wrong("a number");
          const double d = *v.value<double>();
          if (!std::isfinite(d)) throw InputError(where + ": key '" + key + "' must be finite");
          value = d;
        } else if constexpr (std::is_same_v<T, bool>) {
          if (!v.is_boolean()) throw wrong("a boolean (true or false)");
          value = *v.value<bool>();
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
            value = static_cast<T>(choice - it->choices.begin());  // the enumerators follow the words
          } else {
            value = str;
          }
        }
      },
      it->field);
  s.given.insert(key);
  s.where[key] = where;
}

// Keys not given that follow another key take its value.
void followKeys(Scene& s) {
  for (const KeyInfo& k : keyTable()) {
    if (!k.sameAs || s.given.count(k.name)) continue;
    const auto from = std::find_if(keyTable().begin(), keyTable().end(), [&](const KeyInfo& o) { return std::string(o.name) == k.sameAs; });
    std::visit([&](auto to) {
      std::visit([&](auto source) {
        using To = std::decay_t<decltype(to(s))>;
        using From = std::decay_t<decltype(source(s))>;
        if constexpr (std::is_same_v<To, From>) to(s) = source(s);
      }, from->field);
    }, k.field);
  }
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
      [&](auto field) {
        const auto& value = field(const_cast<Scene&>(s));
        using T = std::decay_t<decltype(value)>;
        if constexpr (std::is_same_v<T, bool>) {
          o << (value ? "true" : "false");
        } else if constexpr (std::is_same_v<T, std::string>) {
          o << toml::value<std::string>(value);
        } else if constexpr (std::is_enum_v<T>) {
          o << toml::value<std::string>(k.choices.at(static_cast<std::size_t>(value)));
        } else if constexpr (std::is_same_v<T, double>) {
          // the shortest text that reads back as the same double (0.2, not 0.20000000000000001)
          char text[64];
          const auto end = std::to_chars(text, text + sizeof text, value).ptr;
          const std::string t(text, end);
          o << t;
          if (t.find_first_of(".e") == std::string::npos && t.find("inf") == std::string::npos &&
              t.find("nan") == std::string::npos)
            o << ".0";
        } else {
          o << value;
        }
      },
      k.field);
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
        [&](auto field) {
          const auto& value = field(const_cast<Scene&>(s));
          using T = std::decay_t<decltype(value)>;
          if constexpr (std::is_same_v<T, long> || std::is_same_v<T, double>) v = static_cast<double>(value);
        },
        k.field);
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
  followKeys(s);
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
  followKeys(s);
  resolveDefaults(s);
  validateScene(s);
  return s;
}

Scene sceneFromText(const std::string& text, const std::string& where) {
  Scene s;
  s.source = where;
  toml::table t;
  try {
    t = toml::parse(text, where);
  } catch (const toml::parse_error& e) {
    throw InputError(where + ": " + std::string(e.description()));
  }
  walk(s, t, "", where);
  followKeys(s);
  resolveDefaults(s);
  validateScene(s);
  return s;
}

std::string resolvedToml(const Scene& s, bool withoutResumable) {
  std::string out, section;
  for (const auto& k : keyTable()) {
    const std::string name = k.name;
    const std::string sec = name.substr(0, name.find('.')), leaf = name.substr(name.find('.') + 1);
    if (sec != section) {
      out += (section.empty() ? "[" : "\n[") + sec + "]\n";
      section = sec;
    }
    if (withoutResumable && k.resumable) continue;
    if (name == "system.configuration" && s.configuration.empty()) {
      out += "# configuration = \"\"   (generated packing)\n";
      continue;
    }
    out += leaf + " = " + formatValue(s, k) + "\n";
  }
  return out;
}

}  // namespace thicket
