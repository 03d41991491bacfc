#include "engine/physics/dynamics.h"

#include <algorithm>
#include <cmath>

#include "engine/core/dofs.h"
#include "engine/core/parallel.h"

namespace thicket {

template <int D>
Dynamics<D>::Dynamics(Packing packing, const Model& model, std::unique_ptr<LinearSolver> solver, double skin,
                      Timers* timers)
    : packing_(std::move(packing)), model_(model), solver_(std::move(solver), timers), timers_(timers) {
  criterion_.rangeFactor = model_.rangeFactor();
  criterion_.skin = skin;
  const double amax = *std::max_element(packing_.radius.begin(), packing_.radius.end());
  listReach_ = criterion_.cutoff(amax, amax);
  const int n = packing_.size();
  u_.assign(n, Vec3::Zero());
  U_ = W_ = u_;
  columns_.resize(n);
  rebuildPairList();  // includes the start-up update of all pairs with dt = 0
}

template <int D>
void Dynamics<D>::rebuildPairList() {
  relist();
  Timers::Scope t(timers_, Region::kPairs);
  updatePairs(pairs_, packing_.box, packing_.position, packing_.radius, model_);
}

template <int D>
void Dynamics<D>::relist() {
  ahead_.drop();  // a list on its way is overtaken
  skinUsedBefore_ = 0;
  PairList list;
  {
    Timers::Scope t(timers_, Region::kCellList);
    list = buildPairList(packing_.box, packing_.position, packing_.radius, criterion_);
  }
  Timers::Scope t(timers_, Region::kPairs);
  BlockLayout<D> layout = BlockLayout<D>::build(list, packing_.size());
  adoptList(std::move(list), std::move(layout), std::vector<Vec3>(packing_.size(), Vec3::Zero()), 0.0);
}

template <int D>
void Dynamics<D>::adoptList(PairList list, BlockLayout<D> layout, std::vector<Vec3> drift, double strain) {
  installPairList(pairs_, std::move(list), packing_.radius);
  layout_ = std::move(layout);
  solver_.newPattern();
  drift_ = std::move(drift);
  strainSinceRebuild_ = strain;
  ++rebuilds_;
}

template <int D>
double Dynamics<D>::skinUsed() const {
  // A pair outside the list range can reach the cutoff only after relative non-affine motion of twice the
  // largest drift plus affine motion strain * reach (the list's skin is the budget).
  const double drift2 = parallelMax(static_cast<int>(drift_.size()), 2048, [&](int lo, int hi) {
    double m = 0;
    for (int i = lo; i < hi; ++i) m = std::max(m, drift_[i].squaredNorm());
    return m;
  });
  return 2 * std::sqrt(drift2) + strainSinceRebuild_ * listReach_;
}

template <int D>
void Dynamics<D>::listAfterMove(double strainStep) {
  if (ahead_.steps() > 0 && ahead_.countStep(strainStep)) switchToListAhead();
  const double used = skinUsed(), rise = used - skinUsedBefore_;
  skinUsedBefore_ = used;
  if (used >= criterion_.skin) {  // used up before a list built ahead came
    relist();
  } else if (ahead_.steps() == 0 && lookahead_ && !solver_.iterative() &&
             used + kLookaheadMargin * (kLookaheadSteps + 1) * rise >= criterion_.skin) {
    buildListAhead({kLookaheadSteps, packing_.position, std::vector<Vec3>(packing_.size(), Vec3::Zero()),
                    packing_.box.offset, 0.0});
  }
}

template <int D>
void Dynamics<D>::buildListAhead(typename ListAhead<D>::Snapshot s) {
  std::unique_ptr<LinearSolver> solver = solver_.fresh();
  if (solver) ahead_.start(std::move(s), packing_.box, packing_.radius, criterion_, std::move(solver));
}

template <int D>
void Dynamics<D>::switchToListAhead() {
  {
    Timers::Scope t(timers_, Region::kAnalysis);  // what is left of the task when the switch comes
    ahead_.wait();
  }
  Timers::Scope t(timers_, Region::kPairs);
  std::vector<Vec3> drift;
  double strain = 0;
  typename ListAhead<D>::Made made = ahead_.take(drift, strain);
  adoptList(std::move(made.list), std::move(made.layout), std::move(drift), strain);
  solver_.adoptAnalysed(std::move(made.solver));  // its symbolic analysis is the new pattern's
  ++builtAhead_;
}

template <int D>
void Dynamics<D>::assemble() {
  {
    Timers::Scope t(timers_, Region::kAssembly);
    assembleResistance<D>(layout_, pairs_, packing_.radius, model_, values_, scratch_);
  }
  solver_.prepare(layout_.pattern);
}

template <int D>
bool Dynamics<D>::factorize() {
  return solver_.factorize(values_);
}

template <int D>
void Dynamics<D>::solve(const std::vector<double>& rhs, std::vector<double>& x, int ncols) {
  solver_.solve(rhs, x, ncols);
}

template <int D>
Evaluation Dynamics<D>::evaluate(const FlowControl& flow, bool fullStress) {
  Evaluation ev;
  const int n = packing_.size(), m = D * n;
  assemble();
  auto rightHandSides = [&] {
    Timers::Scope t(timers_, Region::kContacts);  // contact and lubrication forces, gathered per particle
    pairWrenches(pairs_, packing_.box, packing_.position, packing_.radius, model_, contactCol_, rateCol_);
    rhs_.resize(2 * m);
    gatherRightHandSide<D>(pairs_, contactCol_, n, rhs_.data());
    gatherRightHandSide<D>(pairs_, rateCol_, n, rhs_.data() + m);
  };
  // A new factor at every evaluation (the 2D default): the right-hand sides do not depend on it, so they
  // are computed beside the serial factorisation (the same bits; docs/performance.md), which
  // stays on this thread with the solve after it.
  const bool factorEveryEvaluation = !solver_.iterative();
  bool factored = false;
  if (factorEveryEvaluation) {
    serialBeside([&] { factored = factorize(); }, rightHandSides);
  } else {
    rightHandSides();
  }
  for (double f : rhs_)
    if (!std::isfinite(f)) {
      ev.ok = false;
      ev.failureKind = EvaluationFailure::kNonFinite;
      ev.failure = "non-finite force (contact or lubrication)";
      return ev;
    }
  bool solved = false;
  if (factorEveryEvaluation) {
    if (factored) {
      solve(rhs_, sol_, 2);
      solved = true;
    }
  } else {
    solved = solver_.solveColumns(layout_.pattern, values_, rhs_, sol_);
  }
  if (!solved) {
    ev.ok = false;
    ev.failureKind = EvaluationFailure::kFactorisation;
    ev.failure = "factorisation failed: the resistance matrix is not positive definite";
    return ev;
  }
  Timers::Scope t(timers_, Region::kStress);
  parallelFor(0, n, 1024, [&](const IndexRange& r) {
    for (int i = r.begin(); i != r.end(); ++i) {
      Dofs<D>::get(sol_.data() + D * i, columns_.uC[i], columns_.wC[i]);
      Dofs<D>::get(sol_.data() + m + D * i, columns_.uR[i], columns_.wR[i]);
    }
  });
  ev.split = stressSplit(pairs_, packing_.box, packing_.position, packing_.radius, model_, columns_,
                         packing_.fraction(), &ev.parts, !fullStress);
  ev.shearRate = flow.stressControlled ? (flow.stress - ev.split.S0(0, 2)) / ev.split.S1(0, 2) : flow.rate;
  ev.stress = ev.split.at(ev.shearRate);
  const Vec3 w = unitShearVorticity();
  const double rate = ev.shearRate;
  // the largest squared speed, or infinity where a velocity is not finite (max is exact in any order)
  const double vmax2 = parallelMax(n, 1024, [&](int lo, int hi) {
    double v = 0;
    for (int i = lo; i < hi; ++i) {
      u_[i] = columns_.uC[i] + rate * columns_.uR[i];
      U_[i] = u_[i] + rate * unitAffineVelocity(packing_.position[i]);
      W_[i] = columns_.wC[i] + rate * (columns_.wR[i] + w);
      v = std::max(v, u_[i].squaredNorm());
      if (!U_[i].allFinite() || !W_[i].allFinite()) v = HUGE_VAL;
    }
    return v;
  });
  const bool finite = std::isfinite(ev.shearRate) && vmax2 < HUGE_VAL;
  ev.maxSpeed = std::sqrt(vmax2);
  if (model_.friction) ev.maxSliding = maxSlidingSpeed(ev.shearRate);
  if (!finite || !ev.stress.allFinite()) {
    ev.ok = false;
    ev.failureKind = EvaluationFailure::kNonFinite;
    ev.failure = "non-finite velocity, shear rate or stress";
  }
  return ev;
}

template <int D>
double Dynamics<D>::maxSlidingSpeed(double rate) const {
  const auto& a = packing_.radius;
  return parallelMax(pairs_.size(), 2048, [&](int lo, int hi) {
    double v = 0;
    for (int k = lo; k < hi; ++k) {
      if (pairs_.kind[k] != PairKind::kContact) continue;
      const int i = pairs_.list.first[k], j = pairs_.list.second[k];
      const Vec3 uj = U_[j] + Vec3(pairs_.zOffset[k] * rate * packing_.box.lz, 0, 0);
      v = std::max(v, friction::slidingVelocity(pairs_.normal[k], a[i], a[j], U_[i], W_[i], uj, W_[j]).norm());
    }
    return v;
  });
}

template <int D>
void Dynamics<D>::advance(double dt, double rate) {
  const int n = packing_.size();
  advanceClock(dt, rate);
  strainSinceRebuild_ += std::abs(rate * dt);
  Vec3* aheadDrift = ahead_.drift();
  parallelFor(0, n, 1024, [&](const IndexRange& r) {
    for (int i = r.begin(); i != r.end(); ++i) {
      packing_.position[i] += U_[i] * dt;
      packing_.box.wrap(packing_.position[i]);
      drift_[i] += u_[i] * dt;
      if (aheadDrift) aheadDrift[i] += u_[i] * dt;
    }
  });
  listAfterMove(std::abs(rate * dt));
  updatePairsAfterMove(U_, W_, rate, dt);
}

template <int D>
void Dynamics<D>::advanceClock(double dt, double rate) {
  time_ += dt;
  packing_.strain += rate * dt;
  packing_.box.shear(rate * dt);
}

template <int D>
void Dynamics<D>::updatePairsAfterMove(const std::vector<Vec3>& U, const std::vector<Vec3>& W, double rate, double dt) {
  Timers::Scope t(timers_, Region::kPairs);
  const PairMotion motion{&U, &W, rate, dt, nullptr};
  updatePairs(pairs_, packing_.box, packing_.position, packing_.radius, model_, &motion);
}

template <int D>
void Dynamics<D>::predict(double dt, double rate) {
  const int n = packing_.size();
  start_.x = packing_.position;
  start_.U = U_;
  start_.W = W_;
  start_.u = u_;
  start_.pairs = pairs_;
  start_.offset = packing_.box.offset;
  start_.crossed.assign(n, 0);
  advanceClock(dt, rate);
  for (int i = 0; i < n; ++i) {
    packing_.position[i] += U_[i] * dt;
    start_.crossed[i] = packing_.box.wrap(packing_.position[i]);
  }
  updatePairsAfterMove(start_.U, start_.W, rate, dt);
}

template <int D>
void Dynamics<D>::correct(double dt, double rateMinus, double ratePlus) {
  const int n = packing_.size();
  const double rate = 0.5 * (rateMinus + ratePlus);
  // strain and offset at the average rate, from the start of the step
  packing_.strain += (rate - rateMinus) * dt;
  packing_.box.offset = start_.offset;
  packing_.box.shear(rate * dt);
  strainSinceRebuild_ += std::abs(rate * dt);
  Vec3* aheadDrift = ahead_.drift();
  for (int i = 0; i < n; ++i) {
    // U+ was evaluated at the wrapped X': in the frame of X_n a particle that crossed the top moves with
    // its image's velocity, U+ + rate+ lz x (docs/physics.md §4.8)
    const Vec3 plus = U_[i] + Vec3(start_.crossed[i] * ratePlus * packing_.box.lz, 0, 0);
    U_[i] = 0.5 * (start_.U[i] + plus);
    W_[i] = 0.5 * (start_.W[i] + W_[i]);
    u_[i] = 0.5 * (start_.u[i] + u_[i]);
    packing_.position[i] = start_.x[i] + U_[i] * dt;
    packing_.box.wrap(packing_.position[i]);
    drift_[i] += u_[i] * dt;
    if (aheadDrift) aheadDrift[i] += u_[i] * dt;
  }
  pairs_ = std::move(start_.pairs);
  listAfterMove(std::abs(rate * dt));
  updatePairsAfterMove(U_, W_, rate, dt);
}

template <int D>
DynamicsState Dynamics<D>::saveState() const {
  DynamicsState s;
  s.packing = packing_;
  s.time = time_;
  s.strainSinceRebuild = strainSinceRebuild_;
  s.kn = model_.kn;
  s.kt = model_.frictionLaw.kt;
  s.rebuilds = rebuilds_;
  s.analyses = solver_.analyses();
  s.drift = drift_;
  s.pairs = pairs_;
  s.lookahead = ahead_.snapshot();  // a resumed run builds the same list again
  return s;
}

template <int D>
void Dynamics<D>::restoreState(DynamicsState s) {
  ahead_.drop();
  const int n = s.packing.size();
  packing_ = std::move(s.packing);
  time_ = s.time;
  strainSinceRebuild_ = s.strainSinceRebuild;
  model_.kn = s.kn;
  model_.frictionLaw.kt = s.kt;
  rebuilds_ = s.rebuilds;
  solver_.setAnalyses(s.analyses);
  drift_ = std::move(s.drift);
  pairs_ = std::move(s.pairs);
  buildTouchLists(pairs_.list, n);
  pairs_.scalars.resize(pairs_.size());
  for (int k = 0; k < pairs_.size(); ++k)
    pairs_.scalars[k] = lub::geometricScalars(packing_.radius[pairs_.list.first[k]], packing_.radius[pairs_.list.second[k]]);
  layout_ = BlockLayout<D>::build(pairs_.list, n);
  solver_.newPattern();
  u_.assign(n, Vec3::Zero());
  U_ = W_ = u_;
  columns_.resize(n);
  skinUsedBefore_ = skinUsed();  // what the last move left: it follows from the drift and strain restored
  if (s.lookahead.steps > 0) buildListAhead(std::move(s.lookahead));
}

template class Dynamics<3>;
template class Dynamics<6>;

}  // namespace thicket
