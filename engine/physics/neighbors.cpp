#include "engine/physics/neighbors.h"
#include "engine/core/parallel.h"


#include <algorithm>
#include <cmath>

namespace thicket {
namespace {

// At most 4096 cells per axis: a huge box (or a tiny cutoff) must not ask for more cells than memory.
int cellsAlong(double length, double minEdge) {
  if (!(length > 0) || !(minEdge > 0)) return 1;
  return static_cast<int>(std::clamp(std::floor(length / minEdge), 1.0, 4096.0));
}

int clampCell(int c, int n) { return c < 0 ? 0 : (c >= n ? n - 1 : c); }

int wrapIndex(int c, int n) { return ((c % n) + n) % n; }

// Neighbour cells of (cx, cy, cz) as a sorted, duplicate-free list; for the z layers across the sheared
// boundary the x window is shifted by the Lees-Edwards offset (docs/physics.md §4.8).
void neighbourCells(const CellGrid& g, const Box& box, double reach, int cx, int cy, int cz,
                    std::vector<int>& out) {
  out.clear();
  const int dzLo = g.nz >= 3 ? -1 : -(g.nz - 1), dzHi = g.nz >= 3 ? 1 : g.nz - 1;
  for (int dz = dzLo; dz <= dzHi; ++dz) {
    const int z = cz + dz;
    double shift = 0.0;
    if (z >= g.nz) shift = -box.offset;  // j lies across the top: its image is at x_j + D
    if (z < 0) shift = box.offset;
    const int zc = wrapIndex(z, g.nz);
    double lo = cx - 1, hi = cx + 1;
    if (shift != 0.0) {
      lo = std::floor((cx * g.hx + shift - reach) / g.hx);
      hi = std::floor(((cx + 1) * g.hx + shift + reach) / g.hx);
    }
    int xlo = 0, xhi = g.nx - 1;
    if (hi - lo + 1 < g.nx && g.nz >= 3) {  // else few cells: take the whole row
      xlo = static_cast<int>(lo);
      xhi = static_cast<int>(hi);
    }
    const int ylo = g.ny >= 3 ? cy - 1 : 0, yhi = g.ny >= 3 ? cy + 1 : g.ny - 1;
    for (int y = ylo; y <= yhi; ++y)
      for (int x = xlo; x <= xhi; ++x)
        out.push_back((zc * g.ny + wrapIndex(y, g.ny)) * g.nx + wrapIndex(x, g.nx));
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
}

}  // namespace

CellGrid buildCells(const Box& box, const std::vector<Vec3>& x, double minEdge) {
  CellGrid g;
  g.nx = cellsAlong(box.lx, minEdge);
  g.ny = box.monolayer() ? 1 : cellsAlong(box.ly, minEdge);
  g.nz = cellsAlong(box.lz, minEdge);
  g.hx = box.lx / g.nx;
  g.hy = box.monolayer() ? 1.0 : box.ly / g.ny;
  g.hz = box.lz / g.nz;
  const int n = static_cast<int>(x.size());
  std::vector<int> cellOf(n);
  parallelFor(0, n, 1024, [&](const IndexRange& r) {
    for (int i = r.begin(); i != r.end(); ++i) {
      const int cx = clampCell(static_cast<int>(x[i].x() / g.hx), g.nx);
      const int cy = box.monolayer() ? 0 : clampCell(static_cast<int>(x[i].y() / g.hy), g.ny);
      const int cz = clampCell(static_cast<int>(x[i].z() / g.hz), g.nz);
      cellOf[i] = (cz * g.ny + cy) * g.nx + cx;
    }
  });
  g.cellStart.assign(g.cells() + 1, 0);
  for (int i = 0; i < n; ++i) ++g.cellStart[cellOf[i] + 1];
  for (int c = 0; c < g.cells(); ++c) g.cellStart[c + 1] += g.cellStart[c];
  g.cellParticles.resize(n);
  std::vector<int> fill(g.cellStart.begin(), g.cellStart.end() - 1);
  for (int i = 0; i < n; ++i) g.cellParticles[fill[cellOf[i]]++] = i;
  return g;
}

void buildTouchLists(PairList& p, int n) {
  p.touchStart.assign(n + 1, 0);
  for (int k = 0; k < p.size(); ++k) {
    ++p.touchStart[p.first[k] + 1];
    ++p.touchStart[p.second[k] + 1];
  }
  for (int i = 0; i < n; ++i) p.touchStart[i + 1] += p.touchStart[i];
  p.touch.resize(2 * p.size());
  std::vector<int> fill(p.touchStart.begin(), p.touchStart.end() - 1);
  for (int k = 0; k < p.size(); ++k) {  // pair order is ascending, so each touch list is ascending
    p.touch[fill[p.first[k]]++] = k;
    p.touch[fill[p.second[k]]++] = k;
  }
}

PairList buildPairList(const Box& box, const std::vector<Vec3>& x, const std::vector<double>& a,
                       const PairCriterion& c) {
  const int n = static_cast<int>(x.size());
  const double amax = n ? *std::max_element(a.begin(), a.end()) : 1.0;
  const double reach = c.cutoff(amax, amax);
  const CellGrid g = buildCells(box, x, reach);
  // Fixed chunks, results kept per chunk and joined in order: the list does not depend on scheduling.
  constexpr int kChunk = 64;
  const int chunks = (n + kChunk - 1) / kChunk;
  std::vector<std::vector<std::pair<int, int>>> found(chunks);
  parallelFor(0, chunks, 1, [&](const IndexRange& r) {
    std::vector<int> cells;
    std::vector<int> partners;
    for (int ch = r.begin(); ch != r.end(); ++ch) {
      auto& out = found[ch];
      for (int i = ch * kChunk; i < std::min(n, (ch + 1) * kChunk); ++i) {
        const int cx = clampCell(static_cast<int>(x[i].x() / g.hx), g.nx);
        const int cy = box.monolayer() ? 0 : clampCell(static_cast<int>(x[i].y() / g.hy), g.ny);
        const int cz = clampCell(static_cast<int>(x[i].z() / g.hz), g.nz);
        neighbourCells(g, box, reach, cx, cy, cz, cells);
        partners.clear();
        for (int cell : cells)
          for (int s = g.cellStart[cell]; s < g.cellStart[cell + 1]; ++s) {
            const int j = g.cellParticles[s];
            if (j <= i) continue;
            int zoff;
            const double r2 = box.separation(x[i], x[j], zoff).squaredNorm();
            const double cut = c.cutoff(a[i], a[j]);
            if (r2 < cut * cut) partners.push_back(j);
          }
        std::sort(partners.begin(), partners.end());
        for (int j : partners) out.emplace_back(i, j);
      }
    }
  });
  PairList p;
  std::size_t total = 0;
  for (const auto& f : found) total += f.size();
  p.first.reserve(total);
  p.second.reserve(total);
  for (const auto& f : found)
    for (const auto& [i, j] : f) {
      p.first.push_back(i);
      p.second.push_back(j);
    }
  buildTouchLists(p, n);
  return p;
}

PairList buildPairListAllPairs(const Box& box, const std::vector<Vec3>& x, const std::vector<double>& a,
                               const PairCriterion& c) {
  const int n = static_cast<int>(x.size());
  PairList p;
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) {
      int zoff;
      const double cut = c.cutoff(a[i], a[j]);
      if (box.separation(x[i], x[j], zoff).squaredNorm() < cut * cut) {
        p.first.push_back(i);
        p.second.push_back(j);
      }
    }
  buildTouchLists(p, n);
  return p;
}

double largestOverlap(const Packing& p, int* first, int* second) {
  PairCriterion c;
  c.rangeFactor = 2.0;
  const PairList list = buildPairList(p.box, p.position, p.radius, c);
  double worst = 0;
  for (int k = 0; k < list.size(); ++k) {
    const int i = list.first[k], j = list.second[k];
    int z;
    const double r = p.box.separation(p.position[i], p.position[j], z).norm();
    if (first && (2.0 - 2.0 * r / (p.radius[i] + p.radius[j])) > worst) {
      *first = i;
      *second = j;
    }
    worst = std::max(worst, 2.0 - 2.0 * r / (p.radius[i] + p.radius[j]));
  }
  return worst;
}

}  // namespace thicket
