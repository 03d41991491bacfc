// A scene: every key of a run with its default (docs/outputs.md, docs/commands.md). Plain data; config.cpp fills
// it from TOML.
#pragma once
#include <map>
#include <set>
#include <string>

#include "engine/analysis/census_choices.h"
#include "engine/core/model.h"
#include "kernels/friction.h"
#include "kernels/repulsion.h"
#include "kernels/rolling.h"

namespace thicket {

// The keys that take one of a few words, as enums; the words are the key table's (config.cpp), in the
// order of the enumerators. A choice the physics or the analysis reads is its own enum (friction::Law,
// friction::Cap, LubricationModel, ZAverage, ContactLabels), so nothing maps one onto another.
enum class Mixing { kVolume, kNumber };
enum class Control { kStress, kRate };
enum class KnScaling { kNone, kStress, kAdaptive };
enum class Springs { kExplicit, kImplicit };
enum class Preset { kPaper, kLfdem };
enum class RotationalStresslet { kYH, kYM };
enum class Integrator { kEuler, kPredictorCorrector };
enum class ParticleOrder { kSpatial, kInput };
enum class SolverMethod { kSupernodal, kSimplicial, kAuto };
enum class SolverOrdering { kAuto, kDefault, kAmd, kMetis, kNesdis };
enum class LinearSolve { kAuto, kCholesky, kCg };
enum class Preconditioner { kAuto, kBlockJacobi, kDilu };
enum class ScheduleKind { kStrain, kSteps, kLog };

struct Scene {
  // [system]
  long dimension = 2;              // 2 (monolayer in the x-z plane) or 3
  long n = 500;                    // particles (generated packing)
  double phi = 0.78;               // area fraction (2D) or volume fraction (3D)
  double size_ratio = 1.4;         // radii 1 and size_ratio
  std::string configuration;       // a packing file instead of n/phi/size_ratio/dimension
  long seed = 1;                   // seed of the generated packing
  Mixing mixing = Mixing::kVolume;  // equal area/volume fractions, or number_fraction_large by number
  double number_fraction_large = 0.5;
  double overlap_tolerance = 0.05; // largest overlap (units of abar) accepted in an imported packing
  // [flow]
  Control control = Control::kStress;
  double stress = 10.0;            // sigma/sigma0
  double rate = 1.0;               // shear rate in sigma0/eta0 (rate control)
  // [contact]
  // contact.mu (0: frictionless), contact.friction_law (friction only while F_n >= F0, or Coulomb),
  // contact.friction_cap (paper: mu F_n; lfdem preset: mu (F_n - F0)): the friction law's own parameters,
  // which the key table fills directly (its kt and F0 are set from kt_ratio and the force unit by modelOf)
  friction::Parameters friction;
  // [repulsion] repulsion.force (F_R0 in F0; 0: off) and repulsion.length (lambda in a): the repulsive-force
  // model's parameters, filled by the key table
  repulsion::Parameters repulsion;
  // contact.mu_rolling (0: off), contact.rolling_cap: rolling friction's own parameters (kr from kr_ratio)
  rolling::Parameters rolling;
  double kr_ratio = 0.5;           // kr/kn (LF_DEM's kr = 0.5kn)
  // normal stiffness, F0/a (per unit sigma/sigma0 with kn_scaling "stress"); not given: resolved by
  // resolveDefaults (engine/config/defaults.h), so the default lives there alone
  double kn = 0.0;
  KnScaling kn_scaling = KnScaling::kNone;  // fixed, kn x sigma/sigma0, adaptive; default: stress
                                   // under stress control, "none" under rate control
  double target_overlap = 0.03;    // for "adaptive"
  double kt_ratio = 0.5;           // kt/kn
  double relaxation_time = 1e-3;   // contact dashpot t_r in t*; <= 0: lubrication value at contact
  Springs springs = Springs::kExplicit;  // LF_DEM's, or linearised backward Euler (Euler only); resolved: implicit with Euler
  // [lubrication]
  LubricationModel model = LubricationModel::kTangential;  // squeeze+shear+pump, squeeze only, none
  double max_gap = 0.5;            // xi_max
  double regularization = 1e-3;    // delta, units of abar
  double drag = 1.0;               // one-body Stokes drag multiplier
  // [model]
  Preset preset = Preset::kPaper;
  bool einstein = true;            // paper: true; lfdem: false
  RotationalStresslet rotational_stresslet = RotationalStresslet::kYH;  // paper: YH; lfdem: YM
  // [run]
  double strain_end = 10.0;        // 0: evaluate the initial state and stop
  double transient = 1.0;          // strain discarded before steady-state averages
  Integrator integrator = Integrator::kEuler;
  // largest displacement per step (units of a); resolved: implicit springs 2e-3 in 2D, 1e-3 in 3D, times
  // sqrt(200 / kn) above 200 per unit stress (engine/config/defaults.h)
  double disp_max = 1e-3;
  double dt_max = -1.0;            // <= 0: off
  double dt_min = 1e-12;           // a smaller step stops the run (timestep_collapse); <= 0: off
  bool step_cap = true;            // implicit springs: the step bounded by the mean rate and the contact time
  double overlap_limit = 0.2;      // an overlap beyond this (units of abar) stops the run (status 2)
  double pair_skin = -1.0;         // pair-list skin (units of a); < 0: 0.2 in 2D, 0.1 in 3D (docs/performance.md)
  ParticleOrder particle_order = ParticleOrder::kSpatial;  // renumbered along a Morton curve at the start, or input
  // [solver]
  SolverMethod solver_method = SolverMethod::kSupernodal;  // CHOLMOD: "supernodal", "simplicial", "auto" (docs/performance.md)
  // "auto": "nesdis" in 2D, "default" in 3D (docs/performance.md); "default" (CHOLMOD: AMD, METIS too
  // if AMD fills badly), "amd", "metis", "nesdis"
  SolverOrdering solver_ordering = SolverOrdering::kAuto;
  double supernode_relax = 0.0;  // supernode amalgamation factor (CHOLMOD's = 1); <= 0: 1.5 in 2D, 1 in 3D (docs/performance.md)
  LinearSolve solver_linear = LinearSolve::kAuto;  // "cholesky", "cg" (block-Jacobi conjugate gradients), "auto": cg in 3D, cholesky in 2D
  // ||b - R x|| / ||b|| of those solves (docs/performance.md, the solve's tolerance)
  double cg_tolerance = 1e-6;  // resolved: 1e-8 in 2D, 1e-6 in 3D (engine/config/defaults.h)
  long cg_max_iterations = 2000;       // past this, that evaluation is solved by Cholesky
  // of those solves: "block-jacobi" (each particle's diagonal block), "dilu" (block DILU by Eisenstat's trick,
  // engine/linalg/dilu_cg.h), "auto": resolved (engine/config/defaults.h; docs/performance.md, the 3D solve)
  Preconditioner cg_preconditioner = Preconditioner::kAuto;
  // [analysis]
  std::string jamming_table;       // Z_J(mu) table for beta = 1/Z_J(mu); "" = the built-in copy of
                                   // data/jamming_contact_numbers.csv
  double alpha = -1.0;             // > 0: fixed alpha; else 1/(2d)
  double beta = -1.0;              // > 0: fixed beta; else 1/Z_J(mu) from the table
  double rolling_weight = 0.0;     // gamma of a rolling term gamma Z_RL in chi (0: chi as the paper's)
  bool sliding_is_locked = false;  // count sliding contacts (state 3) as locked (the paper's Fig. S1B)
  ContactLabels labels = ContactLabels::kLaw;  // contact labels of the census: "law" or "lfdem_output" (docs/analysis.md §1)
  ZAverage z_average = ZAverage::kNonRattler;  // particles Z is averaged over: "all", "contacting", "non_rattler"
                                   // (docs/physics-choices.md); every average is streamed to rheo.h5
  long rattler_contacts = 2;       // non_rattler: fewer contacts than this (any class) make a rattler
  double rigidity_interval = 0.1;  // 2D: strain between pebble-game records in rigidity.h5 (0: off; 3D: none)
  // [output]
  ScheduleKind schedule = ScheduleKind::kStrain;  // rheo.h5 records: "strain" (every interval), "steps", "log"
  double interval = 0.01;          // strain between records of rheo.h5 (log: the first point after 0)
  long step_interval = 100;        // steps between records ("steps")
  double per_decade = 10.0;        // records per decade of strain ("log")
  double progress_seconds = 10.0;  // wall seconds between progress lines (0: off)
  double checkpoint_minutes = 10.0;  // wall minutes between checkpoints (also at the end and on SIGINT/SIGTERM)
  long checkpoint_steps = 0;       // > 0: also every this many steps
  ScheduleKind snapshot_schedule = ScheduleKind::kStrain;  // traj.h5 snapshots: "strain", "steps", "log" (taken at records)
  double snapshot_interval = 0.1;  // strain between traj.h5 snapshots (0: no traj.h5)
  long snapshot_step_interval = 1000;
  double snapshot_per_decade = 5.0;

  std::set<std::string> given;              // keys the user set (file or --set)
  std::map<std::string, std::string> where; // key -> "file:line" for messages
  std::string source;                       // the scene file

  std::string locate(const std::string& key) const {
    auto it = where.find(key);
    return it != where.end() ? it->second : source;
  }
};

}  // namespace thicket
