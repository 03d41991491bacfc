// Named regions of the run, accumulated in wall seconds, for the end-of-run timing table.
#pragma once
#include <array>
#include <chrono>
#include <string>

namespace thicket {

enum class Region { kCellList, kPairs, kContacts, kAssembly, kAnalysis, kFactorisation, kSolve, kIterative, kStress, kAnalyzer, kOutput, kCount };

inline const char* regionName(Region r) {
  static const char* names[] = {"cell list", "pairs", "contact forces", "assembly", "symbolic analysis",
                                "factorisation", "solve", "pcg solve", "stress", "analyzer", "output"};
  return names[static_cast<int>(r)];
}

// "42s", "12m03s", "2.5h" for progress lines.
std::string humanSeconds(double seconds);

class Timers {
 public:
  using Clock = std::chrono::steady_clock;
  class Scope {
   public:
    Scope(Timers* t, Region r) : t_(t), r_(r), start_(Clock::now()) {}
    ~Scope() {
      if (t_) t_->add(r_, std::chrono::duration<double>(Clock::now() - start_).count());
    }
    Scope(const Scope&) = delete;
    Scope& operator=(const Scope&) = delete;

   private:
    Timers* t_;
    Region r_;
    Clock::time_point start_;
  };
  void add(Region r, double s) { seconds_[static_cast<int>(r)] += s; }
  double seconds(Region r) const { return seconds_[static_cast<int>(r)]; }
  // The table, with "other" = total - named regions.
  std::string table(double totalSeconds) const;

 private:
  std::array<double, static_cast<int>(Region::kCount)> seconds_{};
};

}  // namespace thicket
