#include "hrom/gait/trot_gait.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <sstream>
#include <stdexcept>
#include <string>

#include "hrom/core/option_error.hpp"

namespace hrom {
namespace {

/// Which way is "outward" for a leg: -1 for the right legs (y < 0), +1 for the left.
double side(int leg) { return (leg == FR || leg == HR) ? -1.0 : 1.0; }

/// Control points in body axes of a curve given in ground-fixed coordinates g_k,
/// for a body whose x advances at v: subtract the body's (linear) motion over
/// [t0, t0 + T], which a degree-6 Bezier represents exactly (equally spaced points).
Bezier7 to_body_axes(const std::array<Vec3<double>, 7>& g, double v, double t0, double T) {
  Bezier7 b;
  for (int k = 0; k < 7; ++k) b.control[k] = g[k] - Vec3<double>(v * (t0 + T * k / 6.0), 0.0, 0.0);
  return b;
}

}  // namespace

TrotGait::TrotGait(const GaitOptions& o, const Model& model, const std::array<Vec3<double>, 4>& feet0_B,
                   double horizon)
    : options_(o), limits_(model.leg_limits), reach_test_(model.leg_limits) {
  if (!(o.swing_time > 0.0)) throw std::invalid_argument("gait.swing_time must be > 0");
  if (!(o.pause_time >= 0.0)) throw std::invalid_argument("gait.pause_time must be >= 0");
  if (!(o.velocity >= 0.0)) throw std::invalid_argument("gait.velocity must be >= 0");
  for (int i = 0; i < 4; ++i) hip_B_[i] = model.hip_B[i];
  const double v = o.velocity, T_sw = o.swing_time, T_p = o.pause_time;
  const double T_c = cycle_time(), T_st = T_sw + 2.0 * T_p;

  for (int leg = 0; leg < 4; ++leg) {
    std::vector<GaitSegment>& segs = segments_[leg];
    // Ground-fixed coordinates: the initial body frame; the body reference is at (v t, 0, 0).
    Vec3<double> g = feet0_B[leg];  // where the foot stands now
    const double z_stance = feet0_B[leg](2);
    double t = 0.0;
    const double first_lift = in_first_pair(leg) ? 0.0 : T_sw + T_p;
    if (first_lift > 0.0) {
      GaitSegment s;
      s.t_begin = 0.0;
      s.t_end = first_lift;
      s.stance = true;
      std::array<Vec3<double>, 7> pts;
      pts.fill(g);
      s.curve = to_body_axes(pts, v, s.t_begin, s.t_end - s.t_begin);
      segs.push_back(s);
      t = first_lift;
    }
    // Two cycles past the horizon: the last cycle then lies after every first touch-down,
    // where the gait repeats itself, and foot() continues it periodically from there.
    while (t < horizon + 2.0 * T_c) {
      // Swing: from g to the touch-down point that centres the next stance under the hip.
      const double t_td = t + T_sw;
      const Vec3<double> g_td(v * t_td + hip_B_[leg](0) + 0.5 * v * T_st,
                              side(leg) * 0.5 * o.stance_width, z_stance);
      std::array<Vec3<double>, 7> pts;
      for (int k = 0; k < 7; ++k) {
        const double a = o.swing_forward[k];
        pts[k] = g + a * (g_td - g);
        pts[k](1) += side(leg) * o.lateral_clearance * o.swing_lateral[k];
        pts[k](2) += o.step_height * o.swing_vertical[k];
      }
      GaitSegment sw;
      sw.t_begin = t;
      sw.t_end = t_td;
      sw.stance = false;
      sw.curve = to_body_axes(pts, v, t, T_sw);
      segs.push_back(sw);
      // Stance until the next lift-off, one cycle after this one.
      g = g_td;
      GaitSegment st;
      st.t_begin = t_td;
      st.t_end = t + T_c;
      st.stance = true;
      pts.fill(g);
      st.curve = to_body_axes(pts, v, st.t_begin, T_st);
      segs.push_back(st);
      t += T_c;
    }
  }
  periodic_end_ = segments_[0].back().t_end;
  for (int leg = 1; leg < 4; ++leg) periodic_end_ = std::min(periodic_end_, segments_[leg].back().t_end);
}

double TrotGait::first_touchdown(int leg) const {
  for (const GaitSegment& s : segments_[leg])
    if (!s.stance) return s.t_end;
  return 0.0;
}

double TrotGait::periodic_time(double t) const {
  if (t < periodic_end_) return t;
  const double T_c = cycle_time();
  return t - T_c * (std::floor((t - periodic_end_) / T_c) + 1.0);
}

FootReference TrotGait::foot(int leg, double t) const {
  const GaitSegment& seg = segment_at(leg, t);
  FootReference r;
  const double T = seg.t_end - seg.t_begin;
  const double s = std::clamp((t - seg.t_begin) / T, 0.0, 1.0);
  const CurvePoint c = seg.curve.evaluate(s);
  r.p_B = c.p;
  r.v_B = c.dp / T;
  r.a_B = c.ddp / (T * T);
  r.stance = seg.stance;
  return r;
}

const GaitSegment& TrotGait::segment_at(int leg, double& t) const {
  const std::vector<GaitSegment>& segs = segments_[leg];
  t = periodic_time(t);
  // Segments are contiguous and sorted: find the one holding t.
  auto it = std::upper_bound(segs.begin(), segs.end(), t,
                             [](double tt, const GaitSegment& s) { return tt < s.t_end; });
  if (it == segs.end()) it = std::prev(segs.end());  // t rounded onto the end
  return *it;
}

Vec3<double> TrotGait::foot_position_H(int leg, double t) const {
  // The foot's position only: its derivatives are not needed for the reach.
  const GaitSegment& seg = segment_at(leg, t);
  const double s = std::clamp((t - seg.t_begin) / (seg.t_end - seg.t_begin), 0.0, 1.0);
  return seg.curve.position(s) - hip_B_[leg];
}

IkResult TrotGait::reach(int leg, double t) const {
  return leg_inverse_kinematics(foot_position_H(leg, t), limits_);
}

bool TrotGait::reachable(int leg, double t) const {
  const Vec3<double> p_H = foot_position_H(leg, t);
  return reach_test_.surely_ok(p_H) || leg_inverse_kinematics(p_H, limits_).reachable();
}

JointReference TrotGait::joints(int leg, double t) const {
  const FootReference f = foot(leg, t);
  JointReference j;
  const Vec3<double> p_H = f.p_B - hip_B_[leg];
  const IkResult ik = leg_inverse_kinematics(p_H, limits_);
  j.q = ik.q;
  j.status = ik.status;
  leg_joint_rates(p_H, f.v_B, f.a_B, j.q_dot, j.q_ddot);
  return j;
}

TrotGait make_gait(const Model& model, const GaitOptions& options, const State& x0, double duration) {
  std::array<Vec3<double>, 4> feet0_B;
  for (int i = 0; i < 4; ++i) feet0_B[i] = model.hip_B[i] + leg_forward_kinematics(Vec3<double>(leg(x0, i)));
  TrotGait gait(options, model, feet0_B, duration);
  const long n = std::lround(duration / 1e-3);
  for (long k = 0; k <= n; ++k) {
    const double t = k * 1e-3;
    for (int i = 0; i < 4; ++i) {
      if (gait.reachable(i, t)) continue;
      const IkResult r = gait.reach(i, t);
      // Which key is at fault is not knowable (a long stride, a high swing and tight
      // leg limits all end here), so the message gives the values that shape the steps.
      std::ostringstream os;
      os << "key 'gait': the legs cannot follow this gait: leg " << kLegNames[i] << " at t = " << t << " s, in its "
         << (gait.segment(i, t).stance ? "stance" : "swing") << ", needs (phi, gamma, l) = (" << r.q(0) << ", "
         << r.q(1) << ", " << r.q(2) << "): " << to_string(r.status) << " (legs.* limits); its steps: strides of "
         << options.velocity * gait.cycle_time() << " m (gait.velocity = " << options.velocity
         << " m/s over a cycle of 2 (gait.swing_time = " << options.swing_time
         << " s + gait.pause_time = " << options.pause_time << " s)), gait.step_height = " << options.step_height
         << " m, gait.lateral_clearance = " << options.lateral_clearance << " m";
      throw OptionError("gait", os.str());
    }
  }
  return gait;
}

GaitOptions stretch_gait(const GaitOptions& options, double sigma) {
  if (!(sigma > 0.0)) throw std::invalid_argument("stretch_gait: sigma must be > 0, got " + std::to_string(sigma));
  GaitOptions g = options;
  g.swing_time /= sigma;
  g.pause_time /= sigma;
  g.velocity *= sigma;
  return g;
}

}  // namespace hrom
