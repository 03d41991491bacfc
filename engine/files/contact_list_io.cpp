#include "engine/files/contact_list_io.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "engine/files/packing_io.h"

namespace thicket {
namespace {

constexpr double kMaxContactIndex = 1e7;  // a larger index is a corrupt file, not a packing

[[noreturn]] void bad(const std::string& path, long line, const std::string& what) {
  throw InputError(path + ":" + std::to_string(line) + ": " + what);
}


int index(double v, int base, const std::string& path, long line) {
  if (v != std::floor(v) || v < base || v > kMaxContactIndex)
    bad(path, line, "particle index " + std::to_string(v) + " is not an integer >= " + std::to_string(base));
  return static_cast<int>(v) - base;
}

}  // namespace

ContactList readContactList(const std::string& path, const std::string& format) {
  const bool lattice = format == "rigidlibrary-lattice";
  if (!lattice && format != "rigidlibrary-sim")
    throw InputError("unknown contact-list format '" + format +
                     "' (expected rigidlibrary-lattice, rigidlibrary-sim or traj-h5)");
  std::ifstream f(path);
  if (!f) throw InputError(path + ": cannot open");
  ContactList list;
  list.source = path;
  const size_t minimum = lattice ? 5 : 7;
  std::string text;
  long line = 0;
  while (std::getline(f, text)) {
    ++line;
    if (text.find_first_not_of(" \t\r") == std::string::npos || text[text.find_first_not_of(" \t")] == '#') continue;
    if (lattice) std::replace(text.begin(), text.end(), ',', ' ');
    const std::vector<double> v = numbersOf(text, path + ":" + std::to_string(line));
    if (v.size() < minimum)
      bad(path, line, "expected " + std::to_string(minimum) + " fields (" +
                          (lattice ? "i,j,nx,ny,fullmobi" : "i j nx ny fullmobi fn ft ...") + "), found " +
                          std::to_string(v.size()));
    RigidContact c{index(v[0], lattice ? 1 : 0, path, line), index(v[1], lattice ? 1 : 0, path, line), 0};
    if (c.i == c.j) bad(path, line, "a particle in contact with itself");
    if (v[4] != 0 && v[4] != 1) bad(path, line, "fullmobi must be 0 (locked) or 1 (sliding)");
    c.bonds = v[4] == 0 ? 2 : 1;
    list.particles = std::max(list.particles, std::max(c.i, c.j) + 1);
    list.contacts.push_back(c);
  }
  if (line == 0) throw InputError(path + ": empty file");
  return list;
}

}  // namespace thicket
