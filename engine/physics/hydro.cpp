#include "engine/physics/hydro.h"
#include "engine/core/parallel.h"


#include "engine/core/dofs.h"

namespace thicket {

template <int D>
BlockLayout<D> BlockLayout<D>::build(const PairList& pairs, int n) {
  BlockLayout<D> L;
  L.pattern.n = D * n;
  L.incoming.assign(n, 0);
  L.pairRank.resize(pairs.size());
  // pairs are sorted by first, so the pairs (i, j) of each j come in ascending i
  for (int k = 0; k < pairs.size(); ++k) L.pairRank[k] = L.incoming[pairs.second[k]]++;
  L.pattern.colptr.assign(D * n + 1, 0);
  for (int j = 0; j < n; ++j)
    for (int k = 0; k < D; ++k) L.pattern.colptr[D * j + k + 1] = D * L.incoming[j] + (k + 1);
  for (int c = 0; c < D * n; ++c) L.pattern.colptr[c + 1] += L.pattern.colptr[c];
  L.pattern.rowidx.resize(L.pattern.nnz());
  for (int j = 0; j < n; ++j)
    for (int k = 0; k < D; ++k)
      for (int r = 0; r <= k; ++r) L.pattern.rowidx[L.diagEntry(j, r, k)] = D * j + r;
  for (int p = 0; p < pairs.size(); ++p)
    for (int k = 0; k < D; ++k)
      for (int r = 0; r < D; ++r)
        L.pattern.rowidx[L.pairEntry(pairs.second[p], L.pairRank[p], r, k)] = D * pairs.first[p] + r;
  return L;
}

lub::ResistanceScalars pairResistance(const PairSet& pairs, int k, const std::vector<double>& radius, const Model& m,
                                      double springShare) {
  if (m.springStep <= 0 || pairs.kind[k] != PairKind::kContact) return pairs.resistance[k];
  const double ai = radius[pairs.list.first[k]], aj = radius[pairs.list.second[k]];
  contact::SpringStep spring = springStepOf(m, pairs.state[k], 0.5 * (ai + aj));
  spring.cn *= springShare;
  spring.ct *= springShare;
  return contact::withSpringStep(pairs.resistance[k], spring, ai, aj);
}

template <int D>
void assembleResistance(const BlockLayout<D>& L, const PairSet& pairs, const std::vector<double>& radius,
                        const Model& m, std::vector<double>& values, AssemblyScratch<D>& s) {
  const double drag = m.drag;
  const int np = pairs.size(), n = static_cast<int>(radius.size());
  values.resize(L.pattern.nnz());
  s.diagFirst.resize(np);
  s.diagSecond.resize(np);
  parallelFor(0, np, 256, [&](const IndexRange& rg) {
    for (int p = rg.begin(); p != rg.end(); ++p) {
      const int j = pairs.list.second[p];
      Block<D> off = Block<D>::Zero();
      if (pairs.kind[p] != PairKind::kIdle) {
        const lub::ResistanceScalars res = pairResistance(pairs, p, radius, m);
        const Vec3& nv = pairs.normal[p];
        off = lub::subBlock<D>(res, nv, 0, 1);  // rows of i, columns of j
        s.diagFirst[p] = lub::subBlock<D>(res, nv, 0, 0);
        s.diagSecond[p] = lub::subBlock<D>(res, nv, 1, 1);
      } else {
        s.diagFirst[p].setZero();
        s.diagSecond[p].setZero();
      }
      for (int k = 0; k < D; ++k)
        for (int r = 0; r < D; ++r) values[L.pairEntry(j, L.pairRank[p], r, k)] = off(r, k);
    }
  });
  parallelFor(0, n, 256, [&](const IndexRange& rg) {
    for (int i = rg.begin(); i != rg.end(); ++i) {
      Block<D> d = Block<D>::Zero();
      for (int k = 0; k < D; ++k) d(k, k) = drag * Dofs<D>::drag(k, radius[i]);
      for (int t = pairs.list.touchStart[i]; t < pairs.list.touchStart[i + 1]; ++t) {
        const int p = pairs.list.touch[t];
        d += pairs.list.first[p] == i ? s.diagFirst[p] : s.diagSecond[p];
      }
      for (int k = 0; k < D; ++k)
        for (int r = 0; r <= k; ++r) values[L.diagEntry(i, r, k)] = d(r, k);
    }
  });
}

template <int D>
Eigen::MatrixXd denseResistance(const PairSet& pairs, const std::vector<double>& radius, const Model& m) {
  const double drag = m.drag;
  const int n = static_cast<int>(radius.size());
  Eigen::MatrixXd R = Eigen::MatrixXd::Zero(D * n, D * n);
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < D; ++k) R(D * i + k, D * i + k) = drag * Dofs<D>::drag(k, radius[i]);
  for (int p = 0; p < pairs.size(); ++p) {
    if (pairs.kind[p] == PairKind::kIdle) continue;
    const int ij[2] = {pairs.list.first[p], pairs.list.second[p]};
    for (int al = 0; al < 2; ++al)
      for (int be = 0; be < 2; ++be)
        R.block<D, D>(D * ij[al], D * ij[be]) += lub::subBlock<D>(pairResistance(pairs, p, radius, m), pairs.normal[p], al, be);
  }
  return R;
}

template struct BlockLayout<3>;
template struct BlockLayout<6>;
template void assembleResistance<3>(const BlockLayout<3>&, const PairSet&, const std::vector<double>&, const Model&,
                                    std::vector<double>&, AssemblyScratch<3>&);
template void assembleResistance<6>(const BlockLayout<6>&, const PairSet&, const std::vector<double>&, const Model&,
                                    std::vector<double>&, AssemblyScratch<6>&);
template Eigen::MatrixXd denseResistance<3>(const PairSet&, const std::vector<double>&, const Model&);
template Eigen::MatrixXd denseResistance<6>(const PairSet&, const std::vector<double>&, const Model&);

}  // namespace thicket
