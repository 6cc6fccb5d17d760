#pragma once
/// Diagonal balancing of a square matrix (Parlett and Reinsch, Numer. Math. 13, 1969; LAPACK's
/// dgebal with job 'S'): a diagonal D of powers of two such that M̂ = D⁻¹ M D has each row
/// and column of comparable norm. The similarity is exact in floating point; it keeps the
/// eigenvalues, and exp(M) = D exp(M̂) D⁻¹.
///
/// The linearised loop mixes metres with pascals (entries 1e-11 beside 1e7): Eigen's
/// eigensolver and matrix exponential, which do not balance, are accurate there only
/// relative to the matrix's norm, and lose up to six digits on the small entries (the
/// pressure's pull on the body in e^{A T}, poles near z = 1). Balanced first, both are
/// accurate entry by entry.

#include <Eigen/Dense>
#include <cmath>

namespace airsusp::analysis {

/// M̂ = D⁻¹ M D and the diagonal of D.
struct BalancedMatrix {
  Eigen::MatrixXd matrix;
  Eigen::VectorXd scale;
};

inline BalancedMatrix balance(const Eigen::MatrixXd& m) {
  constexpr double kRadix = 2.0;
  BalancedMatrix out{m, Eigen::VectorXd::Ones(m.rows())};
  Eigen::MatrixXd& a = out.matrix;
  const Eigen::Index n = a.rows();
  for (bool converged = false; !converged;) {
    converged = true;
    for (Eigen::Index i = 0; i < n; ++i) {
      // Off-diagonal norms of column i and row i.
      const double column = a.col(i).cwiseAbs().sum() - std::fabs(a(i, i));
      const double row = a.row(i).cwiseAbs().sum() - std::fabs(a(i, i));
      if (column == 0.0 || row == 0.0 || !std::isfinite(column + row)) continue;
      double f = 1.0;
      double c = column;
      while (c < row / kRadix) {
        f *= kRadix;
        c *= kRadix * kRadix;
      }
      while (c > row * kRadix) {
        f /= kRadix;
        c /= kRadix * kRadix;
      }
      if ((c + row) / f < 0.95 * (column + row)) {
        converged = false;
        out.scale(i) *= f;
        a.row(i) /= f;
        a.col(i) *= f;
      }
    }
  }
  return out;
}

}  // namespace airsusp::analysis
