// thicket fit SUMMARY.csv: reads the sweep's steady-state points, runs the collapse fit of docs/analysis.md §4
// per mu and jointly, writes fit.json and landscape.h5 (docs/outputs.md, docs/commands.md).
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>

#include "engine/analysis/analyzer.h"
#include "engine/analysis/collapse_fit.h"
#include "engine/app/commands.h"
#include "engine/files/csv.h"
#include "engine/io/h5_writer.h"
#include "engine/files/json.h"
#include "engine/core/errors.h"

namespace thicket {
namespace {

namespace fs = std::filesystem;

struct FitInput {
  int dimension = 0;
  std::map<double, std::vector<FitPoint>> perMu;
  long rows = 0, droppedNan = 0, droppedStatus = 0;
};

FitInput readFitInput(const std::string& path, const std::string& statusFilter) {
  std::ifstream f(path);
  if (!f) throw InputError(path + ": cannot open");
  std::string line;
  if (!std::getline(f, line)) throw InputError(path + ": empty file (expected a header line)");
  const std::vector<std::string> head = csvSplit(line);
  std::map<std::string, size_t> col;
  for (size_t k = 0; k < head.size(); ++k) col[head[k]] = k;
  std::string missing;
  for (const char* c : {"d", "mu", "eta_r", "Z_L", "Z_NL"})
    if (!col.count(c)) missing += std::string(missing.empty() ? "" : ", ") + c;
  if (!missing.empty())
    throw InputError(path + ":1: missing column(s) " + missing + " (a sweep's summary.csv has d,mu,phi,stress,eta_r,...)");
  const bool hasStatus = col.count("status") > 0;
  FitInput in;
  std::set<int> dims;
  for (long n = 2; std::getline(f, line); ++n) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const std::vector<std::string> v = csvSplit(line);
    if (v.size() != head.size())
      throw InputError(path + ":" + std::to_string(n) + ": " + std::to_string(v.size()) + " fields, the header has " +
                       std::to_string(head.size()));
    ++in.rows;
    if (hasStatus && !statusFilter.empty() && v[col["status"]] != statusFilter) {
      ++in.droppedStatus;
      continue;
    }
    auto num = [&](const char* c) {
      const std::string& s = v[col[c]];
      char* end = nullptr;
      const double x = std::strtod(s.c_str(), &end);
      if (s.empty() || *end != '\0')
        throw InputError(path + ":" + std::to_string(n) + ": column " + c + ": '" + s + "' is not a number");
      return x;
    };
    const double d = num("d"), mu = num("mu"), eta = num("eta_r"), zl = num("Z_L"), znl = num("Z_NL");
    if (!std::isfinite(eta) || !std::isfinite(zl) || !std::isfinite(znl) || !std::isfinite(mu) || eta <= 0) {
      ++in.droppedNan;
      continue;
    }
    if (d != 2 && d != 3) throw InputError(path + ":" + std::to_string(n) + ": column d must be 2 or 3");
    dims.insert(static_cast<int>(d));
    in.perMu[mu].push_back({znl, zl, std::log10(eta)});
  }
  if (dims.size() > 1) throw InputError(path + ": rows of both 2D and 3D; fit one dimension at a time");
  if (in.perMu.empty())
    throw InputError(path + ": no usable rows (" + std::to_string(in.rows) + " rows, " + std::to_string(in.droppedNan) +
                     " without finite eta_r, Z_L, Z_NL, " + std::to_string(in.droppedStatus) + " with another status)");
  in.dimension = *dims.begin();
  return in;
}

}  // namespace

int fitCommand(const FitRequest& request) {
  FitRequest q = request;
  if (q.grid < 3 || q.grid > 2001) throw InputError("thicket fit --grid must be between 3 and 2001");
  if (!(q.bestFraction > 0 && q.bestFraction <= 1)) throw InputError("thicket fit --best-fraction must be in (0, 1]");
  if (!(q.tailQuantile >= 0 && q.tailQuantile < 1)) throw InputError("thicket fit --tail-quantile must be in [0, 1)");
  if (q.tailMinPoints < 2) throw InputError("thicket fit --tail-min-points must be at least 2 (a line needs two points)");
  const FitInput in = readFitInput(q.summary, q.statusFilter);
  const double d = in.dimension;
  if (std::isnan(q.alphaLo)) q.alphaLo = 1 / (2 * d) - 0.05;
  if (std::isnan(q.alphaHi)) q.alphaHi = 1 / (2 * d) + 0.05;
  if (std::isnan(q.betaLo)) q.betaLo = 1 / (2 * d) - 0.03;
  if (std::isnan(q.betaHi)) q.betaHi = 1 / (d + 1) + 0.03;
  if (!(q.alphaLo < q.alphaHi) || !(q.betaLo < q.betaHi) || q.alphaLo <= 0 || q.betaLo <= 0)
    throw InputError("thicket fit: the alpha and beta ranges must be increasing and positive");
  if (in.droppedNan)
    std::fprintf(stderr, "warning: %s: dropped %ld of %ld rows without a finite eta_r, Z_L or Z_NL\n", q.summary.c_str(),
                 in.droppedNan, in.rows);
  if (in.droppedStatus)
    std::fprintf(stderr, "warning: %s: dropped %ld of %ld rows whose status is not '%s' (--status \"\" keeps them)\n",
                 q.summary.c_str(), in.droppedStatus, in.rows, q.statusFilter.c_str());
  const std::string out = q.outDir.empty() ? fs::path(q.summary).parent_path().string() : q.outDir;
  const std::string dir = out.empty() ? "." : out;
  std::error_code ec;
  fs::create_directories(dir, ec);
  const double logEtaMax = std::log10(in.dimension == 2 ? 3e4 : 1e4);
  const JammingTable table = JammingTable::builtIn();

  std::vector<double> mus;
  std::vector<std::vector<FitPoint>> points;
  std::vector<BestFit> first;
  std::vector<std::vector<double>> losses;
  std::vector<double> thresholds;
  Landscape axes;
  for (const auto& [mu, p] : in.perMu) {
    const double threshold = tailThreshold(p, q.tailQuantile, q.tailMinPoints);
    const Landscape l = lossLandscape(p, q.alphaLo, q.alphaHi, q.betaLo, q.betaHi, q.grid, threshold, logEtaMax);
    mus.push_back(mu);
    points.push_back(p);
    thresholds.push_back(threshold);
    first.push_back(weightedMoments(l, q.bestFraction));
    losses.push_back(l.loss);
    if (axes.alpha.empty()) {
      axes.alpha = l.alpha;
      axes.beta = l.beta;
    }
    if (p.size() < 4) std::fprintf(stderr, "warning: mu = %g has only %zu points; its fit is poorly determined\n", mu, p.size());
  }
  const JointFit joint = secondLayer(points, first, q.restarts, static_cast<std::uint64_t>(q.seed));

  JsonObject j, perMu;
  j.integer("d", in.dimension).integer("rows", in.rows).integer("rows_used", in.rows - in.droppedNan - in.droppedStatus);
  j.integer("rows_dropped_nan", in.droppedNan).integer("rows_dropped_status", in.droppedStatus);
  j.number("log10_eta_max", logEtaMax);
  char rule[256];
  std::snprintf(rule, sizeof rule, "points with log10 eta_r above the %g-quantile of that mu's data, at least %d of them",
                q.tailQuantile, q.tailMinPoints);
  j.string("tail_rule", rule);
  std::snprintf(rule, sizeof rule,
                "weighted moments of the landscape, w = exp(-(L - L_min)/T), T = the loss spread of the best %g of the "
                "grid points", q.bestFraction);
  j.string("error_rule", rule);
  j.numbers("alpha_range", std::vector<double>{q.alphaLo, q.alphaHi}).numbers("beta_range", std::vector<double>{q.betaLo, q.betaHi});
  j.integer("grid", q.grid).string("jamming_table", table.source());
  for (size_t k = 0; k < mus.size(); ++k) {
    const BestFit& b = first[k];
    const double at = 1.0 / (2 * in.dimension), bt = 1.0 / table.contactNumber(in.dimension, mus[k]);
    const LossTerms l0 = fitLoss(points[k], b.alpha0, b.beta0, thresholds[k], logEtaMax);
    const LossTerms lt = fitLoss(points[k], at, bt, thresholds[k], logEtaMax);
    JsonObject m;
    m.number("mu", mus[k]).integer("points", static_cast<long>(points[k].size()));
    m.number("alpha0", b.alpha0).number("beta0", b.beta0).number("alpha0_err", b.alphaErr).number("beta0_err", b.betaErr);
    m.number("alpha_beta_covariance", b.covariance);
    m.number("alpha", joint.alpha[k]).number("beta", joint.beta[k]);
    m.number("alpha_theory", at).number("beta_theory", bt);
    m.number("loss", l0.total).number("loss_collapse", l0.collapse).number("loss_diverge", l0.diverge);
    m.number("loss_min_grid", b.lossMin).number("alpha_at_min", b.alphaAtMin).number("beta_at_min", b.betaAtMin);
    m.number("loss_theory", lt.total).number("temperature", b.temperature);
    m.number("tail_threshold_log10_eta", thresholds[k]).integer("tail_points", l0.tailPoints);
    char key[32];
    std::snprintf(key, sizeof key, "%g", mus[k]);
    perMu.object(key, m);
  }
  j.object("per_mu", perMu);
  j.number("second_layer_loss", joint.loss).number("second_layer_smoothness", joint.smoothness);
  j.integer("second_layer_evaluations", joint.evaluations).integer("second_layer_restarts", q.restarts);
  j.string("landscape", "landscape.h5");
  const std::string jsonPath = (fs::path(dir) / "fit.json").string();
  writeLandscapes((fs::path(dir) / "landscape.h5").string(), axes.alpha, axes.beta, mus, losses);
  j.writeAtomically(jsonPath);
  std::printf("%-6s %8s %8s %8s %8s %8s %8s %8s %8s\n", "mu", "alpha0", "+-", "beta0", "+-", "alpha", "beta", "1/2d", "1/Z_J");
  for (size_t k = 0; k < mus.size(); ++k)
    std::printf("%-6g %8.4f %8.4f %8.4f %8.4f %8.4f %8.4f %8.4f %8.4f\n", mus[k], first[k].alpha0, first[k].alphaErr,
                first[k].beta0, first[k].betaErr, joint.alpha[k], joint.beta[k], 1.0 / (2 * in.dimension),
                1.0 / table.contactNumber(in.dimension, mus[k]));
  std::printf("second-layer loss %.5f; wrote %s and %s/landscape.h5\n", joint.loss, jsonPath.c_str(), dir.c_str());
  return 0;
}

}  // namespace thicket
