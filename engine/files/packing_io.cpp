#include "engine/files/packing_io.h"

#include "engine/files/atomic_file.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <vector>


namespace thicket {

namespace {

constexpr double kMaxParticles = 1e7;   // more is a corrupt header, not a packing
constexpr double kMaxBoxLength = 1e6;   // box edge, units of the radius
constexpr double kMaxRadius = 1e3;



std::string at(const std::string& path, int line) { return path + ":" + std::to_string(line); }

}  // namespace

std::vector<double> numbersOf(const std::string& text, const std::string& where) {
  std::istringstream in(text);
  std::vector<double> v;
  std::string tok;
  while (in >> tok) {
    char* end = nullptr;
    const double d = std::strtod(tok.c_str(), &end);
    if (end == tok.c_str() || *end != '\0') throw InputError(where + ": '" + tok + "' is not a number");
    if (!std::isfinite(d)) throw InputError(where + ": '" + tok + "' is not a finite number");
    v.push_back(d);
  }
  return v;
}

Packing readPacking(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open the configuration file");
  std::string first, second;
  if (!std::getline(in, first)) throw InputError(path + ": the configuration file is empty");
  const bool own = first.rfind("# thicket-packing", 0) == 0;
  if (!own && first.rfind("#", 0) != 0)
    throw InputError(at(path, 1) + ": expected the header '# np1 np2 vf lx ly lz vf1 vf2 disp' (LF_DEM) or "
                     "'# thicket-packing 1'");
  int lineNo = 2;
  if (own) {  // skip the column-name comment line
    if (!std::getline(in, second)) throw InputError(at(path, 2) + ": missing header line");
    ++lineNo;
  }
  std::string values;
  if (!std::getline(in, values)) throw InputError(at(path, lineNo) + ": missing the header values");
  if (!own && !values.empty() && values[0] == '#') values = values.substr(1);
  const auto h = numbersOf(values, at(path, lineNo));
  Packing p;
  int expected;
  if (own) {
    if (h.size() != 7) throw InputError(at(path, lineNo) + ": expected 7 values 'dimension n lx ly lz offset strain'");
    p.dimension = static_cast<int>(h[0]);
    expected = static_cast<int>(h[1]);
    p.box = Box{h[2], h[3], h[4], h[5]};
    p.strain = h[6];
  } else {
    if (h.size() != 9) throw InputError(at(path, lineNo) + ": expected 9 header values 'np1 np2 vf lx ly lz vf1 vf2 disp'");
    for (int k : {0, 1})
      if (!(h[k] >= 0 && h[k] <= kMaxParticles && h[k] == std::floor(h[k])))
        throw InputError(at(path, lineNo) + ": np1 and np2 must be whole numbers from 0 to " +
                         std::to_string(static_cast<long>(kMaxParticles)));
    expected = static_cast<int>(h[0]) + static_cast<int>(h[1]);
    p.box = Box{h[3], h[4], h[5], h[8]};
    p.dimension = h[4] == 0.0 ? 2 : 3;
  }
  if (p.dimension != 2 && p.dimension != 3) throw InputError(at(path, lineNo) + ": dimension must be 2 or 3");
  if (!(p.box.lx > 0 && p.box.lz > 0 && p.box.ly >= 0) || (p.dimension == 3 && p.box.ly <= 0))
    throw InputError(at(path, lineNo) + ": box lengths must be positive (ly = 0 only for a 2D monolayer)");
  if (std::max({p.box.lx, p.box.ly, p.box.lz, std::abs(p.box.offset)}) > kMaxBoxLength)
    throw InputError(at(path, lineNo) + ": box lengths beyond " + std::to_string(static_cast<long>(kMaxBoxLength)) +
                     " radii: not a packing this engine can simulate");
  if (p.dimension == 2 && p.box.ly != 0.0) throw InputError(at(path, lineNo) + ": a 2D packing needs ly = 0");
  if (expected < 2) throw InputError(at(path, lineNo) + ": the particle count must be at least 2");
  if (p.box.offset < 0 || p.box.offset >= p.box.lx) p.box.offset -= p.box.lx * std::floor(p.box.offset / p.box.lx);
  std::string line;
  while (std::getline(in, line)) {
    ++lineNo;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const auto v = numbersOf(line, at(path, lineNo));
    if (v.size() < 4) throw InputError(at(path, lineNo) + ": expected 'x y z a'");
    const Vec3 x(v[0], v[1], v[2]);
    if (v[3] <= 0) throw InputError(at(path, lineNo) + ": the radius must be positive");
    if (v[3] > kMaxRadius) throw InputError(at(path, lineNo) + ": a radius above 1000 (units of the small radius)");
    const bool inside = x.x() >= 0 && x.x() <= p.box.lx && x.z() >= 0 && x.z() <= p.box.lz &&
                        (p.dimension == 2 ? x.y() == 0.0 : (x.y() >= 0 && x.y() <= p.box.ly));
    if (!inside)
      throw InputError(at(path, lineNo) + ": the particle lies outside the box" +
                       (p.dimension == 2 ? " (2D needs y = 0)" : ""));
    p.position.push_back(x);
    p.radius.push_back(v[3]);
  }
  if (p.size() != expected)
    throw InputError(path + ": the header announces " + std::to_string(expected) + " particles, the file has " +
                     std::to_string(p.size()));
  for (auto& x : p.position) p.box.wrap(x);
  return p;
}

namespace {

// The "x y z a" lines of every particle after a header, the whole file written atomically.
void writeParticleLines(const Packing& p, std::ostringstream& out, const std::string& path) {
  for (int i = 0; i < p.size(); ++i)
    out << p.position[i].x() << ' ' << p.position[i].y() << ' ' << p.position[i].z() << ' ' << p.radius[i] << '\n';
  try {
    writeFileAtomically(path, out.str());
  } catch (const std::runtime_error& e) {
    throw InputError(std::string(e.what()) + " (the configuration file)");
  }
}

}  // namespace

void writeLfdemPacking(const Packing& p, const std::string& path) {
  std::ostringstream out;
  const double amin = *std::min_element(p.radius.begin(), p.radius.end());
  int n1 = 0;
  double v1 = 0, v2 = 0;
  for (double a : p.radius) {
    const double v = p.dimension == 2 ? M_PI * a * a : (4.0 / 3.0) * M_PI * a * a * a;
    if (a == amin) { ++n1; v1 += v; } else { v2 += v; }
  }
  const double V = p.box.volume();
  out << "# np1 np2 vf lx ly lz vf1 vf2 disp\n" << std::setprecision(17);
  out << "# " << n1 << ' ' << p.size() - n1 << ' ' << (v1 + v2) / V << ' ' << p.box.lx << ' ' << p.box.ly << ' '
      << p.box.lz << ' ' << v1 / V << ' ' << v2 / V << ' ' << p.box.offset << '\n';
  writeParticleLines(p, out, path);
}

void writeThicketPacking(const Packing& p, const std::string& path) {
  std::ostringstream out;
  out << "# thicket-packing 1\n# dimension n lx ly lz offset strain, then x y z a\n" << std::setprecision(17);
  out << p.dimension << ' ' << p.size() << ' ' << p.box.lx << ' ' << p.box.ly << ' ' << p.box.lz << ' '
      << p.box.offset << ' ' << p.strain << '\n';
  writeParticleLines(p, out, path);
}

}  // namespace thicket
