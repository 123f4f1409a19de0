#include <catch2/catch.hpp>

#include "hrom/gait/trot_gait.hpp"
#include "hrom/io/config.hpp"
#include "hrom/sim/walk.hpp"

using namespace hrom;

namespace {

std::array<Vec3<double>, 4> neutral_feet(const Config& cfg) {
  std::array<Vec3<double>, 4> f;
  for (int i = 0; i < 4; ++i) f[i] = cfg.model.hip_B[i] + leg_forward_kinematics(cfg.init.legs[i]);
  return f;
}

}  // namespace

TEST_CASE("trot: diagonal pairs in phase, pairs out of phase, pauses with all feet down", "[gait]") {
  const Config cfg;
  const TrotGait g(cfg.gait, cfg.model, neutral_feet(cfg), 3.5);
  const double T_sw = cfg.gait.swing_time, T_p = cfg.gait.pause_time;
  for (double t = 0.0; t < 3.5; t += 1e-3) {
    const bool fr = g.foot(FR, t).stance, hl = g.foot(HL, t).stance;
    const bool fl = g.foot(FL, t).stance, hr = g.foot(HR, t).stance;
    CHECK(fr == hl);
    CHECK(fl == hr);
    CHECK((fr || fl));  // never both pairs in the air
  }
  // Pair A swings first, pair B after the pause.
  CHECK_FALSE(g.foot(FR, 0.5 * T_sw).stance);
  CHECK(g.foot(FL, 0.5 * T_sw).stance);
  CHECK(g.foot(FR, T_sw + 0.5 * T_p).stance);
  CHECK(g.foot(FL, T_sw + 0.5 * T_p).stance);
  CHECK_FALSE(g.foot(FL, T_sw + T_p + 0.5 * T_sw).stance);
}

TEST_CASE("trot: stance feet stay fixed on the ground while the body moves at the velocity", "[gait]") {
  const Config cfg;
  const TrotGait g(cfg.gait, cfg.model, neutral_feet(cfg), 3.5);
  const double v = cfg.gait.velocity;
  for (int leg = 0; leg < 4; ++leg)
    for (double t = 0.0; t < 3.5; t += 7e-3) {
      const FootReference f = g.foot(leg, t);
      if (!f.stance) continue;
      // In body axes a ground-fixed foot moves back at -v.
      CHECK(f.v_B(0) == Approx(-v).margin(1e-9));
      CHECK(std::abs(f.v_B(1)) < 1e-12);
      CHECK(std::abs(f.v_B(2)) < 1e-12);
      CHECK(f.p_B(2) == Approx(-cfg.init.legs[leg](2)).margin(1e-12));
    }
}

TEST_CASE("trot: the first swing carries each foot from hip width onto the centre line, later swings go outward",
          "[gait]") {
  const Config cfg;
  const TrotGait g(cfg.gait, cfg.model, neutral_feet(cfg), 3.5);
  for (int leg = 0; leg < 4; ++leg) {
    const double side = (leg == FR || leg == HR) ? -1.0 : 1.0;
    CHECK(g.foot(leg, 0.0).p_B(1) == Approx(side * 0.045).margin(1e-12));
    const double t1 = g.first_touchdown(leg);
    CHECK(std::abs(g.foot(leg, t1 + 1e-6).p_B(1)) < 1e-6);  // on the centre line
    // The second swing: starts and ends on the line, goes out to about the clearance.
    const double t2 = t1 + g.cycle_time() - cfg.gait.swing_time;
    double y_out = 0.0, z_max = -1.0;
    for (double t = t2; t <= t2 + cfg.gait.swing_time; t += 1e-3) {
      const FootReference f = g.foot(leg, t);
      y_out = std::max(y_out, side * f.p_B(1));
      z_max = std::max(z_max, f.p_B(2));
    }
    CHECK(y_out == Approx(cfg.gait.lateral_clearance).epsilon(0.05));
    CHECK(z_max + cfg.init.legs[leg](2) == Approx(cfg.gait.step_height).epsilon(0.02));
  }
}

TEST_CASE("trot: stances are centred under the hip and the step matches the velocity", "[gait]") {
  const Config cfg;
  const TrotGait g(cfg.gait, cfg.model, neutral_feet(cfg), 3.5);
  const auto& segs = g.segments(FL);
  int checked = 0;
  for (const GaitSegment& s : segs) {
    if (!s.stance || s.t_begin == 0.0 || s.t_end > 3.5) continue;
    const double x0 = s.curve.evaluate(0.0).p(0), x1 = s.curve.evaluate(1.0).p(0);
    CHECK(0.5 * (x0 + x1) == Approx(cfg.model.hip_B[FL](0)).margin(1e-12));
    CHECK(x0 - x1 == Approx(cfg.gait.velocity * (s.t_end - s.t_begin)).margin(1e-12));
    ++checked;
  }
  CHECK(checked >= 3);
}

TEST_CASE("joint references: FK of q is the foot, q_dot and q_ddot are its time derivatives",
          "[gait][kinematics][derivatives]") {
  const Config cfg;
  const TrotGait g(cfg.gait, cfg.model, neutral_feet(cfg), 3.5);
  const double h = 1e-6;
  for (int leg = 0; leg < 4; ++leg)
    for (double t : {0.05, 0.2, 0.41, 0.9, 1.33, 2.71}) {
      const JointReference j = g.joints(leg, t);
      REQUIRE(j.status == IkStatus::ok);
      CHECK((cfg.model.hip_B[leg] + leg_forward_kinematics(j.q) - g.foot(leg, t).p_B).norm() < 1e-12);
      const Vec3<double> qd_fd = (g.joints(leg, t + h).q - g.joints(leg, t - h).q) / (2 * h);
      const Vec3<double> qdd_fd = (g.joints(leg, t + h).q_dot - g.joints(leg, t - h).q_dot) / (2 * h);
      CHECK((j.q_dot - qd_fd).norm() < 1e-6);
      CHECK((j.q_ddot - qdd_fd).norm() < 1e-4 * std::max(1.0, j.q_ddot.norm()));
    }
}

TEST_CASE("a gait the legs cannot reach is a config error naming the leg", "[gait][errors]") {
  Config cfg;
  cfg.gait.step_height = 0.35;  // lifts the foot to 0.12 m under the hip: shorter than length_min
  try {
    (void)make_gait(cfg);
    FAIL("no error");
  } catch (const ConfigError& e) {
    CHECK(e.key() == "gait");
    CHECK(std::string(e.what()).find("leg") != std::string::npos);
    CHECK(std::string(e.what()).find("length_min") != std::string::npos);
  }
}

TEST_CASE("the gait layer's make_gait takes its module's options and throws OptionError", "[gait][errors]") {
  Config cfg;
  const State x0 = initial_state(cfg);
  // The same gait as the config-level call, from the parts alone.
  const TrotGait a = make_gait(cfg.model, cfg.gait, x0, cfg.sim.duration), b = make_gait(cfg);
  for (int i = 0; i < 4; ++i)
    for (double t : {0.0, 0.4, 1.7, 3.5}) CHECK((a.foot(i, t).p_B - b.foot(i, t).p_B).norm() == 0.0);
  GaitOptions high = cfg.gait;
  high.step_height = 0.35;
  try {
    (void)make_gait(cfg.model, high, x0, cfg.sim.duration);
    FAIL("no error");
  } catch (const OptionError& e) {
    CHECK(e.key() == "gait");
  }
}

TEST_CASE("stretch_gait scales the times down and the speed up by sigma", "[gait]") {
  const GaitOptions g;
  const GaitOptions s = stretch_gait(g, 1.25);
  CHECK(s.swing_time == Approx(g.swing_time / 1.25).epsilon(1e-15));
  CHECK(s.pause_time == Approx(g.pause_time / 1.25).epsilon(1e-15));
  CHECK(s.velocity == Approx(g.velocity * 1.25).epsilon(1e-15));
  CHECK(s.step_height == g.step_height);
  CHECK_THROWS_WITH(stretch_gait(g, 0.0), Catch::Contains("sigma must be > 0"));
}
