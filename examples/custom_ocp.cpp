/// custom_ocp: an optimal control problem of your own with hrom's collocation and Ipopt.
/// A pendulum whose motor is too weak to lift it straight up swings itself up to the
/// upright position, at rest, as fast as it can: the final time t_f is a decision
/// variable.
///
///   minimize    t_f + w * integral_0^t_f tau^2 dt
///   subject to  m l^2 theta_ddot = tau - m g l sin(theta) - b theta_dot
///               |tau| <= tau_max < m g l,  (theta, theta_dot)(0) = (0, 0),  (theta, theta_dot)(t_f) = (pi, 0)
///
/// theta = 0 hangs down. Hermite-Simpson collocation on N intervals; derivatives by AD.
#include <cmath>
#include <cstdio>
#include <exception>

#include "hrom/collocation/collocation.hpp"

namespace col = hrom::collocation;

namespace {

constexpr double kPi = 3.14159265358979323846;

/// x = (theta [rad], theta_dot [rad/s]), u = (tau [N m]). Templated on the scalar S:
/// the transcription evaluates it on doubles and on first- and second-order AD scalars.
struct Pendulum {
  double mass_kg = 1.0, length_m = 1.0, gravity_mps2 = 9.81, damping_Nms = 0.1;
  template <class S>
  void operator()(const Eigen::Matrix<S, 2, 1>& x, const Eigen::Matrix<S, 1, 1>& u, const S& /*t*/,
                  Eigen::Matrix<S, 2, 1>& xdot) const {
    using std::sin;  // found by argument-dependent lookup for AD scalars
    const double inertia_kgm2 = mass_kg * length_m * length_m;
    xdot(0) = x(1);
    xdot(1) = (u(0) - mass_kg * gravity_mps2 * length_m * sin(x(0)) - damping_Nms * x(1)) / inertia_kgm2;
  }
};

/// Running cost L = w tau^2, integrated by Simpson's rule over each interval.
struct TorqueEffort {
  double weight = 0.01;  ///< [1/(N^2 m^2 s)]
  template <class X, class U, class S>
  S operator()(const X& /*x*/, const U& u, const S& /*t*/) const {
    return S(weight * u(0) * u(0));
  }
};

/// Terminal cost phi = t_f: with it the problem is minimum time.
struct FinalTime {
  template <class X, class S>
  S operator()(const X& /*x_N*/, const S& t_f) const {
    return t_f;
  }
};

}  // namespace

int main() {
  try {
    const Pendulum pendulum;
    const double tau_max_Nm = 0.4 * pendulum.mass_kg * pendulum.gravity_mps2 * pendulum.length_m;
    const int intervals = 60;

    /// The problem: sizes NX = 2, NU = 1 at compile time keep the AD vectors fixed-size.
    auto problem = col::make_problem<2, 1>(pendulum, intervals)
                       .with_running_cost(TorqueEffort{}, col::CostQuadrature::simpson)
                       .with_terminal_cost(FinalTime{});
    problem.set_final_time_bounds(1.0, 20.0);  // s: t_f is free in this range
    problem.set_control_bounds(Eigen::Matrix<double, 1, 1>(-tau_max_Nm), Eigen::Matrix<double, 1, 1>(tau_max_Nm));
    problem.set_initial_state(Eigen::Vector2d(0.0, 0.0));
    problem.set_final_state(Eigen::Vector2d(kPi, 0.0));

    /// The first guess: one swing back, then up, theta = pi s cos(2 pi (1 - s)) at s = t/t_f.
    /// From a straight line between hanging and upright Ipopt does not find the swings.
    const double tf_guess_s = 4.0;
    col::Guess guess;
    guess.final_time = tf_guess_s;
    guess.states.resize(2, intervals + 1);
    guess.controls.setZero(1, intervals + 1);
    for (int j = 0; j <= intervals; ++j) {
      const double s = static_cast<double>(j) / intervals, phase = 2.0 * kPi * (1.0 - s);
      guess.states.col(j) << kPi * s * std::cos(phase),
          kPi * (std::cos(phase) + 2.0 * kPi * s * std::sin(phase)) / tf_guess_s;
    }
    col::SolveOptions options;
    options.ipopt["max_iter"] = 200;  // any Ipopt option, by name
    const col::Solution solution = col::solve(problem, guess, options);

    const Eigen::Vector2d x_f = solution.states.col(intervals);
    std::printf("status %s after %d iterations\n", solution.status().c_str(), solution.iterations());
    std::printf("t_f = %.4f s, cost = %.4f, |tau| <= %.3f N m\n", solution.final_time, solution.cost,
                solution.controls.cwiseAbs().maxCoeff());
    std::printf("final state: theta = %.6f rad, theta_dot = %.2e rad/s (target pi = %.6f, 0)\n", x_f(0), x_f(1), kPi);

    /// An independent check of the plan: integrate the pendulum with RK4 under the
    /// solution's torque (linear between knots). Upright is unstable, so the rollout
    /// drifts; it stays close when the collocation grid resolves the motion.
    const auto torque = [&](double t, const Eigen::Vector2d& /*x*/) {
      return Eigen::Matrix<double, 1, 1>(solution.control(t));
    };
    const Eigen::Vector2d x_rk4 =
        col::simulate(pendulum, Eigen::Vector2d(0.0, 0.0), torque, 0.0, solution.final_time, 20000);
    std::printf("RK4 rollout of the torque: theta(t_f) = %.4f rad, theta_dot(t_f) = %.4f rad/s\n", x_rk4(0),
                x_rk4(1));

    const bool ok = solution.success() && std::abs(x_f(0) - kPi) < 1e-6 && std::abs(x_f(1)) < 1e-6 &&
                    std::abs(x_rk4(0) - kPi) < 0.01;
    return ok ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "custom_ocp: %s\n", e.what());
    return 2;
  }
}
