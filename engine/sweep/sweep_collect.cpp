// The sweep's tables: points.csv (what the grid asked for) and summary.csv (what each point measured).
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "engine/config/config.h"
#include "engine/files/atomic_file.h"
#include "engine/files/csv.h"
#include "engine/files/json_read.h"
#include "engine/core/errors.h"
#include "engine/sweep/sweep.h"

namespace thicket {
namespace {

namespace fs = std::filesystem;

std::string number(double v) {
  if (!std::isfinite(v)) return "nan";
  std::ostringstream o;
  o.precision(10);
  o << v;
  return o.str();
}

std::map<std::string, JsonValue> readJson(const fs::path& p) {
  std::map<std::string, JsonValue> m;
  std::ifstream f(p);
  if (!f) return m;
  std::stringstream text;
  text << f.rdbuf();
  if (!parseFlatJson(text.str(), &m)) m.clear();
  return m;
}

const char* kPointColumns[] = {"index", "run_dir", "d", "mu", "phi", "stress"};

}  // namespace

void writePointTable(const std::string& dir, const SweepSpec& spec, const std::vector<SweepPoint>& points) {
  std::ostringstream o;
  for (const char* c : kPointColumns) o << (c == kPointColumns[0] ? "" : ",") << c;
  for (const auto& k : spec.keys) o << "," << csvField(k);
  o << "\n";
  for (const SweepPoint& p : points) {
    o << p.index << "," << csvField(p.dir) << "," << p.d << "," << number(p.mu) << "," << number(p.phi) << ","
      << number(p.stress);
    for (const auto& s : p.sets) o << "," << csvField(s.substr(s.find('=') + 1));
    o << "\n";
  }
  writeFileAtomically((fs::path(dir) / "points.csv").string(), o.str());
}

std::vector<SweepPoint> readPointTable(const std::string& dir, std::vector<std::string>* keys) {
  const fs::path path = fs::path(dir) / "points.csv";
  std::ifstream f(path);
  if (!f) throw InputError(path.string() + ": no point table (is " + dir + " a sweep directory?)");
  std::string line;
  std::getline(f, line);
  const std::vector<std::string> head = csvSplit(line);
  if (head.size() < 6 || head[0] != "index" || head[1] != "run_dir")
    throw InputError(path.string() + ":1: expected the header index,run_dir,d,mu,phi,stress,...");
  keys->assign(head.begin() + 6, head.end());
  std::vector<SweepPoint> points;
  for (long n = 2; std::getline(f, line); ++n) {
    if (line.empty()) continue;
    const std::vector<std::string> v = csvSplit(line);
    if (v.size() != head.size())
      throw InputError(path.string() + ":" + std::to_string(n) + ": " + std::to_string(v.size()) + " fields, the header has " +
                       std::to_string(head.size()));
    SweepPoint p;
    try {
      p.index = std::stol(v[0]);
      p.d = std::stol(v[2]);
      p.mu = std::stod(v[3]);
      p.phi = std::stod(v[4]);
      p.stress = std::stod(v[5]);
    } catch (const std::exception&) {
      throw InputError(path.string() + ":" + std::to_string(n) + ": index, d, mu, phi, stress must be numbers");
    }
    p.dir = v[1];
    for (size_t k = 6; k < v.size(); ++k) {
      p.sets.push_back(head[k] + "=" + v[k]);
      p.labels.push_back(v[k]);
    }
    points.push_back(p);
  }
  return points;
}

std::string pointStatus(const std::string& pointDir, bool* hasCheckpoint) {
  const fs::path d(pointDir);
  *hasCheckpoint = fs::exists(d / "checkpoint.h5");
  const auto summary = readJson(d / "summary.json");
  if (summary.count("status") && summary.at("status").isString) return summary.at("status").text;
  const auto failed = readJson(d / "sweep_status.json");
  if (failed.count("status") && failed.at("status").isString) return failed.at("status").text;
  if (*hasCheckpoint) return "interrupted";
  return fs::exists(d / "rheo.h5") ? "started" : "pending";
}

long writeSweepSummary(const std::string& dir) {
  std::vector<std::string> keys;
  const std::vector<SweepPoint> points = readPointTable(dir, &keys);
  const char* averaged[] = {"eta_r", "eta_r_err", "Z_L", "Z_NL", "chi"};
  const char* extras[] = {"chi_err", "Z_L_err", "Z_NL_err", "activation", "activation_err", "sliding_fraction",
                          "sliding_fraction_err", "s_max_fraction_median", "alpha", "beta", "steps", "wall_seconds"};
  std::ostringstream o;
  o << "d,mu,phi,stress,eta_r,eta_r_err,Z_L,Z_NL,chi,strain,status,run_dir";
  for (const char* e : extras) o << "," << e;
  o << ",index";
  for (const auto& k : keys) o << "," << csvField(k);
  o << "\n";
  for (SweepPoint p : points) {
    const fs::path pd = fs::path(dir) / p.dir;
    if (fs::exists(pd / "scene.resolved.toml")) {  // an imported packing's own phi
      try {
        const Scene r = loadScene((pd / "scene.resolved.toml").string(), {});
        p.d = r.dimension;
        p.phi = r.phi;
      } catch (const InputError&) {}
    }
    bool checkpoint = false;
    const std::string status = pointStatus(pd.string(), &checkpoint);
    const auto s = readJson(pd / "summary.json");
    auto value = [&](const char* k) { return s.count(k) && !s.at(k).isNull && !s.at(k).isString ? s.at(k).number : NAN; };
    o << p.d << "," << number(p.mu) << "," << number(p.phi) << "," << number(p.stress);
    for (const char* k : averaged) o << "," << number(value(k));
    o << "," << number(value("strain")) << "," << csvField(status) << "," << csvField(p.dir);
    for (const char* e : extras) o << "," << number(value(e));
    o << "," << p.index;
    for (const auto& l : p.labels) o << "," << csvField(l);
    o << "\n";
  }
  writeFileAtomically((fs::path(dir) / "summary.csv").string(), o.str());
  return static_cast<long>(points.size());
}

}  // namespace thicket
