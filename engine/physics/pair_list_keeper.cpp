#include "engine/physics/pair_list_keeper.h"

#include <algorithm>
#include <cmath>

#include "engine/core/parallel.h"

namespace thicket {

template <int D>
PairListKeeper<D>::PairListKeeper(const Packing& p, const Model& m, double skin, Timers* timers) : timers_(timers) {
  criterion_.rangeFactor = m.rangeFactor();
  criterion_.skin = skin;
  const double amax = *std::max_element(p.radius.begin(), p.radius.end());
  reach_ = criterion_.cutoff(amax, amax);
}

template <int D>
void PairListKeeper<D>::relist(const Packing& p, PairSet& pairs, VelocitySolver<D>& solver) {
  ahead_.drop();  // a list on its way is overtaken
  skinUsedBefore_ = 0;
  PairList list;
  {
    Timers::Scope t(timers_, Region::kCellList);
    list = buildPairList(p.box, p.position, p.radius, criterion_);
  }
  Timers::Scope t(timers_, Region::kPairs);
  BlockLayout<D> layout = BlockLayout<D>::build(list, p.size());
  adopt(p, pairs, solver, std::move(list), std::move(layout), std::vector<Vec3>(p.size(), Vec3::Zero()), 0.0);
}

template <int D>
void PairListKeeper<D>::adopt(const Packing& p, PairSet& pairs, VelocitySolver<D>& solver, PairList list,
                              BlockLayout<D> layout, std::vector<Vec3> drift, double strain) {
  installPairList(pairs, std::move(list), p.radius);
  layout_ = std::move(layout);
  solver.newPattern();
  drift_ = std::move(drift);
  strainSinceRebuild_ = strain;
  ++rebuilds_;
}

template <int D>
double PairListKeeper<D>::skinUsed() const {
  // A pair outside the list range can reach the cutoff only after relative non-affine motion of twice the
  // largest drift plus affine motion strain * reach (the list's skin is the budget).
  const double drift2 = parallelMax(static_cast<int>(drift_.size()), 2048, [&](int lo, int hi) {
    double m = 0;
    for (int i = lo; i < hi; ++i) m = std::max(m, drift_[i].squaredNorm());
    return m;
  });
  return 2 * std::sqrt(drift2) + strainSinceRebuild_ * reach_;
}

template <int D>
void PairListKeeper<D>::afterMove(double strainStep, const Packing& p, PairSet& pairs, VelocitySolver<D>& solver) {
  if (ahead_.steps() > 0 && ahead_.countStep(strainStep)) switchToAhead(p, pairs, solver);
  const double used = skinUsed(), rise = used - skinUsedBefore_;
  skinUsedBefore_ = used;
  if (used >= criterion_.skin) {  // used up before a list built ahead came
    relist(p, pairs, solver);
  } else if (ahead_.steps() == 0 && lookahead_ && !solver.iterative() &&
             used + kLookaheadMargin * (kLookaheadSteps + 1) * rise >= criterion_.skin) {
    buildAhead(p, solver, {kLookaheadSteps, p.position, std::vector<Vec3>(p.size(), Vec3::Zero()), p.box.offset, 0.0});
  }
}

template <int D>
void PairListKeeper<D>::buildAhead(const Packing& p, VelocitySolver<D>& solver, typename ListAhead<D>::Snapshot s) {
  std::unique_ptr<LinearSolver> fresh = solver.fresh();
  if (fresh) ahead_.start(std::move(s), p.box, p.radius, criterion_, std::move(fresh));
}

template <int D>
void PairListKeeper<D>::switchToAhead(const Packing& p, PairSet& pairs, VelocitySolver<D>& solver) {
  {
    Timers::Scope t(timers_, Region::kAnalysis);  // what is left of the task when the switch comes
    ahead_.wait();
  }
  Timers::Scope t(timers_, Region::kPairs);
  std::vector<Vec3> drift;
  double strain = 0;
  typename ListAhead<D>::Made made = ahead_.take(drift, strain);
  adopt(p, pairs, solver, std::move(made.list), std::move(made.layout), std::move(drift), strain);
  solver.adoptAnalysed(std::move(made.solver));  // its symbolic analysis is the new pattern's
  ++builtAhead_;
}

template <int D>
void PairListKeeper<D>::save(DynamicsState& s) const {
  s.strainSinceRebuild = strainSinceRebuild_;
  s.rebuilds = rebuilds_;
  s.drift = drift_;
  s.lookahead = ahead_.snapshot();  // a resumed run builds the same list again
}

template <int D>
void PairListKeeper<D>::restore(DynamicsState& s, const Packing& p, VelocitySolver<D>& solver) {
  ahead_.drop();
  strainSinceRebuild_ = s.strainSinceRebuild;
  rebuilds_ = s.rebuilds;
  drift_ = std::move(s.drift);
  layout_ = BlockLayout<D>::build(s.pairs.list, p.size());
  solver.newPattern();
  skinUsedBefore_ = skinUsed();  // what the last move left: it follows from the drift and strain restored
  if (s.lookahead.steps > 0) buildAhead(p, solver, std::move(s.lookahead));
}

template class PairListKeeper<3>;
template class PairListKeeper<6>;

}  // namespace thicket
