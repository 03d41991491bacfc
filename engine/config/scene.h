// A scene: every key of a run with its default (docs/outputs.md, docs/commands.md). Plain data; config.cpp fills
// it from TOML.
#pragma once
#include <map>
#include <set>
#include <string>

namespace thicket {

struct Scene {
  // [system]
  long dimension = 2;              // 2 (monolayer in the x-z plane) or 3
  long n = 500;                    // particles (generated packing)
  double phi = 0.78;               // area fraction (2D) or volume fraction (3D)
  double size_ratio = 1.4;         // radii 1 and size_ratio
  std::string configuration;       // a packing file instead of n/phi/size_ratio/dimension
  long seed = 1;                   // seed of the generated packing
  std::string mixing = "volume";   // "volume": equal area/volume fractions; "number": number_fraction_large
  double number_fraction_large = 0.5;
  double overlap_tolerance = 0.05; // largest overlap (units of abar) accepted in an imported packing
  // [flow]
  std::string control = "stress";  // "stress" or "rate"
  double stress = 10.0;            // sigma/sigma0
  double rate = 1.0;               // shear rate in sigma0/eta0 (rate control)
  // [contact]
  double mu = 1.0;                 // friction coefficient (0: frictionless)
  std::string friction_law = "critical_load";  // "critical_load" (friction only while F_n >= F0) or "coulomb"
  std::string friction_cap = "mu_fn";  // paper: "mu_fn"; lfdem preset: "mu_fn_minus_f0" (critical load only)
  double kn = 2000.0;              // normal stiffness, F0/a (default 200 with kn_scaling = "stress")
  std::string kn_scaling = "none"; // "none", "stress" (kn x sigma/sigma0), "adaptive"; default: "stress"
                                   // under stress control, "none" under rate control
  double target_overlap = 0.03;    // for "adaptive"
  double kt_ratio = 0.5;           // kt/kn
  double relaxation_time = 1e-3;   // contact dashpot t_r in t*; <= 0: lubrication value at contact
  std::string springs = "explicit";  // "explicit" (LF_DEM) or "implicit" (linearised backward Euler, Euler only)
  // [lubrication]
  std::string model = "tangential";  // "tangential" (squeeze+shear+pump), "normal" (squeeze only), "none"
  double max_gap = 0.5;            // xi_max
  double regularization = 1e-3;    // delta, units of abar
  double drag = 1.0;               // one-body Stokes drag multiplier
  // [model]
  std::string preset = "paper";    // "paper" or "lfdem"
  bool einstein = true;            // paper: true; lfdem: false
  std::string rotational_stresslet = "YH";  // paper: "YH"; lfdem: "YM"
  // [run]
  double strain_end = 10.0;        // 0: evaluate the initial state and stop
  double transient = 1.0;          // strain discarded before steady-state averages
  std::string integrator = "euler";
  double disp_max = 1e-3;          // largest displacement per step (units of a)
  double dt_max = -1.0;            // <= 0: off
  double dt_min = 1e-12;           // a smaller step stops the run (timestep_collapse); <= 0: off
  double overlap_limit = 0.2;      // an overlap beyond this (units of abar) stops the run (status 2)
  double pair_skin = -1.0;         // pair-list skin (units of a); < 0: 0.2 in 2D, 0.1 in 3D (docs/performance.md)
  std::string particle_order = "spatial";  // "spatial": renumbered along a Morton curve at the start; "input"
  // [solver]
  std::string solver_method = "supernodal";  // CHOLMOD: "supernodal", "simplicial", "auto" (docs/performance.md)
  // "auto": "nesdis" in 2D, "default" in 3D (docs/performance.md); "default" (CHOLMOD: AMD, METIS too
  // if AMD fills badly), "amd", "metis", "nesdis"
  std::string solver_ordering = "auto";
  double supernode_relax = 0.0;  // supernode amalgamation factor (CHOLMOD's = 1); <= 0: 1.5 in 2D, 1 in 3D (docs/performance.md)
  std::string solver_linear = "auto";  // "cholesky", "cg" (block-Jacobi conjugate gradients), "auto": cg in 3D, cholesky in 2D
  double cg_tolerance = 1e-8;          // ||b - R x|| / ||b|| of those solves (docs/performance.md)
  long cg_max_iterations = 2000;       // past this, that evaluation is solved by Cholesky
  // [analysis]
  std::string jamming_table;       // Z_J(mu) table for beta = 1/Z_J(mu); "" = the built-in copy of
                                   // data/jamming_contact_numbers.csv
  double alpha = -1.0;             // > 0: fixed alpha; else 1/(2d)
  double beta = -1.0;              // > 0: fixed beta; else 1/Z_J(mu) from the table
  bool sliding_is_locked = false;  // count sliding contacts (state 3) as locked (the paper's Fig. S1B)
  std::string z_average = "non_rattler";  // particles Z is averaged over: "all", "contacting", "non_rattler"
                                   // (docs/physics-choices.md); every average is streamed to rheo.h5
  long rattler_contacts = 2;       // non_rattler: fewer contacts than this (any class) make a rattler
  double rigidity_interval = 0.1;  // 2D: strain between pebble-game records in rigidity.h5 (0: off; 3D: none)
  // [output]
  std::string schedule = "strain";  // rheo.h5 records: "strain" (every interval), "steps", "log"
  double interval = 0.01;          // strain between records of rheo.h5 (log: the first point after 0)
  long step_interval = 100;        // steps between records ("steps")
  double per_decade = 10.0;        // records per decade of strain ("log")
  double progress_seconds = 10.0;  // wall seconds between progress lines (0: off)
  double checkpoint_minutes = 10.0;  // wall minutes between checkpoints (also at the end and on SIGINT/SIGTERM)
  long checkpoint_steps = 0;       // > 0: also every this many steps
  std::string snapshot_schedule = "strain";  // traj.h5 snapshots: "strain", "steps", "log" (taken at records)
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
