#include "engine/run/records.h"

#include <cmath>

namespace thicket {

namespace {

constexpr double kStressUnit = 6 * M_PI;  // internal stress -> sigma/sigma0
const ZCounts& average(const ContactCensus& c, ZAverage a) { return c.by[static_cast<int>(a)]; }
double rate(const RecordInput& in) { return in.ev->shearRate; }

#define ON(expr) [](const RecordInput& in) -> double { return expr; }
#define CENSUS(expr) [](const ContactCensus& c) -> double { return expr; }
#define PEBBLES(expr) [](const RigidityInput& in) -> double { return expr; }
constexpr ZAverage kAll = ZAverage::kAll, kContacting = ZAverage::kContacting, kBackbone = ZAverage::kNonRattler;

}  // namespace

// The streams of rheo.h5 and rigidity.h5, in their order: name, unit, what it is, and how a record gets it.
// Records, the H5MD attributes, `thicket streams` and docs/outputs.md's table come from these tables alone.
const std::vector<Stream<RecordInput>>& rheologyStreams() {
  static const std::vector<Stream<RecordInput>> t = {
      {{"strain", "1", "shear strain since the start of the run"}, ON(in.strain)},
      {{"shear_rate", "sigma0/eta0", "shear rate"}, ON(rate(in))},
      {{"viscosity", "eta0", "relative viscosity eta_r = shear stress / shear rate"},
       ON(kStressUnit * in.ev->stress(0, 2) / rate(in))},
      {{"shear_stress", "sigma0", "x z stress"}, ON(kStressUnit * in.ev->stress(0, 2))},
      {{"dt", "eta0/sigma0", "the step taken to this record"}, ON(in.dt)},
      {{"max_overlap", "abar", "largest overlap -xi over contacts"}, ON(maxOverlap(*in.pairs))},
      {{"stress_hydrodynamic", "sigma0", "x z stress of lubrication (the split sums to shear_stress)"},
       ON(kStressUnit * in.ev->parts.hydro.at(rate(in))(0, 2))},
      {{"stress_contact", "sigma0", "x z stress of contact springs and dashpots"},
       ON(kStressUnit * in.ev->parts.contact.at(rate(in))(0, 2))},
      {{"stress_repulsion", "sigma0", "x z stress r F_R of the repulsion (repulsive-force model; 0 when off)"},
       ON(kStressUnit * in.ev->parts.repulsion.at(rate(in))(0, 2))},
      {{"stress_solvent", "sigma0", "x z stress of the solvent (with the Einstein term when on)"},
       ON(kStressUnit * rate(in) * in.ev->parts.solvent1(0, 2))},
      {{"normal_stress_difference_1", "sigma0", "N1 = S_xx - S_zz"},
       ON(kStressUnit * (in.ev->stress(0, 0) - in.ev->stress(2, 2)))},
      {{"pressure", "sigma0", "-trace(S)/3"}, ON(-kStressUnit * in.ev->stress.trace() / 3)},
      {{"kn", "F0/a", "the contact stiffness in use"}, ON(in.kn)},
      {{"flow_margin", "1", "stress control: strain advanced over the stopped-flow window / what the mean rate gives "
                            "(jammed at 0.01; NaN until judged)"},
       ON(in.flowMargin)},
  };
  return t;
}

const std::vector<Stream<ContactCensus>>& censusStreams() {
  static const std::vector<Stream<ContactCensus>> t = {
      {{"Z", "1", "contacts per particle, over the particles analysis.z_average names"}, CENSUS(c.Z)},
      {{"Z_L", "1", "locked (state 2) contacts per particle, same average"}, CENSUS(c.ZL)},
      {{"Z_NL", "1", "frictionless and sliding (states 1, 3) contacts per particle, same average"}, CENSUS(c.ZNL)},
      {{"chi", "1", "constraint ratio alpha Z_NL + beta Z_L, same average"}, CENSUS(c.chi)},
      {{"activation", "1", "Z_L / (Z_L + Z_NL)"}, CENSUS(c.activation)},
      {{"sliding_fraction", "1", "N_3 / (N_1 + N_2 + N_3) over the same particles"}, CENSUS(c.slidingFraction)},
      {{"contacts_frictionless", "1", "contacts in state 1, all particles"}, CENSUS(c.frictionless)},
      {{"contacts_locked", "1", "contacts in state 2, all particles"}, CENSUS(c.locked)},
      {{"contacts_sliding", "1", "contacts in state 3, all particles"}, CENSUS(c.sliding)},
      {{"contacts_rolling_locked", "1", "contacts whose rolling spring holds (rolling friction), all particles"},
       CENSUS(c.rollingLocked)},
      {{"contacts_rolling_sliding", "1", "contacts rolling at the rolling cap, all particles"}, CENSUS(c.rollingSliding)},
      {{"Z_RL", "1", "rolling-locked contacts per particle, over the particles analysis.z_average names"}, CENSUS(c.ZRL)},
      {{"Z_all", "1", "Z over all particles"}, CENSUS(average(c, kAll).Z)},
      {{"Z_L_all", "1", "Z_L over all particles"}, CENSUS(average(c, kAll).ZL)},
      {{"Z_NL_all", "1", "Z_NL over all particles"}, CENSUS(average(c, kAll).ZNL)},
      {{"chi_all", "1", "chi over all particles"}, CENSUS(average(c, kAll).chi)},
      {{"Z_contacting", "1", "Z over particles with a contact"}, CENSUS(average(c, kContacting).Z)},
      {{"Z_L_contacting", "1", "Z_L over particles with a contact"}, CENSUS(average(c, kContacting).ZL)},
      {{"Z_NL_contacting", "1", "Z_NL over particles with a contact"}, CENSUS(average(c, kContacting).ZNL)},
      {{"chi_contacting", "1", "chi over particles with a contact"}, CENSUS(average(c, kContacting).chi)},
      {{"Z_non_rattler", "1", "Z over non-rattlers"}, CENSUS(average(c, kBackbone).Z)},
      {{"Z_L_non_rattler", "1", "Z_L over non-rattlers"}, CENSUS(average(c, kBackbone).ZL)},
      {{"Z_NL_non_rattler", "1", "Z_NL over non-rattlers"}, CENSUS(average(c, kBackbone).ZNL)},
      {{"chi_non_rattler", "1", "chi over non-rattlers"}, CENSUS(average(c, kBackbone).chi)},
      {{"particles_contacting", "1", "particles with a contact"}, CENSUS(average(c, kContacting).particles)},
      {{"particles_non_rattler", "1", "non-rattlers (analysis.rattler_contacts)"}, CENSUS(average(c, kBackbone).particles)},
      {{"contacts_frictionless_non_rattler", "1", "state-1 contacts between non-rattlers"},
       CENSUS(average(c, kBackbone).frictionless)},
      {{"contacts_locked_non_rattler", "1", "state-2 contacts between non-rattlers"}, CENSUS(average(c, kBackbone).locked)},
      {{"contacts_sliding_non_rattler", "1", "state-3 contacts between non-rattlers"}, CENSUS(average(c, kBackbone).sliding)},
      {{"contacts_rolling_locked_non_rattler", "1", "rolling-locked contacts between non-rattlers"},
       CENSUS(average(c, kBackbone).rollingLocked)},
      {{"contacts_rolling_sliding_non_rattler", "1", "rolling-sliding contacts between non-rattlers"},
       CENSUS(average(c, kBackbone).rollingSliding)},
  };
  return t;
}

const std::vector<Stream<RigidityInput>>& rigidityStreams() {
  static const std::vector<Stream<RigidityInput>> t = {
      {{"strain", "1", "shear strain of the snapshot"}, PEBBLES(in.strain)},
      {{"s_max", "1", "particles in the largest rigid cluster"}, PEBBLES(in.result->sMax())},
      {{"s_max_fraction", "1", "s_max / N"}, PEBBLES(static_cast<double>(in.result->sMax()) / in.particles)},
      {{"rigid_clusters", "1", "rigid clusters (two particles or more)"}, PEBBLES(in.result->clusterSizes.size())},
      {{"redundant_bonds", "1", "bonds the (3,3) game could not cover"}, PEBBLES(in.result->redundantBonds)},
      {{"free_pebbles", "1", "pebbles left free: the network's floppy modes"}, PEBBLES(in.result->freePebbles)},
      {{"bonds", "1", "bonds played: 2 per locked contact, 1 per sliding one"}, PEBBLES(in.result->bonds)},
  };
  return t;
}

namespace {

template <class In>
void appendInfos(std::vector<SeriesInfo>& out, const std::vector<Stream<In>>& t) {
  for (const Stream<In>& s : t) out.push_back({s.info.name, s.info.unit, s.info.description});
}
template <class In>
void appendValues(std::vector<double>& out, const std::vector<Stream<In>>& t, const In& in) {
  for (const Stream<In>& s : t) out.push_back(s.value(in));
}

}  // namespace

std::vector<SeriesInfo> observableInfos() {
  std::vector<SeriesInfo> v;
  appendInfos(v, rheologyStreams());
  appendInfos(v, censusStreams());
  return v;
}

std::vector<SeriesInfo> censusInfos() {
  std::vector<SeriesInfo> v;
  appendInfos(v, censusStreams());
  return v;
}

std::vector<SeriesInfo> rigidityInfos() {
  std::vector<SeriesInfo> v;
  appendInfos(v, rigidityStreams());
  return v;
}

std::vector<double> censusValues(const ContactCensus& c) {
  std::vector<double> v;
  appendValues(v, censusStreams(), c);
  return v;
}

std::vector<double> rigidityValues(double strain, const RigidityResult& r, int particles) {
  std::vector<double> v;
  appendValues(v, rigidityStreams(), RigidityInput{strain, &r, particles});
  return v;
}

std::vector<double> recordValues(const RecordInput& in) {
  std::vector<double> v;
  appendValues(v, rheologyStreams(), in);
  appendValues(v, censusStreams(), in.census);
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
