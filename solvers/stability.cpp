#include "stickslip/stability.hpp"

#include <cmath>

namespace stickslip {

Stability one_multiplier_stability(const Eigen::Matrix2d& M, double mu, double trivial) {
  Stability s;
  s.DP = M;
  s.eigenvalues = {std::complex<double>(mu), std::complex<double>(trivial)};
  s.count = 1;
  s.trivial = trivial;
  s.spectral_radius = std::abs(mu);
  s.stable = s.spectral_radius < 1.0;
  s.saddle_node = 1.0 - mu;
  s.period_doubling = 1.0 + mu;
  s.neimark_sacker = 1.0;
  return s;
}

Stability stability_of(const Eigen::Matrix2d& DP, bool autonomous) {
  if (autonomous) return one_multiplier_stability(DP, DP(0, 0), DP(1, 1));  // a 1D return map of x
  Stability s;
  s.DP = DP;
  const double tr = DP.trace(), det = DP.determinant();
  const double disc = 0.25 * tr * tr - det;
  if (disc >= 0.0) {
    // Real pair, without cancellation: λ1 = tr/2 ± √disc (the larger in modulus), λ2 = det/λ1.
    const double r = std::sqrt(disc);
    const double l1 = tr >= 0.0 ? 0.5 * tr + r : 0.5 * tr - r;
    const double l2 = l1 != 0.0 ? det / l1 : 0.0;
    s.eigenvalues = {std::complex<double>(l1), std::complex<double>(l2)};
  } else {
    const double im = std::sqrt(-disc);
    s.eigenvalues = {std::complex<double>(0.5 * tr, im), std::complex<double>(0.5 * tr, -im)};
  }
  s.spectral_radius = std::max(std::abs(s.eigenvalues[0]), std::abs(s.eigenvalues[1]));
  s.stable = s.spectral_radius < 1.0;
  s.saddle_node = det - tr + 1.0;
  s.period_doubling = det + tr + 1.0;
  s.neimark_sacker = det - 1.0;
  return s;
}

namespace {
// DP after map k, whose residual's derivatives are A (its start) and B (its end): B dz1 + A dz0 = 0.
void through_map(const Eigen::Matrix2d& A, const Eigen::Matrix2d& B, Eigen::Matrix2d& DP) {
  DP = (-B.partialPivLu().solve(A)) * DP;
}
}  // namespace

Stability stability(const EquationSystem& sys, const Eigen::VectorXd& u) {
  Eigen::Matrix2d DP = Eigen::Matrix2d::Identity();
  for (std::size_t k = 0; k < sys.maps(); ++k) {
    Eigen::Vector2d r;
    Eigen::Matrix<double, 2, 4> J;
    sys.map_jacobian(u, k, r, J);
    through_map(J.leftCols<2>(), J.rightCols<2>(), DP);
  }
  return stability_of(DP, sys.autonomous());
}

Stability stability_from_jacobian(const Eigen::MatrixXd& J, std::size_t maps, bool autonomous) {
  Eigen::Matrix2d DP = Eigen::Matrix2d::Identity();
  for (std::size_t k = 0; k < maps; ++k) {
    const auto row = static_cast<Eigen::Index>(2 * k), next = static_cast<Eigen::Index>(2 * ((k + 1) % maps));
    through_map(J.block<2, 2>(row, row), J.block<2, 2>(row, next), DP);
  }
  return stability_of(DP, autonomous);
}

}  // namespace stickslip
