#pragma once
/// \file
/// The RK4 step of the MPC's delay compensation (MpcThrust carries the optimizer's model
/// over a latency, docs/controllers.md "Real time").
#include "hrom/control/thrust_ocp_model.hpp"

namespace hrom {

/// The prediction's largest step [s]: a foot that touches down during a prediction brings
/// the stance mode in (about 3500 1/s on the shipped walk), which the state at its start
/// does not show.
inline constexpr double kMaxPredictionStep = 2.5e-4;

/// RK4's step for x_dot = f(x, u, t) near (x, u, t): at most `max_step` [s] and at most
/// 1 / rho, where rho [1/s] is the spectral radius of df/dx (13 x 13) there. RK4 is
/// stable for |h lambda| below about 2.8 on the real axis. The model's fastest mode is the
/// smooth friction at the stance feet against the body's roll (about 3500 1/s on the
/// shipped walk), so a fixed step chosen for the body's motion (1 ms) diverges. The
/// margin of 2.8 covers a mode that stiffens along the way.
/// Throws std::invalid_argument unless max_step > 0.
double stable_rk4_step(const ThrustOcpModel& f, const Eigen::Matrix<double, 13, 1>& x, const Vec4<double>& u,
                       double t, double max_step);

}  // namespace hrom
