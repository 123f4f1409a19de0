/// The whole-body plan: its model's and its feet's Hessians (by terms, in their own
/// directions) against differences of the AD Jacobian, and the transcription's
/// Jacobian, gradient and Lagrangian Hessian against central differences, through the
/// shared harness.
#include <catch2/catch.hpp>
#include <random>

#include "collocation/dense_matrices.hpp"
#include "hrom/collocation/point_derivatives.hpp"
#include "hrom/control/whole_body_ocp.hpp"
#include "hrom/io/config.hpp"
#include "hrom/sim/walk.hpp"
#include "support/derivative_check.hpp"

using namespace hrom;

namespace {
constexpr int kNx = whole_body::kNx, kNu = whole_body::kNu, kNz = whole_body::kNz;

/// A point near the default stance: the initial state with every entry moved a little,
/// the feet a few tenths of a millimetre from the top face where the contact bends.
Eigen::Matrix<double, kNz, 1> random_point(const State& x0, std::mt19937& rng) {
  std::uniform_real_distribution<double> a(-1, 1);
  Eigen::Matrix<double, kNz, 1> z;
  z.head<kNx>() = x0;
  for (int k = 0; k < 6; ++k) z(k) += 0.002 * a(rng);
  z(2) -= 0.0015;  // the feet about 1.5 mm deep
  for (int k = 6; k < 18; ++k) z(k) += 0.01 * a(rng);
  for (int k = 18; k < kNx; ++k) z(k) = 0.05 * a(rng);
  for (int k = 0; k < 12; ++k) z(kNx + k) = 5.0 * a(rng);
  for (int k = 12; k < kNu; ++k) z(kNx + k) = 2.0 + a(rng);
  z(kNz - 1) = 0.3;
  return z;
}
}  // namespace

TEST_CASE("whole-body model: the Hessian by terms equals differences of the AD Jacobian",
          "[control][whole_body][derivatives]") {
  const Config cfg = load_config(default_config_path());
  WholeBodyOcpModel f;
  f.model = cfg.model;
  const auto fun = [&f](const auto& z, auto& out) {
    using S = typename std::decay_t<decltype(z)>::Scalar;
    const Eigen::Matrix<S, kNx, 1> x = z.template head<kNx>();
    const Eigen::Matrix<S, kNu, 1> u = z.template segment<kNu>(kNx);
    Eigen::Matrix<S, kNx, 1> xd;
    f(x, u, S(z(kNz - 1)), xd);
    out = xd;
  };
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> a(-1, 1);
  const State x0 = initial_state(cfg);
  for (int trial = 0; trial < 3; ++trial) {
    const Eigen::Matrix<double, kNz, 1> z = random_point(x0, rng);
    Eigen::Matrix<double, kNx, 1> mu;
    for (int i = 0; i < kNx; ++i) mu(i) = a(rng);
    Eigen::Matrix<double, kNz, kNz> H;
    f.hessian(z.head<kNx>(), z.segment<kNu>(kNx), z(kNz - 1), mu, H);
    CHECK((H - H.transpose()).cwiseAbs().maxCoeff() < 1e-12 * std::max(1.0, H.cwiseAbs().maxCoeff()));
    CHECK(H.cwiseAbs().maxCoeff() > 1.0);  // the contact's curvature is there to be checked
    const auto gradient = [&](const Eigen::VectorXd& zz, Eigen::VectorXd& g) {
      Eigen::Matrix<double, kNx, 1> value;
      Eigen::Matrix<double, kNx, kNz> J;
      collocation::point_jacobian<kNx, kNz>(fun, Eigen::Matrix<double, kNz, 1>(zz), kNx, value, J);
      g = J.transpose() * mu;
    };
    // As for the thrust model: central differences of the Jacobian across the contact's
    // 0.5 mm bend carry a truncation error of about 1e-4 relative.
    test::check_jacobian(gradient, Eigen::VectorXd(z), Eigen::MatrixXd(H), 2e-3, "whole-body model Hessian");
  }
}

TEST_CASE("whole-body feet: the path rows' Hessian by legs equals differences of their Jacobian",
          "[control][whole_body][derivatives]") {
  const Config cfg = load_config(default_config_path());
  WholeBodyFeet g;
  g.model.model = cfg.model;
  const auto fun = [&g](const auto& z, auto& out) {
    using S = typename std::decay_t<decltype(z)>::Scalar;
    const Eigen::Matrix<S, kNx, 1> x = z.template head<kNx>();
    const Eigen::Matrix<S, kNu, 1> u = z.template segment<kNu>(kNx);
    Eigen::Matrix<S, Eigen::Dynamic, 1> rows(whole_body::kPathRows);
    g(x, u, rows);
    out = rows;
  };
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> a(-1, 1);
  const State x0 = initial_state(cfg);
  for (int trial = 0; trial < 3; ++trial) {
    const Eigen::Matrix<double, kNz, 1> z = random_point(x0, rng);
    Eigen::VectorXd w(whole_body::kPathRows);
    for (int i = 0; i < w.size(); ++i) w(i) = a(rng);
    Eigen::Matrix<double, kNz, kNz> H;
    g.hessian(z.head<kNx>(), z.segment<kNu>(kNx), w, H);
    CHECK(H.cwiseAbs().maxCoeff() > 0.1);
    const auto gradient = [&](const Eigen::VectorXd& zz, Eigen::VectorXd& grad) {
      Eigen::Matrix<double, whole_body::kPathRows, 1> value;
      Eigen::Matrix<double, whole_body::kPathRows, kNz> J;
      collocation::point_jacobian<whole_body::kPathRows, kNz>(fun, Eigen::Matrix<double, kNz, 1>(zz),
                                                             whole_body::kPathRows, value, J);
      grad = J.transpose() * w;
    };
    test::check_jacobian(gradient, Eigen::VectorXd(z), Eigen::MatrixXd(H), 1e-6, "whole-body feet Hessian");
  }
}

namespace {
/// The whole-body transcription's Jacobian, gradient and Lagrangian Hessian at y against
/// central differences (the Hessian's with step fd_step, 0 for the harness's).
/// skip_tf: leave t_f's row and column out of the comparison.
void check_transcription(WholeBodyTranscription& tr, const Eigen::VectorXd& y, double fd_step, bool skip_tf = false) {
  const Eigen::VectorXd lambda = Eigen::VectorXd::Random(tr.num_constraints());
  const double sigma = 0.7;
  tr.set_hessian_model(collocation::HessianMode::exact);
  const Eigen::MatrixXd J = collocation::test::dense_jacobian(tr, y);
  const auto c_of = [&](const Eigen::VectorXd& yy, Eigen::VectorXd& c) {
    c.resize(tr.num_constraints());
    tr.constraints(yy, c);
  };
  test::check_jacobian(c_of, y, J, 5e-4, "whole-body constraint Jacobian");
  Eigen::VectorXd grad(tr.num_variables());
  tr.objective_gradient(y, grad);
  const auto f_of = [&](const Eigen::VectorXd& yy, Eigen::VectorXd& f) {
    f.resize(1);
    f(0) = tr.objective(yy);
  };
  if (skip_tf) {
    Eigen::MatrixXd gfd = central_jacobian(f_of, y, 1);
    gfd(0, y.size() - 1) = grad(y.size() - 1);
    const test::DerivativeReport rg = test::compare_jacobians(Eigen::MatrixXd(grad.transpose()), gfd);
    INFO("objective gradient without t_f: worst entry " << rg.col << " relative error " << rg.max_rel_error);
    CHECK(rg.max_rel_error < 1e-6);
  } else {
    test::check_jacobian(f_of, y, Eigen::MatrixXd(grad.transpose()), 1e-6, "whole-body objective gradient");
  }
  Eigen::MatrixXd H = collocation::test::dense_hessian(tr, y, sigma, lambda);
  const auto lagrangian_gradient = [&](const Eigen::VectorXd& yy, Eigen::VectorXd& g) {
    Eigen::VectorXd gf(tr.num_variables());
    tr.objective_gradient(yy, gf);
    g = sigma * gf + collocation::test::dense_jacobian(tr, yy).transpose() * lambda;
  };
  // Central differences with step `fd_step` (0: the harness's, eps^(1/3) max(1, |y|)).
  Eigen::MatrixXd H_fd;
  if (fd_step == 0.0) {
    H_fd = central_jacobian(lagrangian_gradient, y, tr.num_variables());
  } else {
    H_fd.resize(H.rows(), H.cols());
    for (Eigen::Index c = 0; c < y.size(); ++c) {
      Eigen::VectorXd yp = y, ym = y, gp, gm;
      yp(c) += fd_step;
      ym(c) -= fd_step;
      lagrangian_gradient(yp, gp);
      lagrangian_gradient(ym, gm);
      H_fd.col(c) = (gp - gm) / (2.0 * fd_step);
    }
  }
  if (skip_tf) {
    H.row(y.size() - 1).setZero();
    H.col(y.size() - 1).setZero();
    H_fd.row(y.size() - 1).setZero();
    H_fd.col(y.size() - 1).setZero();
  }
  const test::DerivativeReport r = test::compare_jacobians(H, H_fd);
  INFO("Lagrangian Hessian: worst entry (" << r.row << ", " << r.col << ") error " << r.max_abs_error
                                           << " (relative " << r.max_rel_error << "), largest entry "
                                           << H.cwiseAbs().maxCoeff());
  CHECK(r.max_rel_error < 2e-3);
}
}  // namespace

TEST_CASE("whole-body transcription: Jacobian, gradient and Hessian against central differences",
          "[control][whole_body][derivatives]") {
  Config cfg = load_config(default_config_path());
  cfg.ocp.intervals = 3;
  cfg.sim.duration = 0.06;  // knots 20 ms apart, as in the default plan
  cfg.ocp.objective = OcpObjective::time_weighted;
  WholeBodyOcp ocp(planned_walk(cfg), cfg.ocp);
  ocp.set_final_time_range(0.05, 0.07);  // free t_f: every defect has a t_f column
  WholeBodyTranscription& tr = ocp.transcription();
  STATIC_REQUIRE(WholeBodyTranscription::kDynamicsHessian);
  STATIC_REQUIRE(WholeBodyTranscription::kPathHessian);
  STATIC_REQUIRE(WholeBodyTranscription::kRunningCostHessian);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> a(-1, 1);
  const State x0 = initial_state(cfg);
  collocation::Guess guess;
  guess.states = x0.replicate(1, 4);
  guess.controls = Eigen::MatrixXd::Zero(kNu, 4);
  guess.controls.bottomRows(4).setConstant(2.0);
  guess.final_time = 0.06;
  tr.set_guess(guess);
  Eigen::VectorXd y0 = tr.start_point();
  for (int i = 0; i + 1 < y0.size(); ++i) y0(i) += 1e-3 * a(rng);
  SECTION("feet 5 mm above the beam: the body, the legs' kinematics, the cost, to 2e-3 of each entry") {
    Eigen::VectorXd y = y0;
    for (int j = 0; j <= 3; ++j) y(tr.layout().state_index(j) + 2) += 0.005;
    check_transcription(tr, y, 0.0);
  }
  SECTION("feet 1.5 mm deep: the contact's terms, to 2e-3 of each entry") {
    // Across the contact's 0.5 mm bend the third derivatives are of order k / w_z^2, and
    // central differences of the Lagrangian's gradient at the harness's step (6e-6) err
    // by about 1e-4 of the Hessian's largest entries; the error falls as step^2 (ten
    // times per factor 3.2 of the step, measured), so the step here is 1e-7.
    Eigen::VectorXd y = y0;
    for (int j = 0; j <= 3; ++j) y(tr.layout().state_index(j) + 2) -= 0.0015;
    check_transcription(tr, y, 1e-7);
  }
  SECTION("the hold on the script, feet 1.5 mm deep, without t_f's row and column") {
    // The joint table is a cubic per 1 ms cell, C1 across cells, so the hold's second
    // derivative in time jumps at every cell boundary, where differences in t_f average
    // it; the hold runs with t_f fixed only (solve_whole_body_plan).
    ocp.set_hold(1e3, 10.0);
    Eigen::VectorXd y = y0;
    for (int j = 0; j <= 3; ++j) y(tr.layout().state_index(j) + 2) -= 0.0015;
    check_transcription(tr, y, 1e-7, true);
  }
}


TEST_CASE("whole-body schedule: a stance foot within its bounds on a beam is pushed by the top face",
          "[control][whole_body]") {
  // The simulated ground pushes a foot by the nearest face (core/terrain.hpp): a foot
  // sunk deeper than its distance to the edge is pushed off sideways. The plan's bounds
  // must keep every stance foot where the top face is the nearer one.
  for (const double width : {0.01, 0.03, 0.10}) {
    Config cfg = load_config(default_config_path());
    cfg.sim.duration = 1.2;
    cfg.ocp.intervals = 60;
    cfg.model.terrain.width = width;
    const WholeBodyOcp ocp(planned_walk(cfg), cfg.ocp);
    const Terrain& terrain = cfg.model.terrain;
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> a(0, 1);
    long inside = 0, outside = 0;
    for (int j = 0; j <= cfg.ocp.intervals; ++j) {
      const collocation::Bounds& b = ocp.problem().path_bounds_at(j);
      for (int i = 0; i < 4; ++i) {
        if (!ocp.stance(i, j)) continue;
        const int r = whole_body::kFootRows * i;
        for (int s = 0; s < 50; ++s) {
          // y over the beam's whole width, h from max_sink deep to just below the face.
          const double y = (a(rng) - 0.5) * width;
          const double h = b.lower(r + 1) * a(rng) - 1e-6;
          const bool within = y >= b.lower(r) && y <= b.upper(r) && y - h <= b.upper(r + 4) && -y - h <= b.upper(r + 5);
          const ContactFace face = terrain.contact_face(0.1, y, terrain.height + h);
          if (within) {
            ++inside;
            CHECK(face == ContactFace::top);
          } else if (std::abs(y) - h > 0.5 * width) {
            ++outside;
            CHECK(face == ContactFace::side);
          }
        }
      }
    }
    INFO("beam " << width << " m: " << inside << " samples within the bounds, " << outside << " beyond the edge");
    CHECK(inside > 100);
    CHECK(outside > 100);
  }
}
