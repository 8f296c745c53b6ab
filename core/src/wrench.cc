#include "fcgrasp/wrench.h"

#include <Eigen/Geometry>

namespace fcgrasp {

WrenchMatrix PrimitiveWrenches(const Eigen::Vector3d& p, const Eigen::Matrix3Xd& edges,
                               const Eigen::Vector3d& c, double rho) {
  WrenchMatrix w(6, edges.cols());
  for (Eigen::Index j = 0; j < edges.cols(); ++j) {
    w.col(j) = PrimitiveWrench(p, edges.col(j), c, rho);
  }
  return w;
}

}  // namespace fcgrasp
