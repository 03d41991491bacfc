// The pair list's life (docs/physics.md §4.9): built with a skin, so that it and the matrix pattern on it
// last many steps; rebuilt when the motion since the build could bring an unlisted pair within the cutoff;
// with a factor at every evaluation, the next list built ahead beside the factorisations
// (engine/physics/list_ahead.h) and switched to when due. Owns the list's layout (the matrix pattern) and
// the motion counted against the skin; the pairs' per-pair state stays with the dynamics.
#pragma once
#include <vector>

#include "engine/core/particles.h"
#include "engine/core/timing.h"
#include "engine/physics/dynamics_state.h"
#include "engine/physics/hydro.h"
#include "engine/physics/list_ahead.h"
#include "engine/physics/pairs.h"
#include "engine/physics/velocity_solver.h"

namespace thicket {

template <int D>
class PairListKeeper {
 public:
  // When, at the rate of the last step, the list would use up its skin within kLookaheadMargin x
  // (kLookaheadSteps + 1) steps, the next one is built from the positions of now and replaces the current
  // list kLookaheadSteps steps later. A list used up before then is rebuilt in line.
  static constexpr long kLookaheadSteps = 3;
  static constexpr double kLookaheadMargin = 1.25;

  PairListKeeper(const Packing& p, const Model& m, double skin, Timers* timers);

  // A new list and layout from the positions of now; the pairs need an update before use.
  void relist(const Packing& p, PairSet& pairs, VelocitySolver<D>& solver);
  // After a move of strainStep: switch to the list built ahead when it is due, rebuild in line, or start
  // building one (only while the solver factorises at every evaluation).
  void afterMove(double strainStep, const Packing& p, PairSet& pairs, VelocitySolver<D>& solver);

  // The non-affine motion since the build, per particle, of the current list and of one on its way
  // (nullptr: none); a move adds each particle's displacement to both, and its strain to addStrain.
  std::vector<Vec3>& drift() { return drift_; }
  Vec3* aheadDrift() { return ahead_.drift(); }
  void addStrain(double strain) { strainSinceRebuild_ += strain; }

  const BlockLayout<D>& layout() const { return layout_; }
  long rebuilds() const { return rebuilds_; }
  long builtAhead() const { return builtAhead_; }
  bool listOnItsWay() const { return ahead_.steps() > 0; }
  void setLookahead(bool on) { lookahead_ = on; }

  void save(DynamicsState& s) const;
  // The list of the restored pairs (their layout), the motion since its build, and a list on its way.
  void restore(DynamicsState& s, const Packing& p, VelocitySolver<D>& solver);

 private:
  double skinUsed() const;  // the motion that counts against the skin (a rebuild at >= skin)
  void adopt(const Packing& p, PairSet& pairs, VelocitySolver<D>& solver, PairList list, BlockLayout<D> layout,
             std::vector<Vec3> drift, double strain);
  void buildAhead(const Packing& p, VelocitySolver<D>& solver, typename ListAhead<D>::Snapshot s);
  void switchToAhead(const Packing& p, PairSet& pairs, VelocitySolver<D>& solver);

  PairCriterion criterion_;
  double reach_ = 0;  // the largest pair cutoff: the affine motion per unit strain counted against the skin
  Timers* timers_;
  BlockLayout<D> layout_;
  std::vector<Vec3> drift_;
  double strainSinceRebuild_ = 0;
  long rebuilds_ = 0, builtAhead_ = 0;
  ListAhead<D> ahead_;
  bool lookahead_ = true;
  double skinUsedBefore_ = 0;  // skinUsed() after the last move: its rise decides when to build ahead
};

}  // namespace thicket
