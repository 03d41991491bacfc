#include "engine/run/records.h"

#include <cmath>

namespace thicket {

const std::vector<std::string>& censusNames() {
  static const std::vector<std::string> names = {
      "Z", "Z_L", "Z_NL", "chi", "activation", "sliding_fraction", "contacts_frictionless", "contacts_locked",
      "contacts_sliding",
      // every Z average (analysis.z_average picks the one above), and the counts that rebuild them
      "Z_all", "Z_L_all", "Z_NL_all", "chi_all", "Z_contacting", "Z_L_contacting", "Z_NL_contacting", "chi_contacting",
      "Z_non_rattler", "Z_L_non_rattler", "Z_NL_non_rattler", "chi_non_rattler", "particles_contacting",
      "particles_non_rattler", "contacts_frictionless_non_rattler", "contacts_locked_non_rattler",
      "contacts_sliding_non_rattler"};
  return names;
}

std::vector<double> censusValues(const ContactCensus& c) {
  std::vector<double> v = {c.Z, c.ZL, c.ZNL, c.chi, c.activation, c.slidingFraction, static_cast<double>(c.frictionless),
                           static_cast<double>(c.locked), static_cast<double>(c.sliding)};
  for (const ZCounts& z : c.by) v.insert(v.end(), {z.Z, z.ZL, z.ZNL, z.chi});
  const ZCounts& contacting = c.by[static_cast<int>(ZAverage::kContacting)];
  const ZCounts& backbone = c.by[static_cast<int>(ZAverage::kNonRattler)];
  v.insert(v.end(), {static_cast<double>(contacting.particles), static_cast<double>(backbone.particles),
                     static_cast<double>(backbone.frictionless), static_cast<double>(backbone.locked),
                     static_cast<double>(backbone.sliding)});
  return v;
}

const std::vector<std::string>& observableNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n = {"strain", "shear_rate", "viscosity", "shear_stress", "dt", "max_overlap",
                                  "stress_hydrodynamic", "stress_contact", "stress_solvent",
                                  "normal_stress_difference_1", "pressure", "kn"};
    n.insert(n.end(), censusNames().begin(), censusNames().end());
    return n;
  }();
  return names;
}

const std::vector<std::string>& rigidityNames() {
  static const std::vector<std::string> n = {"strain",          "s_max",        "s_max_fraction", "rigid_clusters",
                                             "redundant_bonds", "free_pebbles", "bonds"};
  return n;
}

std::vector<double> rigidityValues(double strain, const RigidityResult& r, int particles) {
  return {strain,
          static_cast<double>(r.sMax()),
          static_cast<double>(r.sMax()) / particles,
          static_cast<double>(r.clusterSizes.size()),
          static_cast<double>(r.redundantBonds),
          static_cast<double>(r.freePebbles),
          static_cast<double>(r.bonds)};
}

std::vector<double> recordValues(const RecordInput& in) {
  const Evaluation& ev = *in.ev;
  const double rate = ev.shearRate, unit = 6 * M_PI;  // internal stress -> sigma/sigma0
  const Mat3& S = ev.stress;
  std::vector<double> v = {in.strain,
                           rate,
                           unit * S(0, 2) / rate,
                           unit * S(0, 2),
                           in.dt,
                           maxOverlap(*in.pairs),
                           unit * ev.parts.hydro.at(rate)(0, 2),
                           unit * ev.parts.contact.at(rate)(0, 2),
                           unit * rate * ev.parts.solvent1(0, 2),
                           unit * (S(0, 0) - S(2, 2)),
                           -unit * S.trace() / 3,
                           in.kn};
  const std::vector<double> census = censusValues(in.census);
  v.insert(v.end(), census.begin(), census.end());
  return v;
}

ContactSnapshot contactSnapshot(const PairSet& p, const std::vector<int>& label) {
  ContactSnapshot c;
  for (int k = 0; k < p.size(); ++k) {
    if (p.kind[k] != PairKind::kContact) continue;
    const int i = p.list.first[k], j = p.list.second[k];
    const int li = label.empty() ? i : label[i], lj = label.empty() ? j : label[j];
    const double sign = li < lj ? 1.0 : -1.0;  // i < j in input labels; the tangential force is on i
    c.i.push_back(std::min(li, lj));
    c.j.push_back(std::max(li, lj));
    c.state.push_back(p.state[k]);
    c.normalForce.push_back(p.normalForce[k]);
    c.gap.push_back(p.gap[k]);
    for (int d = 0; d < 3; ++d) c.tangentialForce.push_back(sign * p.tangential[k][d]);
  }
  return c;
}

std::vector<double> flatten(const std::vector<Vec3>& v) {
  std::vector<double> out;
  out.reserve(3 * v.size());
  for (const Vec3& x : v) out.insert(out.end(), {x.x(), x.y(), x.z()});
  return out;
}

}  // namespace thicket
