// Initial guesses on the knots (guess.hpp).
#include "hrom/collocation/guess.hpp"

#include <sstream>
#include <stdexcept>

namespace hrom::collocation {

Eigen::VectorXd knot_times(const ProblemData& p, double final_time) {
  return Eigen::VectorXd::Constant(p.num_intervals + 1, p.t0) + final_time * p.knot_fractions();
}

Guess linear_guess(const ProblemData& p, const Eigen::VectorXd& x0, const Eigen::VectorXd& xN, double final_time,
                   const Eigen::VectorXd& u) {
  detail::require_size(x0, p.nx, "linear_guess x0");
  detail::require_size(xN, p.nx, "linear_guess xN");
  if (u.size() != 0) detail::require_size(u, p.nu, "linear_guess u");
  const Eigen::VectorXd tau = p.knot_fractions();
  Guess g;
  g.final_time = final_time;
  g.states.resize(p.nx, p.num_intervals + 1);
  g.controls.resize(p.nu, p.num_intervals + 1);
  for (int j = 0; j <= p.num_intervals; ++j) {
    g.states.col(j) = (1.0 - tau(j)) * x0 + tau(j) * xN;
    g.controls.col(j) = u.size() ? u : Eigen::VectorXd::Zero(p.nu);
  }
  return g;
}

Guess resample_guess(const ProblemData& p, const Eigen::VectorXd& times, const Eigen::MatrixXd& states,
                     const Eigen::MatrixXd& controls, double final_time) {
  const Eigen::Index K = times.size();
  if (K < 1 || states.rows() != p.nx || states.cols() != K || controls.rows() != p.nu ||
      controls.cols() != K) {
    std::ostringstream s;
    s << "collocation: resample_guess needs times (K), states (nx x K), controls (nu x K) with "
         "nx = "
      << p.nx << ", nu = " << p.nu << "; got K = " << K << ", states " << states.rows() << " x "
      << states.cols() << ", controls " << controls.rows() << " x " << controls.cols();
    throw std::invalid_argument(s.str());
  }
  for (Eigen::Index k = 0; k + 1 < K; ++k)
    if (!(times(k + 1) > times(k))) {
      std::ostringstream s;
      s << "collocation: resample_guess times not strictly increasing at " << k << ": "
        << times(k) << ", " << times(k + 1);
      throw std::invalid_argument(s.str());
    }
  const Eigen::VectorXd t = knot_times(p, final_time);
  Guess g;
  g.final_time = final_time;
  g.states.resize(p.nx, t.size());
  g.controls.resize(p.nu, t.size());
  Eigen::Index k = 0;
  for (Eigen::Index j = 0; j < t.size(); ++j) {
    while (k + 2 < K && times(k + 1) < t(j)) ++k;
    if (K == 1 || t(j) <= times(0)) {
      g.states.col(j) = states.col(0);
      g.controls.col(j) = controls.col(0);
    } else if (t(j) >= times(K - 1)) {
      g.states.col(j) = states.col(K - 1);
      g.controls.col(j) = controls.col(K - 1);
    } else {
      const double s = (t(j) - times(k)) / (times(k + 1) - times(k));
      g.states.col(j) = (1.0 - s) * states.col(k) + s * states.col(k + 1);
      g.controls.col(j) = (1.0 - s) * controls.col(k) + s * controls.col(k + 1);
    }
  }
  return g;
}

Eigen::VectorXd pack_guess(const Layout& layout, const Guess& g) {
  if (g.states.rows() != layout.nx || g.states.cols() != layout.N + 1 ||
      g.controls.rows() != layout.nu || g.controls.cols() != layout.N + 1) {
    std::ostringstream s;
    s << "collocation: guess must be states " << layout.nx << " x " << layout.N + 1
      << " and controls " << layout.nu << " x " << layout.N + 1 << "; got " << g.states.rows()
      << " x " << g.states.cols() << " and " << g.controls.rows() << " x " << g.controls.cols();
    throw std::invalid_argument(s.str());
  }
  Eigen::VectorXd y(layout.num_variables());
  for (int j = 0; j <= layout.N; ++j) {
    y.segment(layout.state_index(j), layout.nx) = g.states.col(j);
    y.segment(layout.control_index(j), layout.nu) = g.controls.col(j);
  }
  y(layout.tf_index()) = g.final_time;
  return y;
}

}  // namespace hrom::collocation
