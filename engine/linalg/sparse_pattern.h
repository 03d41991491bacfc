// The pattern of a symmetric sparse matrix, the one type the solvers and the assembly share.
#pragma once
#include <vector>

namespace thicket {

// Upper triangle in compressed-column form (0-based, rows sorted within a column; CHOLMOD stype = +1).
struct SparsePattern {
  int n = 0;
  std::vector<int> colptr, rowidx;
  int nnz() const { return colptr.empty() ? 0 : colptr.back(); }
};

}  // namespace thicket
