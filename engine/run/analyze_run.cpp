#include "engine/run/analyze_run.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "engine/analysis/pebble_game.h"
#include "engine/config/config.h"
#include "engine/core/errors.h"
#include "engine/files/json.h"
#include "engine/files/json_read.h"
#include "engine/io/h5_writer.h"
#include "engine/run/records.h"
#include "engine/run/run.h"
#include "engine/run/summary_fields.h"

namespace fs = std::filesystem;

namespace thicket {
namespace {

// rheo.h5 of an analysis: where the census stands (strain, shear rate, viscosity), then the census.
std::vector<SeriesInfo> analysisInfos() {
  std::vector<SeriesInfo> v = observableInfos();
  v.resize(3);  // strain, shear rate, viscosity
  const std::vector<SeriesInfo> census = censusInfos();
  v.insert(v.end(), census.begin(), census.end());
  return v;
}

// The rheology record nearest in strain to each census record.
std::vector<std::size_t> nearestRecords(const std::vector<double>& rheologyStrain, const std::vector<double>& strain) {
  std::vector<std::size_t> out;
  for (double s : strain) {
    const auto it = std::lower_bound(rheologyStrain.begin(), rheologyStrain.end(), s);
    std::size_t k = it - rheologyStrain.begin();
    if (k == rheologyStrain.size() || (k > 0 && std::abs(rheologyStrain[k - 1] - s) < std::abs(rheologyStrain[k] - s))) --k;
    out.push_back(k);
  }
  return out;
}

}  // namespace

FinishedRun finishedThicketRun(const std::string& dir, const Scene& scene) {
  FinishedRun r;
  r.source = dir;
  r.code = "thicket";
  const std::string rheo = dir + "/rheo.h5";
  std::vector<std::string> names = {"strain", "shear_rate", "viscosity", "contacts_frictionless", "contacts_locked",
                                    "contacts_sliding", "particles_contacting", "particles_non_rattler",
                                    "contacts_frictionless_non_rattler", "contacts_locked_non_rattler",
                                    "contacts_sliding_non_rattler", "contacts_rolling_locked", "contacts_rolling_sliding",
                                    "contacts_rolling_locked_non_rattler", "contacts_rolling_sliding_non_rattler"};
  const StoredObservables o = readObservables(rheo, names);
  for (const char* need : {"strain", "shear_rate", "viscosity"})
    if (!o.has(need)) throw InputError(rheo + ": no observable '" + need + "'");
  if (o.step.size() < 2) throw InputError(rheo + ": fewer than two records");
  r.rheology.strain = o.value.at("strain");
  r.rheology.time = o.time;
  r.rheology.shearRate = o.value.at("shear_rate");
  r.rheology.viscosity = o.value.at("viscosity");
  std::error_code ec;
  const bool traj = fs::exists(dir + "/traj.h5", ec);
  if (traj) r.networks = readContactNetworks(dir + "/traj.h5", &r.particles);
  const bool streamed = o.has("particles_non_rattler") && o.has("contacts_locked");
  if (streamed) {
    r.step = o.step;
    r.time = o.time;
    r.strain = r.rheology.strain;
    for (std::size_t k = 0; k < o.step.size(); ++k) {
      auto at = [&](const char* n) { return static_cast<int>(std::lround(o.value.at(n)[k])); };
      std::array<ZCounts, kZAverages> c;
      c[0].frictionless = c[1].frictionless = at("contacts_frictionless");
      c[0].locked = c[1].locked = at("contacts_locked");
      c[0].sliding = c[1].sliding = at("contacts_sliding");
      c[1].particles = at("particles_contacting");
      c[2].particles = at("particles_non_rattler");
      c[2].frictionless = at("contacts_frictionless_non_rattler");
      c[2].locked = at("contacts_locked_non_rattler");
      c[2].sliding = at("contacts_sliding_non_rattler");
      if (o.has("contacts_rolling_locked_non_rattler")) {  // written since rolling friction exists
        c[0].rollingLocked = c[1].rollingLocked = at("contacts_rolling_locked");
        c[0].rollingSliding = c[1].rollingSliding = at("contacts_rolling_sliding");
        c[2].rollingLocked = at("contacts_rolling_locked_non_rattler");
        c[2].rollingSliding = at("contacts_rolling_sliding_non_rattler");
      }
      r.counts.push_back(c);
    }
  } else if (r.networks.empty()) {
    throw InputError(rheo + ": written by a thicket without the streamed Z averages, and no traj.h5 contact "
                     "snapshots to count from");
  }
  // the particle count: the traj.h5 radii, else the resolved scene's n
  r.dimension = static_cast<int>(scene.dimension);
  if (r.particles == 0) r.particles = static_cast<int>(scene.n);
  for (auto& c : r.counts) c[0].particles = r.particles;
  if (r.networks.empty() && fs::exists(dir + "/rigidity.h5", ec)) {
    const StoredObservables g = readObservables(dir + "/rigidity.h5", {"strain", "s_max_fraction"});
    if (g.has("strain") && g.has("s_max_fraction")) {
      r.rigidityStrain = g.value.at("strain");
      r.sMaxFraction = g.value.at("s_max_fraction");
    }
  }
  std::ifstream summary(dir + "/summary.json");  // the run's own status (a run still going has none yet)
  std::stringstream text;
  text << summary.rdbuf();
  std::map<std::string, JsonValue> j;
  if (parseFlatJson(text.str(), &j) && j.count("status") && j["status"].isString) r.status = j["status"].text;
  return r;
}

FinishedRun finishedLfdemRun(const LfdemRun& l) {
  FinishedRun r;
  r.source = l.dataFile;
  r.code = "LF_DEM";
  r.dimension = l.dimension;
  r.particles = l.particles;
  r.rheology.strain = l.strain;
  r.rheology.time = l.time;
  r.rheology.shearRate = l.shearRate;
  r.rheology.viscosity = l.viscosity;
  r.networks = l.networks;
  return r;
}

int analyzeFinishedRun(FinishedRun r, const Scene& s, const std::string& outDir, const std::string& version) {
  const CensusOptions options{chiWeightsOf(s), s.sliding_is_locked, s.z_average,
                              static_cast<int>(s.rattler_contacts)};
  std::vector<ContactCensus> census;
  if (s.labels == ContactLabels::kLfdemOutput) {
    if (r.code == "LF_DEM") {
      std::fprintf(stderr, "note: analysis.labels = \"lfdem_output\": an LF_DEM run's int_ files already carry those labels\n");
    } else {
      const bool forces = std::all_of(r.networks.begin(), r.networks.end(),
                                      [](const ContactNetwork& n) { return n.state.empty() || !n.normalForce.empty(); });
      if (r.networks.empty() || !forces)
        throw InputError(r.source + ": analysis.labels = \"lfdem_output\" needs the contact snapshots of traj.h5 "
                         "(output.snapshot_interval), with their forces");
      const friction::Parameters law = modelOf(s).frictionLaw;
      for (ContactNetwork& n : r.networks) n.state = lfdemOutputStates(n.state, n.normalForce, n.tangentialForce, law);
      r.counts.clear();  // the streamed counts were taken with the law's labels: count the snapshots
      r.step.clear();
      r.time.clear();
      r.strain.clear();
    }
  }
  if (!r.counts.empty()) {
    for (const auto& c : r.counts) {
      ZCounts by[kZAverages];
      std::copy(c.begin(), c.end(), by);
      census.push_back(censusFromCounts(by, options));
    }
  } else {
    for (const ContactNetwork& n : r.networks) {
      census.push_back(contactCensus(n.i, n.j, n.state, r.particles, options));
      r.step.push_back(n.step);
      r.time.push_back(n.time);
      r.strain.push_back(n.strain);
    }
  }
  if (census.empty()) throw InputError(r.source + ": no contact records to analyse");
  fs::create_directories(outDir);
  const std::string resolved = resolvedToml(s) + "\n# analysed by thicket analyze from " + r.source + " (" + r.code + ")\n";
  const std::vector<std::size_t> at = nearestRecords(r.rheology.strain, r.strain);
  History h;  // the census series on the census records
  {
    ObservableWriter out(outDir + "/rheo.h5", analysisInfos(), resolved, version);
    for (std::size_t k = 0; k < census.size(); ++k) {
      const ContactCensus& c = census[k];
      std::vector<double> v = {r.strain[k], r.rheology.shearRate[at[k]], r.rheology.viscosity[at[k]]};
      const std::vector<double> tail = censusValues(c);
      v.insert(v.end(), tail.begin(), tail.end());
      out.append(r.step[k], r.time[k], v);
      h.strain.push_back(r.strain[k]);
      h.time.push_back(r.time[k]);
      h.ZL.push_back(c.ZL);
      h.ZNL.push_back(c.ZNL);
      h.chi.push_back(c.chi);
      h.activation.push_back(c.activation);
      h.sliding.push_back(c.slidingFraction);
    }
    out.flush();
  }
  // the pebble game on every network (2D), or the stored one
  if (r.dimension == 2 && !r.networks.empty()) {
    ObservableWriter rig(outDir + "/rigidity.h5", rigidityInfos(), resolved, version);
    for (const ContactNetwork& n : r.networks) {
      std::vector<RigidContact> bonds;
      for (std::size_t p = 0; p < n.i.size(); ++p)
        if (bondsOfState(n.state[p]) > 0) bonds.push_back({n.i[p], n.j[p], bondsOfState(n.state[p])});
      const std::vector<double> values = rigidityValues(n.strain, playPebbleGame(r.particles, bonds), r.particles);
      rig.append(n.step, n.time, values);
      r.rigidityStrain.push_back(n.strain);
      r.sMaxFraction.push_back(values[2]);
    }
    rig.flush();
  }
  // steady-state averages over strain >= first record + transient
  const double transientEnd = r.rheology.strain.front() + s.transient;
  const bool stressControlled = s.control == Control::kStress;
  const SteadyValue eta = steadyViscosity(r.rheology, transientEnd, stressControlled, s.stress);
  JsonObject j;
  j.string("status", r.status).string("analyzed_from", r.source).string("code", r.code);
  j.number("strain", r.rheology.strain.back() - r.rheology.strain.front());
  j.integer("particles", r.particles).integer("dimension", r.dimension);
  j.number("mu", s.friction.mu).number("stress", s.stress);
  putViscosity(j, eta);
  putCensusAverages(j, h, transientEnd);
  for (int a = 0; a < kZAverages; ++a) {  // chi of every average, so that one analysis compares them
    std::vector<double> chi;
    for (const ContactCensus& c : census) chi.push_back(c.by[a].chi);
    putSteady(j, std::string("chi_") + zAverageName(static_cast<ZAverage>(a)), steadyAverage(h, chi, transientEnd));
  }
  putSMaxMedian(j, r.rigidityStrain, r.sMaxFraction, transientEnd, 1e-9);
  j.number("alpha", options.weights.alpha).number("beta", options.weights.beta).string("z_average", choiceText(s, "analysis.z_average"));
  j.integer("rattler_contacts", s.rattler_contacts).integer("census_records", static_cast<long>(census.size()));
  j.writeAtomically(outDir + "/summary.json");
  std::printf("analyzed %s (%s, %dD, N = %d): %zu census records\n", r.source.c_str(), r.code.c_str(), r.dimension,
              r.particles, census.size());
  if (eta.hasError) std::printf("eta_r = %.6g +- %.3g\n", eta.value, eta.error);
  else if (eta.ok) std::printf("eta_r = %.6g (%s)\n", eta.value, eta.note.c_str());
  else std::printf("eta_r: none (%s)\n", eta.note.c_str());
  std::printf("output: %s\n", outDir.c_str());
  return 0;
}


}  // namespace thicket
