// Argument checks shared by all modules: they throw the typed errors of errors.hpp with
// the argument's name and its sizes or offending value in the message.
#pragma once

#include <Eigen/Core>
#include <string>
#include <string_view>

#include "tubempc/common/errors.hpp"

namespace tubempc {

using Matrix = Eigen::MatrixXd;
using Vector = Eigen::VectorXd;

// "A (3x2)" for messages.
std::string describe_size(std::string_view name, const Eigen::Ref<const Eigen::MatrixXd>& m);

// Throws InvalidValueError naming `name` and the first non-finite entry.
void require_finite(std::string_view name, const Eigen::Ref<const Eigen::MatrixXd>& m);

// Throws DimensionError unless m is rows x cols (a negative count is not checked).
// (Eigen::Ref: vectors and matrices bind without a copy, so the checks do not allocate.)
void require_size(std::string_view name, const Eigen::Ref<const Eigen::MatrixXd>& m, Eigen::Index rows,
                  Eigen::Index cols);

// Throws DimensionError unless m is square.
void require_square(std::string_view name, const Eigen::MatrixXd& m);

// Largest |eigenvalue|.
double spectral_radius(const Eigen::MatrixXd& m);

// Throws NotSchurError naming `name` and rho unless spectral_radius(m) < 1.
void require_schur(std::string_view name, const Eigen::MatrixXd& m);

}  // namespace tubempc
