// The environment variables through which a thicket process caps CHOLMOD's OpenMP regions and BLAS before
// their runtimes start (engine/app/threads.h sets them and re-executes itself). kSettledVariable marks a
// settled process and lists the variables it set itself, so that a child run (a sweep's point) can drop
// exactly those and settle its own budget; values the user exported are not listed and stay.
#pragma once
#include <cstdlib>
#include <sstream>
#include <string>

namespace thicket {

constexpr const char* kSettledVariable = "THICKET_THREADS_SETTLED";

// Unsets the variables this process set for its own thread budget, and the marker.
inline void forgetSettledThreadEnvironment() {
  const char* settled = std::getenv(kSettledVariable);
  if (!settled) return;
  std::stringstream names(settled);
  std::string name;
  while (std::getline(names, name, ',')) {
    if (!name.empty()) unsetenv(name.c_str());
  }
  unsetenv(kSettledVariable);
}

}  // namespace thicket
