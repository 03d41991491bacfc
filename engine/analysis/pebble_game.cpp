#include "engine/analysis/pebble_game.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace thicket {
namespace {

constexpr int kPebbles = 3;  // k = l = 3: two translations and one rotation per disk

// The directed pebble graph: a bond covered by a pebble of x is an edge x -> y in out[x].
class PebbleGraph {
 public:
  explicit PebbleGraph(int n) : pebbles_(n, kPebbles), out_(n), seen_(n, 0), parent_(n, -1) {}

  int pebbles(int v) const { return pebbles_[v]; }

  // Brings one free pebble to root from a vertex reachable along directed bonds, never taking one from
  // root itself or from the blocked vertices; reverses the path it came along. With collect, every vertex
  // the search saw is appended to it (the region, when the search fails).
  bool fetch(int root, int blockA, int blockB, std::vector<int>* collect = nullptr) {
    const int mark = ++stamp_;
    seen_[root] = mark;
    if (blockA >= 0) seen_[blockA] = mark;
    if (blockB >= 0) seen_[blockB] = mark;
    stack_.assign(1, root);
    while (!stack_.empty()) {
      const int x = stack_.back();
      stack_.pop_back();
      if (collect && x != root) collect->push_back(x);
      for (int y : out_[x]) {
        if (seen_[y] == mark) continue;
        seen_[y] = mark;
        parent_[y] = x;
        if (pebbles_[y] > 0) {
          moveAlongPath(root, y);
          return true;
        }
        stack_.push_back(y);
      }
    }
    return false;
  }

  // Gathers as many pebbles as the graph allows on the two ends of a bond (at most 3 each).
  int gather(int u, int v) {
    while (pebbles_[u] < kPebbles && fetch(u, v, -1)) {}
    while (pebbles_[v] < kPebbles && fetch(v, u, -1)) {}
    return pebbles_[u] + pebbles_[v];
  }

  void cover(int u, int v) {
    if (pebbles_[u] > 0) {
      --pebbles_[u];
      out_[u].push_back(v);
    } else {
      --pebbles_[v];
      out_[v].push_back(u);
    }
  }

  int freePebbles() const {
    int s = 0;
    for (int p : pebbles_) s += p;
    return s;
  }

 private:
  void moveAlongPath(int root, int source) {
    --pebbles_[source];
    ++pebbles_[root];
    for (int y = source; y != root; y = parent_[y]) {  // edge parent -> y becomes y -> parent
      const int x = parent_[y];
      auto& edges = out_[x];
      auto it = std::find(edges.begin(), edges.end(), y);
      *it = edges.back();
      edges.pop_back();
      out_[y].push_back(x);
    }
  }

  std::vector<int> pebbles_;
  std::vector<std::vector<int>> out_;
  std::vector<int> seen_, parent_, stack_;
  int stamp_ = 0;
};

struct Bond {
  int u, v;
  bool independent;
};

// The rigid cluster spanned by independent bond (u, v), whose ends hold exactly 3 pebbles (pinned): every
// disk, reached over the contact graph, from which no free pebble can be fetched.
std::vector<int> clusterOfBond(PebbleGraph& g, const std::vector<std::vector<int>>& neighbours, int u, int v,
                               std::vector<int>& tested, int round) {
  std::vector<int> cluster = {u, v}, queue = {u, v}, region;
  tested[u] = tested[v] = round;
  while (!queue.empty()) {
    const int x = queue.back();
    queue.pop_back();
    for (int w : neighbours[x]) {
      if (tested[w] == round) continue;
      tested[w] = round;
      if (g.pebbles(w) > 0) continue;
      region.clear();
      if (g.fetch(w, u, v, &region)) continue;
      cluster.push_back(w);
      queue.push_back(w);
      for (int r : region)  // a failed search saw only disks that cannot reach a free pebble either
        if (tested[r] != round) {
          tested[r] = round;
          cluster.push_back(r);
          queue.push_back(r);
        }
    }
  }
  return cluster;
}

}  // namespace

RigidityResult playPebbleGame(int n, const std::vector<RigidContact>& contacts) {
  if (n < 0) throw std::invalid_argument("pebble game: negative particle count");
  RigidityResult r;
  r.particles = n;
  PebbleGraph g(n);
  std::vector<Bond> bonds;
  std::vector<std::vector<int>> neighbours(n);
  for (const RigidContact& c : contacts) {
    if (c.i < 0 || c.j < 0 || c.i >= n || c.j >= n || c.i == c.j)
      throw std::invalid_argument("pebble game: contact " + std::to_string(c.i) + "-" + std::to_string(c.j) +
                                  " outside 0.." + std::to_string(n - 1) + " or a self-contact");
    ++r.contacts;
    if (c.bonds > 0) {
      neighbours[c.i].push_back(c.j);
      neighbours[c.j].push_back(c.i);
    }
    for (int b = 0; b < c.bonds; ++b) {
      const bool independent = g.gather(c.i, c.j) > kPebbles;
      if (independent) g.cover(c.i, c.j);
      else ++r.redundantBonds;
      bonds.push_back({c.i, c.j, independent});
    }
  }
  r.bonds = static_cast<int>(bonds.size());

  std::vector<int> label(n, -1), tested(n, 0);
  std::vector<std::vector<int>> clusters;
  int round = 0;
  for (const Bond& b : bonds) {
    if (!b.independent) continue;
    if (label[b.u] >= 0 || label[b.v] >= 0) continue;  // inside a found cluster, or between two
    if (g.gather(b.u, b.v) > kPebbles) continue;        // a floppy bond: its ends move relative to each other
    std::vector<int> cluster = clusterOfBond(g, neighbours, b.u, b.v, tested, ++round);
    for (int x : cluster) label[x] = static_cast<int>(clusters.size());
    clusters.push_back(std::move(cluster));
  }
  r.freePebbles = g.freePebbles();

  std::vector<int> order(clusters.size());
  for (size_t k = 0; k < order.size(); ++k) order[k] = static_cast<int>(k);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return clusters[a].size() > clusters[b].size(); });
  std::vector<int> rank(clusters.size());
  for (size_t k = 0; k < order.size(); ++k) {
    rank[order[k]] = static_cast<int>(k);
    r.clusterSizes.push_back(static_cast<int>(clusters[order[k]].size()));
  }
  r.clusterOf.assign(n, -1);
  for (int x = 0; x < n; ++x)
    if (label[x] >= 0) r.clusterOf[x] = rank[label[x]];
  return r;
}

}  // namespace thicket
