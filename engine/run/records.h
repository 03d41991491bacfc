// One record of rheo.h5: the observables of an evaluation and the contact census, in a fixed order.
#pragma once
#include <cmath>
#include <string>
#include <vector>

#include "engine/analysis/analyzer.h"
#include "engine/physics/dynamics.h"
#include "engine/io/h5_writer.h"
#include "engine/analysis/pebble_game.h"

namespace thicket {

struct RecordInput {
  const Evaluation* ev;
  const PairSet* pairs;
  int particles;
  double strain, dt, kn;
  ContactCensus census;
  double flowMargin = NAN;  // the stopped-flow rule's advance over what the mean rate gives (NaN: not judged)
};
struct RigidityInput {
  double strain;
  const RigidityResult* result;
  int particles;
};

// A streamed observable: its name, unit and meaning (written as H5MD attributes, listed by `thicket
// streams` and docs/outputs.md) and how a record computes it.
struct StreamText {
  const char *name, *unit, *description;
};
template <class In>
struct Stream {
  StreamText info;
  double (*value)(const In&);
};
// rheo.h5: the rheology, then the contact census; rigidity.h5: the pebble game (2D).
const std::vector<Stream<RecordInput>>& rheologyStreams();
const std::vector<Stream<ContactCensus>>& censusStreams();
const std::vector<Stream<RigidityInput>>& rigidityStreams();

// The series of each file, in order, and one record's values in that order (stresses in units of sigma0).
std::vector<SeriesInfo> observableInfos();
std::vector<SeriesInfo> censusInfos();
std::vector<SeriesInfo> rigidityInfos();
std::vector<double> recordValues(const RecordInput& in);
std::vector<double> censusValues(const ContactCensus& census);
std::vector<double> rigidityValues(double strain, const RigidityResult& result, int particles);

// The live contacts (state >= 1) for traj.h5: pair indices, state, spring normal force, tangential force (on
// i), gap. With a label (Packing::label) the indices are input indices, i < j, the force turned with the pair.
ContactSnapshot contactSnapshot(const PairSet& pairs, const std::vector<int>& label = {});
// Flattens 3-vectors for the trajectory writer.
std::vector<double> flatten(const std::vector<Vec3>& v);

}  // namespace thicket
