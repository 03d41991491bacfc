// Steady-state averages with block-average error bars (docs/analysis.md §3).
#pragma once
#include <string>
#include <vector>

namespace thicket {

struct SteadyValue {
  bool ok = false;        // a value: the window after the transient holds at least two records
  bool hasError = false;  // an error bar too: the window makes at least kMinBlocks blocks
  std::string note;       // why there is no value, or no error bar
  double value = 0, error = 0;
  int blocks = 0;
};

// Blocks a standard error needs (fewer: the value alone, with a note).
constexpr int kMinBlocks = 4;

// Histories sampled at the output records.
struct History {
  std::vector<double> strain, time, shearRate, viscosity;
  std::vector<double> ZL, ZNL, chi, activation, sliding;  // the analyzer's series
  std::vector<double> rigidityStrain, sMaxFraction;       // 2D pebble-game records (their own schedule)
};

// Relative viscosity over strain >= transient. Stress control: eta_r = (sigma/sigma0) / <rate>_t with the
// time-averaged rate <rate> = d(strain)/d(time). Rate control: the time average of eta_r. Blocks of at least
// minBlock strain; fewer than kMinBlocks blocks give the value without an error bar and say so, fewer than two
// records in the window no value.
SteadyValue steadyViscosity(const History& h, double transient, bool stressControlled, double stress,
                            double minBlock = 0.5);
// Time average of any series sampled at the records (trapezoidal in time), same window and blocks.
SteadyValue steadyAverage(const History& h, const std::vector<double>& series, double transient,
                          double minBlock = 0.5);

}  // namespace thicket
