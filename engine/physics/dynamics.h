// The state of a run and the one velocity evaluation per Euler step (docs/physics.md §4.5, §4.6, §4.10):
// pair kernel -> assembly -> factorise once -> both right-hand sides solved together -> stress split ->
// shear rate from the flow control -> velocities; then the move. D = unknowns per particle (3 or 6).
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "engine/physics/dynamics_state.h"
#include "engine/physics/forces.h"
#include "engine/physics/hydro.h"
#include "engine/physics/pair_list_keeper.h"
#include "engine/core/particles.h"
#include "engine/linalg/solver.h"
#include "engine/physics/stress.h"
#include "engine/physics/velocity_solver.h"
#include "engine/core/timing.h"

namespace thicket {

struct FlowControl {
  bool stressControlled = true;
  double stress = 0;  // target shear stress, internal units F0/a^2 (sigma/sigma0 / (6 pi))
  double rate = 0;    // imposed shear rate (rate control), units of sigma0/eta0
};

// Why an evaluation failed.
enum class EvaluationFailure { kNone, kFactorisation, kNonFinite };

struct Evaluation {
  bool ok = true;
  EvaluationFailure failureKind = EvaluationFailure::kNone;
  std::string failure;  // the failure in words
  double shearRate = 0;
  StressSplit split;
  StressParts parts;  // the split by origin (hydrodynamic, contact, solvent)
  Mat3 stress = Mat3::Zero();  // total at the chosen rate, internal units
  double maxSpeed = 0;         // largest non-affine translational speed
  double maxSliding = 0;       // largest tangential contact-point speed (friction on)
};

template <int D>
class Dynamics {
 public:
  Dynamics(Packing packing, const Model& model, std::unique_ptr<LinearSolver> solver, double skin,
           Timers* timers = nullptr);

  // fullStress false: only the x z entries of the stresses (all the shear rate needs; the records need all)
  Evaluation evaluate(const FlowControl& flow, bool fullStress = true);
  // Euler: moves the particles with the velocities of the last evaluation and refreshes the pairs.
  void advance(double dt, double shearRate);
  // Predictor-corrector (docs/physics.md §4.6): predict() moves to X' = X_n + U- dt and updates the listed pairs;
  // after evaluate() at X', correct() moves to X_n + (U- + U+)/2 dt and updates the pairs from their state
  // at X_n. Strain and offset end at the average rate (LF_DEM keeps the predictor's rate there).
  void predict(double dt, double shearRate);
  void correct(double dt, double rateMinus, double ratePlus);

  const Packing& packing() const { return packing_; }
  const PairSet& pairs() const { return pairs_; }
  const Model& model() const { return model_; }
  const std::vector<Vec3>& nonAffineVelocity() const { return u_; }
  const std::vector<Vec3>& velocity() const { return U_; }
  const std::vector<Vec3>& angularVelocity() const { return W_; }
  long analyses() const { return solver_.analyses(); }
  double factorNonzeros() const { return solver_.factorNonzeros(); }
  long rebuilds() const { return lists_.rebuilds(); }
  // The pair list built ahead (engine/physics/pair_list_keeper.h; on by default, for direct solves with a
  // factor at every evaluation). Either way every pair within reach is in the list.
  void setLookahead(bool on) { lists_.setLookahead(on); }
  static constexpr long kLookaheadSteps = PairListKeeper<D>::kLookaheadSteps;
  long listsBuiltAhead() const { return lists_.builtAhead(); }
  // A list built ahead that has not replaced the current one yet (it lands within kLookaheadSteps steps).
  bool listOnItsWay() const { return lists_.listOnItsWay(); }  // the rebuilds that switched to a list built ahead
  void setIterativeSolve(const IterativeSolve& s) { solver_.setIterative(s); }
  const SolverCounts& solverCounts() const { return solver_.counts(); }
  double time() const { return time_; }

  // Lower-level pieces, exposed for tests and benchmarks.
  const BlockLayout<D>& layout() const { return lists_.layout(); }
  const std::vector<double>& matrixValues() const { return values_; }
  void assemble();                       // R_FU values (and the symbolic analysis when the pattern is new)
  bool factorize();                      // false if not positive definite
  void solve(const std::vector<double>& rhs, std::vector<double>& x, int ncols);
  void rebuildPairList();
  // Everything that determines the continuation (checkpoint.h5); restoreState continues bit for bit.
  DynamicsState saveState() const;
  void restoreState(DynamicsState state);
  // contact.springs = "implicit": the step the next evaluation takes the springs over (0: explicit).
  void setSpringStep(double dt) { model_.springStep = dt; }
  // Contact stiffness during the run (adaptive stiffness); pairs pick it up at their next update.
  void setStiffness(double kn, double kt) {
    model_.kn = kn;
    model_.frictionLaw.kt = kt;
  }                // a new pair list (history carried), then a pair update with dt = 0

 private:
  double maxSlidingSpeed(double shearRate) const;
  void advanceClock(double dt, double rate);  // time, strain and the Lees-Edwards offset over one step
  // every pair after a move, with the velocities the step was taken with (the stretch increments)
  void updatePairsAfterMove(const std::vector<Vec3>& U, const std::vector<Vec3>& W, double rate, double dt);

  Packing packing_;
  Model model_;
  VelocitySolver<D> solver_;
  PairListKeeper<D> lists_;
  Timers* timers_;
  PairSet pairs_;
  AssemblyScratch<D> scratch_;
  std::vector<double> values_, rhs_, sol_;
  WrenchBuffer contactCol_, rateCol_;
  ColumnVelocities columns_;
  ShearFunctional shear_;  // the x z stress between records, built beside the factorisation
  std::vector<Vec3> u_, U_, W_;
  struct StepStart {  // the state at X_n kept by the predictor
    std::vector<Vec3> x, U, W, u;
    std::vector<int> crossed;
    PairSet pairs;
    double offset = 0;
  } start_;
  double time_ = 0;
};

}  // namespace thicket
