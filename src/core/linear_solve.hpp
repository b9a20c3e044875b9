// A small dense linear system, A x = b: the calibration's normal equations
// (at most 7 x 7) and the 6 x 6 stiffness of the affine elasticity.
#pragma once

#include <cmath>
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "core/error.hpp"

namespace rockdem {

// Gaussian elimination with partial pivoting; A is n x n, row-major. `what`
// names the system in the error a singular one throws.
inline std::vector<double> solve_linear(std::vector<double> A, std::vector<double> b,
                                        const std::string& what) {
  const std::size_t n = b.size();
  if (A.size() != n * n) throw Error(what + ": the matrix is not n x n for n unknowns (a bug)");
  for (std::size_t k = 0; k < n; ++k) {
    std::size_t piv = k;
    for (std::size_t i = k + 1; i < n; ++i)
      if (std::abs(A[i * n + k]) > std::abs(A[piv * n + k])) piv = i;
    if (A[piv * n + k] == 0.0) throw Error(what + ": singular system");
    for (std::size_t j = 0; j < n; ++j) std::swap(A[k * n + j], A[piv * n + j]);
    std::swap(b[k], b[piv]);
    for (std::size_t i = k + 1; i < n; ++i) {
      const double f = A[i * n + k] / A[k * n + k];
      for (std::size_t j = k; j < n; ++j) A[i * n + j] -= f * A[k * n + j];
      b[i] -= f * b[k];
    }
  }
  std::vector<double> x(n);
  for (std::size_t k = n; k-- > 0;) {
    double s = b[k];
    for (std::size_t j = k + 1; j < n; ++j) s -= A[k * n + j] * x[j];
    x[k] = s / A[k * n + k];
  }
  return x;
}

}  // namespace rockdem
