// The nominal walking reference of the LQR tube (DESIGN §3.1): a trajectory (x_ref, u_ref) of the
// exact discrete LIP, x_ref+ = A x_ref + B u_ref, whose ZMP follows a given sampled ZMP path z_k
// and whose CoM stays bounded. With u_ref_k = (z_{k+1} - z_k) / delta the ZMP is piecewise
// linear, and the LIP splits into modes that are solved exactly over each sample:
//   x_u = x_c + xdot_c / omega,  xdot_u = omega (x_u - x_z)   (unstable: solved backward from
//                                                              x_u(K) = z_K, the robot standing),
//   x_s = x_c - xdot_c / omega,  xdot_s = -omega (x_s - x_z)  (stable: solved forward from x_s(0) = z_0).
// Both recursions run in their stable direction, so no rounding is amplified by e^{omega t}; the
// x_u recursion is the discrete form of the bounded solution x_u(t) = omega int_t^inf
// e^{-omega (tau - t)} x_z(tau) dtau (DESIGN §4). The tube error e = x - x_ref then obeys
// e+ = Phi e + B c + D w exactly, so the restriction by R_n does not depend on the reference.
#pragma once

#include <Eigen/Core>

namespace tubempc {

struct LipReference {
  Eigen::MatrixXd states;  // (K+1) x 3: x_c, xdot_c, x_z at t_k = k delta
  Eigen::VectorXd inputs;  // K: the ZMP velocities
};

// zmp: z_0..z_K (K >= 1). Throws InvalidValueError for omega, delta <= 0 or a non-finite path.
LipReference lip_reference(double omega, double delta, const Eigen::VectorXd& zmp);

}  // namespace tubempc
