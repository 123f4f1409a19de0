/// Thrust OCP pieces: the legs' Taylor expansion, the joint table's Taylor
/// coefficients, the running cost from weights, second derivatives of the thrust
/// model, a receding-horizon solve with its warm start, and stretch_walk.
#include <catch2/catch.hpp>
#include <random>
#include <stdexcept>
#include <thread>

#include "hrom/collocation/point_derivatives.hpp"
#include "hrom/control/optimal_thrust.hpp"
#include "hrom/control/thrust_ocp.hpp"
#include "hrom/control/thrust_ocp_model.hpp"
#include "hrom/core/kinematics.hpp"
#include "hrom/core/rotations.hpp"
#include "hrom/io/config.hpp"
#include "hrom/io/controllers.hpp"
#include "hrom/sim/walk.hpp"
#include "support/derivative_check.hpp"

using namespace hrom;

namespace {

/// Foot positions in body axes r_B(s) = hip_B[i] + p_H(q_i(s)) from the table.
std::array<Vec3<double>, 4> feet(const Model& model, const JointTrajectoryTable& table, double s) {
  Eigen::Matrix<double, 12, 1> q, qd;
  table.evaluate<double>(s, q, qd);
  std::array<Vec3<double>, 4> r;
  for (int i = 0; i < 4; ++i) {
    Vec3<double> p_H;
    Mat3<double> J;
    leg_kinematics<double>(Vec3<double>(q.segment<3>(3 * i)), p_H, J);
    r[i] = model.hip_B[i] + p_H;
  }
  return r;
}

double rel_err(const Vec3<double>& a, const Vec3<double>& b) {
  return (a - b).norm() / std::max(1.0, b.norm());
}

Mat3<double> random_spd3(std::mt19937& rng) {
  std::uniform_real_distribution<double> a(-1, 1);
  Mat3<double> M;
  for (int i = 0; i < 9; ++i) M(i) = a(rng);
  return M * M.transpose() + 0.5 * Mat3<double>::Identity();
}
Mat4<double> random_spd4(std::mt19937& rng) {
  std::uniform_real_distribution<double> a(-1, 1);
  Mat4<double> M;
  for (int i = 0; i < 16; ++i) M(i) = a(rng);
  return M * M.transpose() + 0.5 * Mat4<double>::Identity();
}

}  // namespace

TEST_CASE("leg_taylor matches central differences of the table's foot positions", "[control][taylor]") {
  const Config cfg = load_config(default_config_path());
  const TrotGait gait = make_gait(cfg);
  const JointTrajectoryTable table(gait, cfg.sim.duration);
  // The table is a cubic per sample step (1 ms) and only C1 across samples, so the
  // expansion points sit a quarter step past a sample and every stencil stays inside
  // one cubic piece (|offset| <= 2e-4 < 7.5e-4).
  for (double s0 : {0.8, 1.6, 2.35}) {
    const double s = s0 + 0.25 * table.step();
    const LegTaylor T = leg_taylor(cfg.model, table, s);
    const auto r0 = feet(cfg.model, table, s);
    const double h1 = 1e-6, h = 1e-4;
    const auto rp1 = feet(cfg.model, table, s + h1), rm1 = feet(cfg.model, table, s - h1);
    const auto rp = feet(cfg.model, table, s + h), rm = feet(cfg.model, table, s - h);
    const auto rp2 = feet(cfg.model, table, s + 2 * h), rm2 = feet(cfg.model, table, s - 2 * h);
    double moving = 0.0;
    for (int i = 0; i < 4; ++i) {
      INFO("s = " << s << ", leg " << i);
      CHECK(rel_err(T.r[i], r0[i]) < 1e-12);
      // dr: O(h^2) truncation ~1e-12 and roundoff eps |r| / h ~ 1e-10.
      CHECK(rel_err(T.dr[i], (rp1[i] - rm1[i]) / (2 * h1)) < 1e-7);
      // ddr: roundoff eps |r| / h^2 ~ 1e-8, truncation h^2 r'''' / 12 (r'''' of the
      // nonlinear kinematics of a cubic q) is small: 1e-5 leaves a wide margin.
      CHECK(rel_err(T.ddr[i], (rp[i] - 2 * r0[i] + rm[i]) / (h * h)) < 1e-5);
      // dddr: roundoff eps |r| / h^3 ~ 1e-4 dominates.
      CHECK(rel_err(T.dddr[i], (rp2[i] - 2 * rp[i] + 2 * rm[i] - rm2[i]) / (2 * h * h * h)) < 2e-3);
      moving = std::max(moving, T.dr[i].norm());
    }
    CHECK(moving > 1e-3);  // inside a swing: some foot moves
  }
}

namespace {
/// Whether two leg expansions are the same to the bit.
bool same_bits(const LegTaylor& a, const LegTaylor& b) {
  for (int i = 0; i < 4; ++i)
    for (int k = 0; k < 3; ++k)
      if (a.r[i](k) != b.r[i](k) || a.dr[i](k) != b.dr[i](k) || a.ddr[i](k) != b.ddr[i](k) ||
          a.dddr[i](k) != b.dddr[i](k))
        return false;
  return true;
}
}  // namespace

TEST_CASE("cached_leg_taylor returns leg_taylor's bits for every table, model and thread", "[control][taylor]") {
  const Config cfg = load_config(default_config_path());
  const JointTrajectoryTable table(make_gait(cfg), cfg.sim.duration);
  // A second sampling with other gait timing: the same times give other legs.
  Config slow = cfg;
  slow.gait.swing_time *= 1.5;
  const JointTrajectoryTable other(make_gait(slow), cfg.sim.duration);
  const JointTrajectoryTable copy = table;  // the same samples, so the same serial
  CHECK(copy.serial() == table.serial());
  CHECK(other.serial() != table.serial());
  CHECK(JointTrajectoryTable().serial() == 0);
  const Model wide = [&] {
    Model m = cfg.model;
    for (auto& hip : m.hip_B) hip(1) *= 1.3;  // other hips on the same table
    return m;
  }();
  // Knot and midpoint times as a solve visits them, several times over, interleaved
  // between the tables and the models so that each entry is read back after the others.
  auto check_all = [&](int& mismatches, int& differ) {
    for (int pass = 0; pass < 3; ++pass)
      for (int k = 0; k < 700; ++k) {
        const double s = 0.137 + 0.01 * k;  // past the table's end too (it wraps)
        for (const JointTrajectoryTable* tab : {&table, &other, &copy})
          for (const Model* model : {&cfg.model, &wide}) {
            if (!same_bits(cached_leg_taylor(*model, *tab, s), leg_taylor(*model, *tab, s))) ++mismatches;
          }
        if (!same_bits(leg_taylor(cfg.model, table, s), leg_taylor(cfg.model, other, s))) ++differ;
      }
  };
  int mismatches = 0, differ = 0;
  check_all(mismatches, differ);
  CHECK(mismatches == 0);
  CHECK(differ > 100);  // the tables do differ, so a key mix-up would show
  // Each thread has its own cache: two threads at once give the same bits.
  int m1 = 0, d1 = 0, m2 = 0, d2 = 0;
  std::thread a([&] { check_all(m1, d1); });
  std::thread b([&] { check_all(m2, d2); });
  a.join();
  b.join();
  CHECK(m1 == 0);
  CHECK(m2 == 0);
}

TEST_CASE("JointTrajectoryTable::taylor agrees with evaluate", "[control][taylor]") {
  const Config cfg = load_config(default_config_path());
  const JointTrajectoryTable table(make_gait(cfg), cfg.sim.duration);
  for (double s : {0.3, 0.8004, 1.6, 2.3517}) {
    std::array<JointVec<double>, 4> c;
    table.taylor(s, c);
    Eigen::Matrix<double, 12, 1> q, qd;
    table.evaluate<double>(s, q, qd);
    CHECK((c[0] - q).cwiseAbs().maxCoeff() < 1e-12);
    CHECK((c[1] - qd).cwiseAbs().maxCoeff() < 1e-9 * std::max(1.0, qd.cwiseAbs().maxCoeff()));
  }
}

TEST_CASE("ThrustRunningCost::from_weights reproduces the quadratic cost", "[control][cost]") {
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> a(-1, 1);
  for (int trial = 0; trial < 5; ++trial) {
    const Mat3<double> Qa = random_spd3(rng), Qw = random_spd3(rng);
    const Mat4<double> R = random_spd4(rng);
    const ThrustRunningCost cost = ThrustRunningCost::from_weights(Qa, Qw, R);
    hrom::ThrustOcpState x;
    for (int i = 0; i < 13; ++i) x(i) = 0.5 * a(rng);
    Vec4<double> u;
    for (int i = 0; i < 4; ++i) u(i) = 3.0 * a(rng);
    const Vec3<double> e = attitude_error<double>(Mat3<double>::Identity(),
                                                  rotation_zyx<double>(Vec3<double>(x.segment<3>(3))));
    const Vec3<double> w = x.segment<3>(9);
    const double expected = e.dot(Qa * e) + w.dot(Qw * w) + u.dot(R * u);
    CHECK(cost(x, u, 0.3) == Approx(expected).epsilon(1e-12));
  }
  const Mat3<double> I3 = Mat3<double>::Identity();
  const Mat4<double> I4 = Mat4<double>::Identity();
  Mat3<double> indefinite = I3;
  indefinite(1, 1) = -1.0;
  Mat3<double> unsymmetric = I3;
  unsymmetric(0, 1) = 0.3;
  Mat4<double> indefinite4 = I4;
  indefinite4(3, 3) = 0.0;
  CHECK_THROWS_AS(ThrustRunningCost::from_weights(indefinite, I3, I4), std::invalid_argument);
  CHECK_THROWS_AS(ThrustRunningCost::from_weights(I3, unsymmetric, I4), std::invalid_argument);
  CHECK_THROWS_AS(ThrustRunningCost::from_weights(I3, I3, indefinite4), std::invalid_argument);
  CHECK_NOTHROW(ThrustRunningCost::from_weights(I3, I3, I4));
}

TEST_CASE("ThrustRunningCost: the hand residual Jacobian equals AD and finite differences", "[control][cost][derivatives]") {
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> a(-1, 1);
  constexpr int nz = 18, nr = ThrustRunningCost::kResiduals;
  for (int trial = 0; trial < 20; ++trial) {
    const ThrustRunningCost cost = ThrustRunningCost::from_weights(random_spd3(rng), random_spd3(rng), random_spd4(rng));
    Eigen::Matrix<double, nz, 1> z;
    for (int i = 0; i < nz; ++i) z(i) = (i >= 3 && i < 6 ? 0.8 : 2.0) * a(rng);
    const auto rfun = [&cost](const auto& zz, auto& out) {
      using S = typename std::decay_t<decltype(zz)>::Scalar;
      const Eigen::Matrix<S, 13, 1> x = zz.template head<13>();
      const Eigen::Matrix<S, 4, 1> u = zz.template segment<4>(13);
      cost.residual(x, u, S(zz(17)), out);
    };
    Eigen::Matrix<double, nr, 1> r_ad, r;
    Eigen::Matrix<double, nr, nz> J_ad, J;
    collocation::point_jacobian<nr, nz>(rfun, z, nr, r_ad, J_ad);
    cost.residual_jacobian(z.head<13>(), z.segment<4>(13), z(17), r, J);
    CHECK((r - r_ad).cwiseAbs().maxCoeff() == 0.0);
    CHECK((J - J_ad).cwiseAbs().maxCoeff() <= 1e-13 * std::max(1.0, J_ad.cwiseAbs().maxCoeff()));
    auto fd = [&](const Eigen::VectorXd& zz, Eigen::VectorXd& y) {
      Eigen::Matrix<double, nr, 1> out;
      cost.residual(hrom::ThrustOcpState(zz.head(13)), Eigen::Matrix<double, 4, 1>(zz.segment(13, 4)), zz(17), out);
      y = out;
    };
    test::check_jacobian(fd, Eigen::VectorXd(z), Eigen::MatrixXd(J), 1e-7, "running cost residual Jacobian");
  }
}

TEST_CASE("thrust OCP model: weighted Hessian equals differences of the AD Jacobian", "[control][derivatives]") {
  const Config cfg;
  const TrotGait gait = make_gait(cfg);
  const JointTrajectoryTable table(gait, 3.5);
  ThrustOcpModel f;
  f.model = cfg.model;
  f.legs = &table;
  constexpr int nx = ThrustOcpModel::nx, nu = ThrustOcpModel::nu, nz = nx + nu + 1;
  const auto fun = [&f](const auto& z, auto& out) {
    using S = typename std::decay_t<decltype(z)>::Scalar;
    const Eigen::Matrix<S, nx, 1> x = z.template head<nx>();
    const Eigen::Matrix<S, nu, 1> u = z.template segment<nu>(nx);
    Eigen::Matrix<S, nx, 1> xd;
    f(x, u, S(z(nz - 1)), xd);
    out = xd;
  };
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> a(-1, 1);
  for (int trial = 0; trial < 4; ++trial) {
    Eigen::Matrix<double, nz, 1> z;
    z << 0.01 * a(rng), 0.005 * a(rng), 0.4675 + 0.001 * a(rng), 0.02 * a(rng), 0.02 * a(rng), 0.02 * a(rng),
        0.1 + 0.02 * a(rng), 0.01 * a(rng), 0.01 * a(rng), 0.1 * a(rng), 0.1 * a(rng), 0.1 * a(rng),
        1.0 + 0.05 * a(rng), 10.0 + a(rng), 0.3 * a(rng), 0.3 * a(rng), 0.01 * a(rng), 0.2 + 3.0 * std::abs(a(rng));
    Eigen::Matrix<double, nx, 1> w;
    for (int i = 0; i < nx; ++i) w(i) = a(rng);
    Eigen::Matrix<double, nz, nz> H;
    collocation::point_weighted_hessian<nx, nz>(fun, z, w, H);
    CHECK((H - H.transpose()).cwiseAbs().maxCoeff() < 1e-12 * std::max(1.0, H.cwiseAbs().maxCoeff()));
    auto gradient = [&](const Eigen::VectorXd& zz, Eigen::VectorXd& g) {
      Eigen::Matrix<double, nx, 1> value;
      Eigen::Matrix<double, nx, nz> J;
      collocation::point_jacobian<nx, nz>(fun, Eigen::Matrix<double, nz, 1>(zz), nx, value, J);
      g = J.transpose() * w;
    };
    // The smooth contact bends on a 0.5 mm scale and the Hessian is its second
    // derivative: central differences of the Jacobian carry a relative truncation error
    // around 1e-4 (as in the Jacobian test) amplified by the stiffness; 2e-3 is loose.
    test::check_jacobian(gradient, Eigen::VectorXd(z), Eigen::MatrixXd(H), 2e-3, "thrust OCP model Hessian");
  }
}

TEST_CASE("receding thrust OCP: the model's own derivatives give AD's Jacobian and Gauss-Newton Hessian",
          "[control][ocp][derivatives]") {
  const Config cfg = load_config(default_config_path());
  const int N = 10;
  auto ocp = ThrustOcp::receding(planned_walk(cfg), cfg.ocp, 0.2, N);
  auto& tr = ocp->transcription();
  STATIC_REQUIRE(std::decay_t<decltype(tr)>::kDynamicsJacobian);
  STATIC_REQUIRE(std::decay_t<decltype(tr)>::kResidualJacobian);
  std::mt19937 rng(29);
  std::uniform_real_distribution<double> a(-1, 1);
  for (const double t0 : {0.0, 0.9, 3.4}) {  // a stance, a swing, the gait's end within the horizon
    hrom::ThrustOcpState x0 = ocp_state(initial_state(cfg));
    ocp->set_start_state(t0, x0);
    collocation::Guess guess;
    guess.states = x0.replicate(1, N + 1);
    guess.controls = Eigen::MatrixXd::Zero(4, N + 1);
    guess.controls.row(0).setConstant(0.25 * cfg.model.mass * 9.81);
    guess.final_time = 0.2;
    tr.set_guess(guess);
    Eigen::VectorXd y = tr.start_point();
    for (int i = 0; i + 1 < y.size(); ++i) y(i) += 1e-3 * a(rng);  // off the guess: feet move, the body turns
    const Eigen::VectorXd lambda = Eigen::VectorXd::Random(tr.num_constraints());
    Eigen::VectorXd jac_own(tr.jacobian_nonzeros()), jac_ad(tr.jacobian_nonzeros());
    Eigen::VectorXd grad_own(tr.num_variables()), grad_ad(tr.num_variables());
    Eigen::VectorXd gn_own(tr.hessian_nonzeros()), gn_ad(tr.hessian_nonzeros());
    tr.set_hessian_model(collocation::HessianMode::gauss_newton);
    tr.set_jacobian_mode(collocation::JacobianMode::automatic);
    tr.jacobian_values(y, jac_own);
    tr.objective_gradient(y, grad_own);
    tr.hessian_values(y, 0.7, lambda, gn_own);
    tr.set_jacobian_mode(collocation::JacobianMode::forward_ad);
    tr.jacobian_values(y, jac_ad);
    tr.objective_gradient(y, grad_ad);
    tr.hessian_values(y, 0.7, lambda, gn_ad);
    tr.set_jacobian_mode(collocation::JacobianMode::automatic);
    INFO("t0 = " << t0);
    CHECK((jac_own - jac_ad).cwiseAbs().maxCoeff() <= 1e-12 * jac_ad.cwiseAbs().maxCoeff());
    CHECK((grad_own - grad_ad).cwiseAbs().maxCoeff() <= 1e-12 * std::max(1.0, grad_ad.cwiseAbs().maxCoeff()));
    CHECK((gn_own - gn_ad).cwiseAbs().maxCoeff() <= 1e-12 * std::max(1.0, gn_ad.cwiseAbs().maxCoeff()));
    // And against central differences of the constraints, through the harness.
    solvers::IndexVec rows, cols;
    tr.jacobian_structure(rows, cols);
    Eigen::MatrixXd J = Eigen::MatrixXd::Zero(tr.num_constraints(), tr.num_variables());
    for (Eigen::Index k = 0; k < jac_own.size(); ++k) J(rows(k), cols(k)) += jac_own(k);
    auto c_of = [&](const Eigen::VectorXd& yy, Eigen::VectorXd& c) {
      c.resize(tr.num_constraints());
      tr.constraints(yy, c);
    };
    test::check_jacobian(c_of, y, J, 5e-4, "receding thrust OCP constraint Jacobian");
  }
}

TEST_CASE("receding-horizon thrust OCP solves within the force margins and warm-starts", "[control][ocp]") {
  const Config cfg = load_config(default_config_path());
  const int N = 25;
  auto ocp = ThrustOcp::receding(planned_walk(cfg), cfg.ocp, 0.5, N);
  const hrom::ThrustOcpState x0 = ocp_state(initial_state(cfg));
  ocp->set_start_state(0.0, x0);
  collocation::Guess guess;
  guess.states = x0.replicate(1, N + 1);
  guess.controls = Eigen::MatrixXd::Zero(4, N + 1);
  guess.controls.row(0).setConstant(0.25 * cfg.model.mass * 9.81);
  guess.final_time = 0.5;
  const collocation::Solution sol = ocp->solve(guess);
  INFO("status after " << sol.iterations() << " iterations");
  REQUIRE(sol.success());
  const Eigen::MatrixXd T = ocp->edf_forces(sol.controls);
  CHECK(T.rows() == 4);
  CHECK(T.cols() == N + 1);
  CHECK(T.minCoeff() >= cfg.ocp.force_margin - 1e-6);
  CHECK(T.maxCoeff() <= cfg.model.thrusters.max_force - cfg.ocp.force_margin + 1e-6);
  const collocation::Solution again = ocp->solve(sol.warm_start());
  CHECK(again.success());
  CHECK(again.iterations() <= 3);
}

TEST_CASE("stretch_walk runs the same gait sigma times as fast", "[control][stretch]") {
  const Config cfg = load_config(default_config_path());
  const double t_f = 3.8;
  const double sigma = cfg.sim.duration / t_f;
  const Config stretched = stretch_walk(cfg, t_f);
  const TrotGait a = make_gait(stretched), b = make_gait(cfg);
  for (double t = 0.0; t <= t_f; t += 0.0937) {
    for (int i = 0; i < 4; ++i) {
      const JointReference ra = a.joints(i, t), rb = b.joints(i, sigma * t);
      INFO("t = " << t << ", leg " << i);
      CHECK((ra.q - rb.q).cwiseAbs().maxCoeff() < 1e-9);
      CHECK((ra.q_dot - sigma * rb.q_dot).cwiseAbs().maxCoeff() < 1e-9 * std::max(1.0, rb.q_dot.norm()));
    }
  }
}

namespace {
/// A short walk (three gait cycles, 20 ms intervals) for the free-t_f solves.
Config short_walk(OcpObjective objective, double time_weight) {
  Config cfg = load_config(default_config_path());
  cfg.sim.duration = 2.25;
  cfg.ocp.intervals = 112;
  cfg.ocp.objective = objective;
  cfg.ocp.time_weight = time_weight;
  return cfg;
}
}  // namespace

TEST_CASE("free t_f on the HROM: the optimal cost is stationary in t_f, as re-solves at t_f +- delta show",
          "[control][ocp][free_time]") {
  // At an interior optimum t_f* of J_track(t_f) + w_t t_f, the envelope theorem says
  // dJ_track*/dt_f = -w_t: re-solving with t_f fixed on either side measures it.
  const double w_t = 10.0;
  const Config cfg = short_walk(OcpObjective::time_weighted, w_t);
  const OptimalThrust opt = make_optimal_thrust(cfg);
  const collocation::Solution& plan = opt.plan();
  REQUIRE(plan.status() == "Solve_Succeeded");
  const double t_star = plan.final_time, T = cfg.sim.duration;
  INFO("t_f* = " << t_star << " s");
  REQUIRE(t_star > 1.01 * cfg.ocp.tf_min_ratio * T);
  REQUIRE(t_star < 0.99 * cfg.ocp.tf_max_ratio * T);
  // The EDF bounds may bind at some knots; t_f's do not: the price on time sets it.
  const std::string active = active_constraints(*ThrustOcp::whole_walk(planned_walk(cfg), cfg.ocp), plan);
  INFO("active: " << active);
  CHECK(active.find("t_f_") == std::string::npos);

  auto ocp = ThrustOcp::whole_walk(planned_walk(cfg), cfg.ocp);
  ocp->configure(OcpHessian::exact, 200, 1e-9);
  const double delta = 0.01 * t_star;
  double J[2];
  for (int k = 0; k < 2; ++k) {
    const double t = t_star + (k == 0 ? -delta : delta);
    ocp->set_final_time_range(t, t);
    const collocation::Solution s = ocp->solve_from(plan.nlp.x);
    REQUIRE(s.status() == "Solve_Succeeded");
    J[k] = s.cost;
    CHECK(s.cost >= plan.cost - 1e-6 * std::abs(plan.cost));  // the free optimum is the lower one
  }
  const double dJ_total = (J[1] - J[0]) / (2.0 * delta);  // of J_track + w_t t_f: 0 at t_f*
  const double dJ_track = dJ_total - w_t;
  INFO("dJ/dt_f = " << dJ_total << ", dJ_track/dt_f = " << dJ_track << " (expected -" << w_t << ")");
  CHECK(std::abs(dJ_track + w_t) < 0.05 * w_t);
}

TEST_CASE("free t_f on the HROM: min_time from the tracking plan converges to a faster walk",
          "[control][ocp][free_time]") {
  const Config cfg = short_walk(OcpObjective::min_time, 0.0);
  const OptimalThrust opt = make_optimal_thrust(cfg);
  // Two solves: the tracking plan at t_f = sim.duration, then min_time from it.
  REQUIRE(opt.solves().size() == 2);
  CHECK(opt.solves()[0].success);
  const collocation::Solution& plan = opt.plan();
  INFO("min_time: " << plan.status() << " after " << plan.iterations() << " iterations, t_f " << plan.final_time);
  REQUIRE(plan.status() == "Solve_Succeeded");
  const double T = cfg.sim.duration;
  CHECK(plan.final_time < 0.99 * T);  // faster than the gait's own pace: time is what it prices
  CHECK(plan.final_time >= cfg.ocp.tf_min_ratio * T - 1e-6);
  // Within its bounds: every EDF force in [0, max_force], roll and pitch within 5 deg.
  const Eigen::MatrixXd forces = opt.plan_forces();
  CHECK(forces.minCoeff() >= -1e-6);
  CHECK(forces.maxCoeff() <= cfg.model.thrusters.max_force + 1e-6);
  CHECK(plan.states.row(4).cwiseAbs().maxCoeff() <= cfg.ocp.max_pitch + 1e-6);
  CHECK(plan.states.row(5).cwiseAbs().maxCoeff() <= cfg.ocp.max_roll + 1e-6);
  // The cost is t_f plus a tracking sum that is never negative: so it is at least t_f,
  // and below T it beats every plan at t_f = T, the start it came from included.
  CHECK(plan.cost >= plan.final_time - 1e-9);
  CHECK(plan.cost < T);
}

TEST_CASE("min_time_steps: equal steps of at most ocp.min_time_step down to tf_min_ratio", "[control][ocp]") {
  ThrustOcpOptions o;
  const auto steps = [&](double ratio, double step) {
    o.tf_min_ratio = ratio;
    o.min_time_step = step;
    return min_time_steps(o);
  };
  CHECK(steps(0.9, 0.1) == 1);  // the default: one solve
  CHECK(steps(0.5, 0.1) == 5);  // a whole number of steps does not round up to one more
  CHECK(steps(0.45, 0.1) == 6);
  CHECK(steps(0.5, 0.25) == 2);
  CHECK(steps(0.5, 1.0) == 1);
  CHECK(steps(1.0, 0.1) == 1);  // t_f's range at or above sim.duration: no step down
  CHECK(steps(1.05, 0.1) == 1);
}

TEST_CASE("free t_f on the HROM: min_time in steps lowers t_f past the first step's bound",
          "[control][ocp][free_time]") {
  Config cfg = short_walk(OcpObjective::min_time, 0.0);
  cfg.ocp.tf_min_ratio = 0.8;  // the default ocp.min_time_step 0.1: t_f >= 0.9 T, then t_f >= 0.8 T
  const OptimalThrust opt = make_optimal_thrust(cfg);
  REQUIRE(opt.solves().size() == 3);  // the tracking start and the two steps
  for (const SolveRecord& s : opt.solves()) CHECK(s.success);
  const collocation::Solution& plan = opt.plan();
  const double T = cfg.sim.duration;
  INFO("t_f " << plan.final_time << " s of T = " << T << " s");
  CHECK(plan.final_time < 0.9 * T - 1e-3);
  CHECK(plan.final_time >= 0.8 * T - 1e-6);
  const Eigen::MatrixXd forces = opt.plan_forces();
  CHECK(forces.minCoeff() >= -1e-6);
  CHECK(forces.maxCoeff() <= cfg.model.thrusters.max_force + 1e-6);
}

TEST_CASE("free t_f from the fixed-t_f optimum moves the way the price on time says", "[control][ocp][free_time]") {
  // The tracking cost falls as the walk slows (slower steps disturb the body less): with
  // no price on time t_f grows; with a price far above that slope it shrinks.
  const double T = 2.25;
  for (double w_t : {0.0, 200.0}) {
    const Config cfg = short_walk(OcpObjective::time_weighted, w_t);
    auto ocp = ThrustOcp::whole_walk(planned_walk(cfg), cfg.ocp);
    ocp->set_final_time_range(T, T);
    ocp->configure(OcpHessian::exact, 200, 1e-8);
    const Config tracking = short_walk(OcpObjective::tracking, 0.0);
    const OptimalThrust fixed_start = make_optimal_thrust(tracking);
    const collocation::Solution fixed = ocp->solve_from(fixed_start.plan().nlp.x);
    REQUIRE(fixed.success());
    ocp->set_final_time_range(cfg.ocp.tf_min_ratio * T, cfg.ocp.tf_max_ratio * T);
    const collocation::Solution free = ocp->solve_from(fixed.nlp.x);
    INFO("w_t = " << w_t << ": t_f " << T << " -> " << free.final_time << " s, " << free.status());
    REQUIRE(free.success());
    if (w_t == 0.0) CHECK(free.final_time > 1.01 * T);
    if (w_t > 0.0) CHECK(free.final_time < 0.99 * T);
    CHECK(free.cost <= fixed.cost + 1e-9);
  }
}

TEST_CASE("the receding horizon solves the tracking problem whatever the offline plan's objective",
          "[control][ocp]") {
  ThrustOcpOptions ocp;
  ocp.objective = OcpObjective::min_time;
  MpcOptions mpc;
  mpc.Q_attitude = 7.0 * Mat3<double>::Identity();
  const ThrustOcpOptions r = receding_problem_options(ocp, mpc);
  CHECK(r.objective == OcpObjective::tracking);
  CHECK(r.Q_attitude == mpc.Q_attitude);
}

TEST_CASE("set_dead_fan_from: the fan bounded to zero from the first knot at or after its time, placed anew per call",
          "[control][ocp][fault]") {
  const Config cfg = load_config(default_config_path());
  auto ocp = ThrustOcp::whole_walk(planned_walk(cfg), cfg.ocp);  // 175 intervals over 3.5 s
  const collocation::Bounds four = ocp->problem().path_bounds;
  CHECK(ocp->problem().knot_path_bounds.empty());
  auto check_placed = [&](int fan, int first) {
    const ThrustProblem& p = ocp->problem();
    REQUIRE(p.knot_path_bounds.size() == 176);
    for (int j = 0; j <= 175; ++j)
      for (int i = 0; i < 4; ++i) {
        const collocation::Bounds& b = p.path_bounds_at(j);
        const bool dead = i == fan && j >= first;
        CHECK(b.lower(i) == (dead ? 0.0 : four.lower(i)));
        CHECK(b.upper(i) == (dead ? 0.0 : four.upper(i)));
      }
    CHECK(p.path_bounds.lower == four.lower);  // the four-fan bounds stay the base
  };
  // Knot j is at 3.5 j / 175 = 0.02 j s: 1.0 s is knot 50 exactly, 1.001 s the next one.
  CHECK(ocp->set_dead_fan_from(0, 1.0, 3.5) == 50);
  check_placed(0, 50);
  CHECK(ocp->set_dead_fan_from(3, 1.001, 3.5) == 51);
  check_placed(3, 51);
  // With t_f stretched, the same wall time falls on an earlier knot: 1.0 / (3.85 / 175) = 45.45.
  CHECK(ocp->set_dead_fan_from(3, 1.0, 3.85) == 46);
  check_placed(3, 46);
  CHECK(ocp->set_dead_fan_from(3, 0.0, 3.5) == 0);
  check_placed(3, 0);
  CHECK(ocp->set_dead_fan_from(3, 4.0, 3.5) == 176);  // after the plan's end: nothing bounded
  check_placed(3, 176);
  CHECK_THROWS_AS(ocp->set_dead_fan_from(4, 1.0, 3.5), std::invalid_argument);
  // A force range set afterwards keeps the dead knots.
  ocp->set_dead_fan_from(1, 2.0, 3.5);
  ocp->set_edf_force_range(0.0, 3.9);
  CHECK(ocp->problem().path_bounds_at(99).upper(1) == 3.9);
  CHECK(ocp->problem().path_bounds_at(100).upper(1) == 0.0);
  CHECK(ocp->problem().path_bounds_at(100).upper(0) == 3.9);
}

TEST_CASE("free t_f on the HROM: a known dead fan is bounded from the knot at or after its time at the plan's t_f",
          "[control][ocp][free_time][fault]") {
  Config cfg = short_walk(OcpObjective::time_weighted, 10.0);
  cfg.disturbance.fault.mode = FanFaultMode::off;  // HL from 1.0 s, known
  cfg.disturbance.fault.fan = 3;
  cfg.disturbance.fault.start = 1.0;
  cfg.disturbance.fault.known = true;
  const OptimalThrust opt = make_optimal_thrust(cfg);
  const collocation::Solution& plan = opt.plan();
  REQUIRE(plan.status() == "Solve_Succeeded");
  const int first = opt.outage_knot();
  INFO("t_f = " << plan.final_time << " s, first dead knot " << first << " of " << plan.times.size());
  REQUIRE(first > 0);
  REQUIRE(first < plan.times.size());
  // The knot times are the plan's own (its t_f): the first bounded knot is the first at 1.0 s or later.
  CHECK(plan.times(first) >= 1.0 - 1e-9);
  CHECK(plan.times(first - 1) < 1.0);
  CHECK(plan.final_time != Approx(cfg.sim.duration).epsilon(1e-3));  // t_f moved: a real test of the placement
  const Eigen::MatrixXd T = opt.plan_forces();
  for (Eigen::Index j = 0; j < T.cols(); ++j) {
    if (j >= first) CHECK(std::abs(T(3, j)) <= 1e-6);
    else CHECK(T(3, j) >= cfg.ocp.force_margin - 1e-6);
  }
  CHECK(opt.solves().size() <= static_cast<std::size_t>(OptimalThrust::kOutagePlacements));
}
