#include "engine/linalg/block_jacobi.h"

#include <Eigen/Cholesky>
#include <stdexcept>

#include "engine/core/parallel.h"

namespace thicket {
namespace {

template <int B>
class BlockJacobi final : public LinearSolver {
 public:
  void analyze(const SparsePattern& pattern) override {
    if (pattern.n % B != 0) throw std::logic_error("block Jacobi: the pattern is not made of whole blocks");
    blocks_ = pattern.n / B;
    entry_.assign(static_cast<std::size_t>(blocks_) * B * B, -1);
    for (int c = 0; c < pattern.n; ++c) {
      const int j = c / B;
      for (int p = pattern.colptr[c]; p < pattern.colptr[c + 1]; ++p) {
        const int r = pattern.rowidx[p];
        if (r / B == j) entry_[index(j, r % B, c % B)] = p;
      }
    }
  }

  bool factorize(const std::vector<double>& values) override {
    inverse_.resize(entry_.size());
    const int bad = orderedReduce(blocks_, 256, 0, [&](int lo, int hi) {
      int failed = 0;
      for (int j = lo; j < hi; ++j) {
        Eigen::Matrix<double, B, B> m = Eigen::Matrix<double, B, B>::Zero();
        for (int k = 0; k < B; ++k)
          for (int r = 0; r <= k; ++r) {
            const int p = entry_[index(j, r, k)];
            if (p >= 0) m(r, k) = m(k, r) = values[p];
          }
        const Eigen::LLT<Eigen::Matrix<double, B, B>> llt(m);
        if (llt.info() != Eigen::Success) {
          ++failed;
          continue;
        }
        Eigen::Map<Eigen::Matrix<double, B, B>>(inverse_.data() + index(j, 0, 0)) =
            llt.solve(Eigen::Matrix<double, B, B>::Identity());
      }
      return failed;
    }, [](int a, int b) { return a + b; });
    return bad == 0;
  }

  void solve(const double* rhs, double* x, int ncols) override {
    const std::size_t n = static_cast<std::size_t>(blocks_) * B;
    parallelFor(0, blocks_, 256, [&](const IndexRange& rg) {
      for (int c = 0; c < ncols; ++c) solveRows(rhs + c * n, x + c * n, B * rg.begin(), B * rg.end());
    });
  }

  int localBlock() const override { return B; }
  void solveRows(const double* rhs, double* x, int lo, int hi) const override {
    for (int j = lo / B; j < hi / B; ++j) {
      const Eigen::Map<const Eigen::Matrix<double, B, B>> inv(inverse_.data() + index(j, 0, 0));
      Eigen::Map<Eigen::Matrix<double, B, 1>>(x + B * j) = inv * Eigen::Map<const Eigen::Matrix<double, B, 1>>(rhs + B * j);
    }
  }

  std::string name() const override { return "block-jacobi"; }

 private:
  static std::size_t index(int j, int r, int k) { return (static_cast<std::size_t>(j) * B + k) * B + r; }
  int blocks_ = 0;
  std::vector<int> entry_;        // position of entry (r, k) of block j in the values, -1 if not stored
  std::vector<double> inverse_;   // column-major B x B inverses
};

}  // namespace

std::unique_ptr<LinearSolver> makeBlockJacobi(int block) {
  switch (block) {
    case 1: return std::make_unique<BlockJacobi<1>>();
    case 3: return std::make_unique<BlockJacobi<3>>();
    case 6: return std::make_unique<BlockJacobi<6>>();
    default: throw std::logic_error("block Jacobi: block size must be 1, 3 or 6");
  }
}

}  // namespace thicket
