#include "fem/hex8.hpp"

#include <Eigen/Dense>

namespace shard::fem {

double hex8_jacobian(const HexCoords& c, double xi, double eta, double zeta) {
  Eigen::Matrix3d jac = Eigen::Matrix3d::Zero();
  for (int i = 0; i < 8; ++i) {
    const auto& n = hex8_natural[i];
    // dN_i/dxi_k of N_i = (1 + xi xi_i)(1 + eta eta_i)(1 + zeta zeta_i) / 8.
    double a = 1 + xi * n[0], b = 1 + eta * n[1], d = 1 + zeta * n[2];
    Eigen::Vector3d dn(n[0] * b * d / 8, a * n[1] * d / 8, a * b * n[2] / 8);
    Eigen::Vector3d x(c.x[i], c.y[i], c.z[i]);
    jac += x * dn.transpose();
  }
  return jac.determinant();
}

double hex8_volume_gauss(const HexCoords& c) {
  const double g = 1.0 / std::sqrt(3.0);
  double volume = 0;
  for (double xi : {-g, g})
    for (double eta : {-g, g})
      for (double zeta : {-g, g}) volume += hex8_jacobian(c, xi, eta, zeta);  // Gauss weights are 1
  return volume;
}

}  // namespace shard::fem
