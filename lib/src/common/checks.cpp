#include "tubempc/common/checks.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <sstream>

namespace tubempc {

std::string describe_size(std::string_view name, const Eigen::Ref<const Eigen::MatrixXd>& m) {
  std::ostringstream os;
  os << name << " (" << m.rows() << "x" << m.cols() << ")";
  return os.str();
}

void require_finite(std::string_view name, const Eigen::Ref<const Eigen::MatrixXd>& m) {
  for (Eigen::Index j = 0; j < m.cols(); ++j) {
    for (Eigen::Index i = 0; i < m.rows(); ++i) {
      if (!std::isfinite(m(i, j))) {
        std::ostringstream os;
        os << name << "(" << i << "," << j << ") = " << m(i, j) << " is not finite";
        throw InvalidValueError(os.str());
      }
    }
  }
}

void require_size(std::string_view name, const Eigen::Ref<const Eigen::MatrixXd>& m, Eigen::Index rows,
                  Eigen::Index cols) {
  if ((rows >= 0 && m.rows() != rows) || (cols >= 0 && m.cols() != cols)) {
    std::ostringstream os;
    os << describe_size(name, m) << " must be " << (rows >= 0 ? std::to_string(rows) : "*")
       << "x" << (cols >= 0 ? std::to_string(cols) : "*");
    throw DimensionError(os.str());
  }
}

void require_square(std::string_view name, const Eigen::MatrixXd& m) {
  if (m.rows() != m.cols()) {
    throw DimensionError(describe_size(name, m) + " must be square");
  }
}

double spectral_radius(const Eigen::MatrixXd& m) {
  if (m.size() == 0) return 0.0;
  Eigen::EigenSolver<Eigen::MatrixXd> es(m, false);
  return es.eigenvalues().cwiseAbs().maxCoeff();
}

void require_schur(std::string_view name, const Eigen::MatrixXd& m) {
  require_square(name, m);
  const double rho = spectral_radius(m);
  if (!(rho < 1.0)) {
    std::ostringstream os;
    os << name << " is not Schur stable: spectral radius " << rho << " >= 1";
    throw NotSchurError(os.str());
  }
}

}  // namespace tubempc
