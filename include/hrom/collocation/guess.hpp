#pragma once
/// \file
/// Initial guesses on the knots: linear between two boundary states, or a user
/// trajectory (for example a simulated rollout) resampled onto the knot times.
#include <Eigen/Core>

#include "hrom/collocation/layout.hpp"
#include "hrom/collocation/problem.hpp"

namespace hrom::collocation {

/// Knot values: states nx x (N+1), controls nu x (N+1), and t_f.
struct Guess {
  /// x_j at the knots, nx x (N+1).
  Eigen::MatrixXd states;
  /// u_j at the knots, nu x (N+1).
  Eigen::MatrixXd controls;
  /// t_f, the horizon length.
  double final_time = 1.0;
};

/// Knot times t_j = t0 + tau_j t_f (size N+1).
Eigen::VectorXd knot_times(const ProblemData& p, double final_time);

/// States linear in tau from x0 to xN (size nx each), constant control u (size nu;
/// empty = zero), horizon final_time.
Guess linear_guess(const ProblemData& p, const Eigen::VectorXd& x0, const Eigen::VectorXd& xN, double final_time,
                   const Eigen::VectorXd& u = Eigen::VectorXd());

/// Resample a trajectory given at increasing times (size K >= 1) with states
/// (nx x K) and controls (nu x K) onto the knots of a horizon final_time, by
/// linear interpolation (held constant outside the samples). Throws
/// std::invalid_argument on mismatched sizes or times that do not increase.
Guess resample_guess(const ProblemData& p, const Eigen::VectorXd& times, const Eigen::MatrixXd& states,
                     const Eigen::MatrixXd& controls, double final_time);

/// Pack a guess into the decision vector Y (Layout order). Throws std::invalid_argument
/// when its sizes do not match the layout.
Eigen::VectorXd pack_guess(const Layout& layout, const Guess& g);

}  // namespace hrom::collocation
