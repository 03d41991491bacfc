// One record of rheo.h5: the observables of an evaluation and the contact census, in a fixed order.
#pragma once
#include <string>
#include <vector>

#include "engine/analysis/analyzer.h"
#include "engine/physics/dynamics.h"
#include "engine/io/h5_writer.h"
#include "engine/analysis/pebble_game.h"

namespace thicket {

const std::vector<std::string>& observableNames();
// The analyzer's part of a record (a subset of observableNames(), in this order), and its values.
const std::vector<std::string>& censusNames();
std::vector<double> censusValues(const ContactCensus& census);
// The records of rigidity.h5 (2D pebble game).
const std::vector<std::string>& rigidityNames();
std::vector<double> rigidityValues(double strain, const RigidityResult& result, int particles);

struct RecordInput {
  const Evaluation* ev;
  const PairSet* pairs;
  int particles;
  double strain, dt, kn;
  ContactCensus census;
};

// Values in the order of observableNames(); stresses in units of sigma0.
std::vector<double> recordValues(const RecordInput& in);

// The live contacts (state >= 1) for traj.h5: pair indices, state, spring normal force, tangential force (on
// i), gap. With a label (Packing::label) the indices are input indices, i < j, the force turned with the pair.
ContactSnapshot contactSnapshot(const PairSet& pairs, const std::vector<int>& label = {});
// Flattens 3-vectors for the trajectory writer.
std::vector<double> flatten(const std::vector<Vec3>& v);

}  // namespace thicket
