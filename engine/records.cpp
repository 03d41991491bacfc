#include "engine/records.h"

#include <cmath>

namespace thicket {

const std::vector<std::string>& observableNames() {
  static const std::vector<std::string> names = {
      "strain", "shear_rate", "viscosity", "shear_stress", "dt", "max_overlap", "Z", "Z_L", "Z_NL", "chi",
      "activation", "sliding_fraction", "contacts_frictionless", "contacts_locked", "contacts_sliding",
      "stress_hydrodynamic", "stress_contact", "stress_solvent", "normal_stress_difference_1", "pressure", "kn"};
  return names;
}

std::vector<double> recordValues(const RecordInput& in) {
  const Evaluation& ev = *in.ev;
  const double rate = ev.shearRate, unit = 6 * M_PI;  // internal stress -> sigma/sigma0
  const Mat3& S = ev.stress;
  const ContactCensus& c = in.census;
  return {in.strain,
          rate,
          unit * S(0, 2) / rate,
          unit * S(0, 2),
          in.dt,
          maxOverlap(*in.pairs),
          c.Z,
          c.ZL,
          c.ZNL,
          c.chi,
          c.activation,
          c.slidingFraction,
          static_cast<double>(c.frictionless),
          static_cast<double>(c.locked),
          static_cast<double>(c.sliding),
          unit * ev.parts.hydro.at(rate)(0, 2),
          unit * ev.parts.contact.at(rate)(0, 2),
          unit * rate * ev.parts.solvent1(0, 2),
          unit * (S(0, 0) - S(2, 2)),
          -unit * S.trace() / 3,
          in.kn};
}

}  // namespace thicket
