// The next pair list, built ahead (Dynamics::setLookahead; docs/performance.md): from a
// snapshot of the positions, a background job (engine/core/parallel.h) makes the list, its matrix layout and the
// symbolic analysis of its pattern on a solver of its own, which the other thread does beside the
// factorisations, while the current list serves the steps until the switch. It keeps each particle's non-affine
// motion since the snapshot
// (the new list's drift) and what a checkpoint needs to build the same list again.
#pragma once
#include <memory>
#include <utility>
#include <vector>

#include "engine/physics/dynamics_state.h"
#include "engine/physics/hydro.h"
#include "engine/physics/neighbors.h"
#include "engine/core/parallel.h"
#include "engine/linalg/solver.h"

namespace thicket {

template <int D>
class ListAhead {
 public:
  struct Made {  // what the task makes
    PairList list;
    BlockLayout<D> layout;
    std::unique_ptr<LinearSolver> solver;
  };
  using Snapshot = ListAheadState;  // what a checkpoint keeps; steps 0: no list on its way

  long steps() const { return s_.steps; }
  const Snapshot& snapshot() const { return s_; }

  // Launches the task for s on an empty solver with the run's options; box is the current one (the
  // snapshot's offset replaces its own).
  void start(Snapshot s, Box box, const std::vector<double>& radius, const PairCriterion& criterion,
             std::unique_ptr<LinearSolver> solver) {
    s_ = std::move(s);
    task_ = std::make_unique<Task>();
    task_->made.solver = std::move(solver);
    box.offset = s_.offset;
    Task* t = task_.get();  // the task writes only there, so the owner may move meanwhile
    t->job.run([t, box, x = s_.x, a = radius, criterion] {
      t->made.list = buildPairList(box, x, a, criterion);
      t->made.layout = BlockLayout<D>::build(t->made.list, static_cast<int>(a.size()));
      t->made.solver->analyze(t->made.layout.pattern);
    });
  }
  // Where the move adds each particle's u dt (nullptr: no list on its way).
  Vec3* drift() { return s_.steps > 0 ? s_.drift.data() : nullptr; }
  // One step more: true when the list is due.
  bool countStep(double strainStep) {
    s_.strain += strainStep;
    return --s_.steps == 0;
  }
  void wait() { task_->job.wait(); }  // rethrows what the task threw
  // After wait(): what the task made, and the motion and strain since the snapshot; nothing on its way.
  Made take(std::vector<Vec3>& drift, double& strain) {
    Made m = std::move(task_->made);
    drift = std::move(s_.drift);
    strain = s_.strain;
    drop();
    return m;
  }
  void drop() {
    task_.reset();
    s_ = Snapshot{};
  }

 private:
  struct Task {
    Made made;
    BackgroundJob job;  // declared last: destroyed (waited for) before what it writes
  };
  Snapshot s_;
  std::unique_ptr<Task> task_;
};

}  // namespace thicket
