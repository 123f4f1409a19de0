// The plan CSV's rows: the scripted plan's 25 columns, and a whole-body plan's joints
// after them, each value from its own place in the solution.
#include <catch2/catch.hpp>

#include <stdexcept>

#include "hrom/io/walk_output.hpp"

using namespace hrom;

namespace {
/// A solution of `nx` states and `nu` controls on 3 knots whose every entry names its
/// place: states 1000 r + j, controls 2000 + 100 r + j.
collocation::Solution numbered(int nx, int nu) {
  collocation::Solution s;
  s.times = Eigen::Vector3d(0.0, 0.5, 1.0);
  s.final_time = 1.0;
  s.states.resize(nx, 3);
  s.controls.resize(nu, 3);
  for (int j = 0; j < 3; ++j) {
    for (int r = 0; r < nx; ++r) s.states(r, j) = 1000.0 * r + j;
    for (int r = 0; r < nu; ++r) s.controls(r, j) = 2000.0 + 100.0 * r + j;
  }
  return s;
}
}  // namespace

TEST_CASE("plan CSV: a whole-body plan's joints follow the scripted plan's columns", "[io][plan]") {
  const std::vector<std::string>& body = plan_csv_columns();
  const std::vector<std::string>& joints = plan_csv_columns(true);
  REQUIRE(body.size() == 25);
  REQUIRE(joints.size() == 25 + 36);
  CHECK(std::equal(body.begin(), body.end(), joints.begin()));
  CHECK(joints[25] == "FR_phi");
  CHECK(joints[26] == "FR_phi_dot");
  CHECK(joints[27] == "FR_phi_ddot");
  CHECK(joints[33] == "FR_l_ddot");
  CHECK(joints.back() == "HL_l_ddot");

  const collocation::Solution plan = numbered(13, 4), whole = numbered(36, 16);
  const Eigen::MatrixXd forces = Eigen::MatrixXd::Constant(4, 3, 7.0);
  std::vector<double> without, with;
  plan_csv_values(0, plan, forces, without);
  plan_csv_values(0, plan, forces, with, &whole);
  REQUIRE(without.size() == 3 * body.size());
  REQUIRE(with.size() == 3 * joints.size());
  const std::size_t n = joints.size();
  for (std::size_t j = 0; j < 3; ++j) {
    const double* row = with.data() + j * n;
    // The first 25 are the scripted plan's row, whatever the joints.
    CHECK(std::equal(row, row + 25, without.data() + j * body.size()));
    for (int k = 0; k < 12; ++k) {
      INFO("knot " << j << ", joint " << k);
      CHECK(row[25 + 3 * k] == 1000.0 * (StateLayout::q_L + k) + j);
      CHECK(row[26 + 3 * k] == 1000.0 * (StateLayout::qd_L + k) + j);
      CHECK(row[27 + 3 * k] == 2000.0 + 100.0 * k + j);
    }
  }
  // Joints from a plan on other knots are refused.
  collocation::Solution short_whole = numbered(36, 16);
  short_whole.states.conservativeResize(36, 2);
  CHECK_THROWS_AS(plan_csv_values(0, plan, forces, with, &short_whole), std::invalid_argument);
}
