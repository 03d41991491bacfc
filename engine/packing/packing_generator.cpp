#include "engine/packing/packing_generator.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "engine/physics/neighbors.h"
#include "engine/core/errors.h"

namespace thicket {
namespace {

// splitmix64: a small counter-style generator whose stream is fixed by the seed on every platform.
struct Random {
  std::uint64_t s;
  std::uint64_t next() {
    std::uint64_t z = (s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
};

constexpr double kInflation = 1.01;  // minimise with radii 1% larger, so real gaps end open
constexpr double kTargetGap = 2e-3;  // smallest real reduced gap accepted
// Above the direct limit the packing is compressed from it in small steps, each relaxed with radii 0.2 %
// larger (1 % would put 0.83 above the bidisperse jamming point) until every gap exceeds 1e-3.
constexpr double kDenseInflation = 1.002;
constexpr double kDenseTargetGap = 1e-3;
constexpr double kCompressionStep = 0.005;  // area or volume fraction per compression step
constexpr int kMaxIterations = 200000;      // FIRE iterations per relaxation

struct Minimiser {
  Packing& p;
  std::vector<Vec3> v, f;
  PairList list;
  std::vector<Vec3> atBuild;
  PairCriterion crit;
  double inflation;

  Minimiser(Packing& packing, double inflate) : p(packing), inflation(inflate) {
    crit.rangeFactor = 2.0 * inflation;
    crit.skin = 0.4;
    v.assign(p.size(), Vec3::Zero());
    f = v;
    rebuild();
  }
  void rebuild() {
    list = buildPairList(p.box, p.position, p.radius, crit);
    atBuild = p.position;
  }
  void maybeRebuild() {
    double m = 0;
    for (int i = 0; i < p.size(); ++i) {
      int z;
      m = std::max(m, p.box.separation(atBuild[i], p.position[i], z).squaredNorm());
    }
    if (2 * std::sqrt(m) > crit.skin) rebuild();
  }
  // Harmonic overlap forces on inflated radii; returns the smallest real reduced gap among listed pairs.
  double forces() {
    std::fill(f.begin(), f.end(), Vec3::Zero());
    double minGap = 1e300;
    for (int k = 0; k < list.size(); ++k) {
      const int i = list.first[k], j = list.second[k];
      int z;
      const Vec3 d = p.box.separation(p.position[i], p.position[j], z);
      const double r = d.norm(), contact = p.radius[i] + p.radius[j];
      minGap = std::min(minGap, 2 * r / contact - 2);
      const double overlap = inflation * contact - r;
      if (overlap > 0 && r > 0) {
        const Vec3 push = overlap * d / r;
        f[i] -= push;
        f[j] += push;
      } else if (r == 0) {
        f[j] += Vec3(overlap, 0, 0);
      }
    }
    return minGap;
  }
};

// FIRE (Bitzek et al. 2006) with unit masses and stiffness on radii times inflation, until the smallest real
// reduced gap reaches targetGap; false if it does not within kMaxIterations.
bool relax(Packing& p, double inflation, double targetGap) {
  const int n = p.size();
  Minimiser m(p, inflation);
  double dt = 0.05, alpha = 0.1;
  const double dtMax = 0.3;
  int sinceNegative = 0;
  for (int it = 0; it < kMaxIterations; ++it) {
    const double minGap = m.forces();
    if (minGap >= targetGap) return true;
    double power = 0, vn = 0, fn = 0;
    for (int i = 0; i < n; ++i) {
      power += m.f[i].dot(m.v[i]);
      vn += m.v[i].squaredNorm();
      fn += m.f[i].squaredNorm();
    }
    vn = std::sqrt(vn);
    fn = std::sqrt(fn);
    if (power > 0) {
      for (int i = 0; i < n; ++i) m.v[i] = (1 - alpha) * m.v[i] + (fn > 0 ? alpha * vn / fn : 0.0) * m.f[i];
      if (++sinceNegative > 5) {
        dt = std::min(dt * 1.1, dtMax);
        alpha *= 0.99;
      }
    } else {
      for (auto& v : m.v) v.setZero();
      dt *= 0.5;
      alpha = 0.1;
      sinceNegative = 0;
    }
    for (int i = 0; i < n; ++i) {
      m.v[i] += dt * m.f[i];
      Vec3 step = dt * m.v[i];
      const double s = step.norm();
      if (s > 0.1) step *= 0.1 / s;  // no jumps through neighbours from the random start
      p.position[i] += step;
      p.box.wrap(p.position[i]);
    }
    m.maybeRebuild();
  }
  return false;
}

double directLimit(int dimension) { return dimension == 2 ? kDirectPhi2D : kDirectPhi3D; }

}  // namespace

int largeCount(const PackingRequest& q) {
  if (q.numberMixing) return static_cast<int>(std::lround(q.n * q.numberFractionLarge));
  const double w = std::pow(q.sizeRatio, q.dimension == 2 ? 2 : 3);
  return static_cast<int>(std::lround(q.n / (1.0 + w)));
}

Packing generatePacking(const PackingRequest& q) {
  if (q.dimension != 2 && q.dimension != 3)
    throw InputError("dimension must be 2 or 3 (got " + std::to_string(q.dimension) + ")");
  if (q.n < 2 || q.n > kMaxGeneratedParticles)
    throw InputError("n must be between 2 and " + std::to_string(kMaxGeneratedParticles) + " (got " +
                     std::to_string(q.n) + ")");
  const double maxPhi = q.dimension == 2 ? kMaxPhi2D : kMaxPhi3D;
  if (!(q.phi > 0 && q.phi <= maxPhi))
    throw InputError("phi must be in (0, " + std::string(q.dimension == 2 ? "0.835" : "0.635") + "] in " +
                     std::to_string(q.dimension) + "D (got " + std::to_string(q.phi) + ")");
  if (!(q.sizeRatio >= 1 && q.sizeRatio <= 4)) throw InputError("size_ratio must be in [1, 4]");
  if (q.numberMixing && !(q.numberFractionLarge >= 0 && q.numberFractionLarge <= 1))
    throw InputError("number_fraction_large must be in [0, 1]");
  Packing p;
  p.dimension = q.dimension;
  const int large = largeCount(q);
  p.radius.assign(q.n - large, 1.0);
  p.radius.insert(p.radius.end(), large, q.sizeRatio);
  double content = 0;
  for (double a : p.radius) content += q.dimension == 2 ? M_PI * a * a : (4.0 / 3.0) * M_PI * a * a * a;
  const double phi0 = std::min(q.phi, directLimit(q.dimension));  // where the random start is relaxed
  const double L0 = q.dimension == 2 ? std::sqrt(content / phi0) : std::cbrt(content / phi0);
  p.box = Box{L0, q.dimension == 2 ? 0.0 : L0, L0, 0.0};
  Random rng{q.seed * 0x2545F4914F6CDD1Dull + 12345};
  for (int i = 0; i < q.n; ++i) {
    const double x = rng.uniform() * L0, y = rng.uniform() * L0, z = rng.uniform() * L0;
    p.position.emplace_back(x, q.dimension == 2 ? 0.0 : y, z);
  }
  if (relax(p, kInflation, kTargetGap)) {
    // above the direct limit: compress affinely toward phi, relaxing after every step
    double phi = phi0;
    while (phi < q.phi) {
      const double next = std::min(q.phi, phi + kCompressionStep);
      const double side = q.dimension == 2 ? std::sqrt(content / next) : std::cbrt(content / next);
      const double s = side / p.box.lx;
      p.box = Box{side, q.dimension == 2 ? 0.0 : side, side, 0.0};
      for (Vec3& x : p.position) x *= s;
      if (!relax(p, kDenseInflation, kDenseTargetGap)) break;
      phi = next;
    }
    if (phi >= q.phi) return p;
  }
  throw std::runtime_error("the packing generator did not converge at phi = " + std::to_string(q.phi));
}

}  // namespace thicket
