// A sweep (docs/sweeps-and-fit.md): the grid's points, each run as a child `thicket run` in its own
// directory, several at once on a shared thread budget; finished points are skipped and unfinished ones
// resumed from their checkpoints; summary.csv gathers one row per point.
#pragma once
#include <string>
#include <vector>

#include "engine/config/config.h"

namespace thicket {

struct SweepPoint {
  long index = 0;
  std::string dir;                 // relative to the sweep directory
  std::vector<std::string> sets;   // key=literal overrides of the base scene
  std::vector<std::string> labels; // the grid values, for tables
  long d = 0;
  double mu = 0, phi = 0, stress = 0;
};

// The product of the grid, each point checked as a scene (InputError naming the point and the key).
std::vector<SweepPoint> sweepPoints(const SweepSpec& spec, const std::string& baseScene);

// points.csv (index, run_dir, d, mu, phi, stress, one column per grid key) and its reading back.
void writePointTable(const std::string& dir, const SweepSpec& spec, const std::vector<SweepPoint>& points);
std::vector<SweepPoint> readPointTable(const std::string& dir, std::vector<std::string>* keys);

// Where a point stands, from its directory: a final status ("completed", "jammed", "bad_input", ...), or
// "interrupted"/"crashed" (resumable), "started" (no checkpoint yet), "pending" (never started).
std::string pointStatus(const std::string& pointDir, bool* hasCheckpoint);

// `thicket sweep`: run, plan (Slurm), run one point, or collect; returns the exit status, throws InputError.
struct SweepRequest {
  std::string sweepFile, outDir;
  int jobs = 1, threads = 0;  // threads: the cores to share (0: all)
  int solverThreads = 1;      // each point's --solver-threads (CHOLMOD OpenMP and BLAS)
  std::string plan;           // "slurm": write the job-array script instead of running
  long point = -1;            // run this one point (a Slurm array task)
  std::string collectDir;     // merge finished points of DIR into DIR/summary.csv
  std::string executable;     // this program, for the child runs
};
int sweepCommand(const SweepRequest& r);

// summary.csv of a sweep directory, from points.csv and each point's summary.json; returns the row count.
long writeSweepSummary(const std::string& dir);

}  // namespace thicket
