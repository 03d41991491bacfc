// Proves the ThreadSanitizer build can see a race in a kernel body: an unsynchronised sum through
// parallelFor. Built only with THICKET_SANITIZE=thread; its ctest expects TSan to fail it.
#include <cstdio>

#include "engine/core/parallel.h"

int main() {
  long sum = 0;
  thicket::parallelFor(0, 100000, 100, [&](const thicket::IndexRange& r) {
    for (int i = r.begin(); i != r.end(); ++i) sum += i;  // the deliberate race
  });
  std::printf("%ld\n", sum);
  return 0;
}
