#include "engine/physics/dynamics.h"

#include <algorithm>
#include <cmath>

#include "engine/core/dofs.h"
#include "engine/core/parallel.h"

namespace thicket {

template <int D>
Dynamics<D>::Dynamics(Packing packing, const Model& model, std::unique_ptr<LinearSolver> solver, double skin,
                      Timers* timers)
    : packing_(std::move(packing)), model_(model), solver_(std::move(solver), timers),
      lists_(packing_, model_, skin, timers), timers_(timers) {
  const int n = packing_.size();
  u_.assign(n, Vec3::Zero());
  U_ = W_ = u_;
  columns_.resize(n);
  rebuildPairList();  // includes the start-up update of all pairs with dt = 0
}

template <int D>
void Dynamics<D>::rebuildPairList() {
  lists_.relist(packing_, pairs_, solver_);
  Timers::Scope t(timers_, Region::kPairs);
  updatePairs(pairs_, packing_.box, packing_.position, packing_.radius, model_);
}

template <int D>
void Dynamics<D>::assemble() {
  {
    Timers::Scope t(timers_, Region::kAssembly);
    assembleResistance<D>(lists_.layout(), pairs_, packing_.radius, model_, values_, scratch_);
  }
  solver_.prepare(lists_.layout().pattern);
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
    {
      Timers::Scope t(timers_, Region::kContacts);  // contact and lubrication forces, gathered per particle
      pairWrenches(pairs_, packing_.box, packing_.position, packing_.radius, model_, contactCol_, rateCol_);
      rhs_.resize(2 * m);
      gatherRightHandSide<D>(pairs_, contactCol_, n, rhs_.data());
      gatherRightHandSide<D>(pairs_, rateCol_, n, rhs_.data() + m);
    }
    {  // the x z stress as a function of the solution, before there is one
      Timers::Scope t(timers_, Region::kStress);
      buildShearFunctional<D>(pairs_, packing_.box, packing_.position, packing_.radius, model_, shear_);
    }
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
    solved = solver_.solveColumns(lists_.layout().pattern, values_, rhs_, sol_);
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
  // The shear rate from the x z functional at every evaluation, records or not, so that the trajectory does
  // not depend on when records fall (a resumed run repeats the uninterrupted one bit for bit); the records'
  // whole tensors agree with it to round-off (tests/test_dynamics.cpp).
  const StressSplit shear = shearStress(shear_, sol_.data(), sol_.data() + m, m, packing_.box, model_,
                                        packing_.fraction(), fullStress ? nullptr : &ev.parts);
  ev.split = fullStress ? stressSplit(pairs_, packing_.box, packing_.position, packing_.radius, model_, columns_,
                                      packing_.fraction(), &ev.parts)
                        : shear;
  ev.shearRate = flow.stressControlled ? (flow.stress - shear.S0(0, 2)) / shear.S1(0, 2) : flow.rate;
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
  lists_.addStrain(std::abs(rate * dt));
  Vec3* aheadDrift = lists_.aheadDrift();
  std::vector<Vec3>& drift = lists_.drift();
  parallelFor(0, n, 1024, [&](const IndexRange& r) {
    for (int i = r.begin(); i != r.end(); ++i) {
      packing_.position[i] += U_[i] * dt;
      packing_.box.wrap(packing_.position[i]);
      drift[i] += u_[i] * dt;
      if (aheadDrift) aheadDrift[i] += u_[i] * dt;
    }
  });
  lists_.afterMove(std::abs(rate * dt), packing_, pairs_, solver_);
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
  lists_.addStrain(std::abs(rate * dt));
  Vec3* aheadDrift = lists_.aheadDrift();
  std::vector<Vec3>& drift = lists_.drift();
  for (int i = 0; i < n; ++i) {
    // U+ was evaluated at the wrapped X': in the frame of X_n a particle that crossed the top moves with
    // its image's velocity, U+ + rate+ lz x (docs/physics.md §4.8)
    const Vec3 plus = U_[i] + Vec3(start_.crossed[i] * ratePlus * packing_.box.lz, 0, 0);
    U_[i] = 0.5 * (start_.U[i] + plus);
    W_[i] = 0.5 * (start_.W[i] + W_[i]);
    u_[i] = 0.5 * (start_.u[i] + u_[i]);
    packing_.position[i] = start_.x[i] + U_[i] * dt;
    packing_.box.wrap(packing_.position[i]);
    drift[i] += u_[i] * dt;
    if (aheadDrift) aheadDrift[i] += u_[i] * dt;
  }
  pairs_ = std::move(start_.pairs);
  lists_.afterMove(std::abs(rate * dt), packing_, pairs_, solver_);
  updatePairsAfterMove(U_, W_, rate, dt);
}

template <int D>
DynamicsState Dynamics<D>::saveState() const {
  DynamicsState s;
  s.packing = packing_;
  s.time = time_;
  s.kn = model_.kn;
  s.kt = model_.frictionLaw.kt;
  s.analyses = solver_.analyses();
  s.pairs = pairs_;
  s.solution = sol_;
  lists_.save(s);
  return s;
}

template <int D>
void Dynamics<D>::restoreState(DynamicsState s) {
  const int n = s.packing.size();
  packing_ = std::move(s.packing);
  time_ = s.time;
  model_.kn = s.kn;
  model_.frictionLaw.kt = s.kt;
  solver_.setAnalyses(s.analyses);
  lists_.restore(s, packing_, solver_);  // the layout of the restored list, its motion, a list on its way
  pairs_ = std::move(s.pairs);
  sol_ = std::move(s.solution);
  buildTouchLists(pairs_.list, n);
  pairs_.scalars.resize(pairs_.size());
  for (int k = 0; k < pairs_.size(); ++k)
    pairs_.scalars[k] = lub::geometricScalars(packing_.radius[pairs_.list.first[k]], packing_.radius[pairs_.list.second[k]]);
  restoreContactForces(pairs_, packing_.radius, model_);
  u_.assign(n, Vec3::Zero());
  U_ = W_ = u_;
  columns_.resize(n);
}

template class Dynamics<3>;
template class Dynamics<6>;

}  // namespace thicket
