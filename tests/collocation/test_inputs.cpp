/// PointInputs and BoundaryInputs: the names of the entries a problem's functions read.
#include <catch2/catch.hpp>

#include "hrom/collocation/inputs.hpp"
#include "hrom/collocation/problem.hpp"

using namespace hrom::collocation;
using Catch::Contains;

TEST_CASE("PointInputs names the entries of the point z = (x, u, t)", "[collocation]") {
  CHECK(PointInputs(3, 2).state(2).control(1).time().indices() == std::vector<int>{2, 4, 5});
  CHECK(PointInputs(3, 2).controls().indices() == std::vector<int>{3, 4});
  CHECK(PointInputs(3, 2).states().indices() == std::vector<int>{0, 1, 2});
  // Ascending and each once, whatever the order and repetitions of the calls.
  CHECK(PointInputs(3, 2).time().state(1).states().indices() == std::vector<int>{0, 1, 2, 5});
  CHECK(PointInputs(3, 2).indices().empty());
  CHECK_THROWS_WITH(PointInputs(3, 2).state(3), Contains("state index 3 is out of range 0..2"));
  CHECK_THROWS_WITH(PointInputs(3, 2).control(-1), Contains("control index -1 is out of range 0..1"));
  CHECK_THROWS_WITH(PointInputs(3, 0).control(0), Contains("control index 0 names none"));
  CHECK_THROWS_WITH(PointInputs(0, 1), Contains("nx >= 1"));
}

TEST_CASE("BoundaryInputs names the entries of the boundary point b = (x_0, x_N, t_f)", "[collocation]") {
  CHECK(BoundaryInputs(2).final_state(0).final_time().indices() == std::vector<int>{2, 4});
  CHECK(BoundaryInputs(2).initial_states().indices() == std::vector<int>{0, 1});
  CHECK(BoundaryInputs(2).final_states().initial_state(1).indices() == std::vector<int>{1, 2, 3});
  CHECK_THROWS_WITH(BoundaryInputs(2).final_state(2), Contains("final state index 2 is out of range 0..1"));
  CHECK_THROWS_WITH(BoundaryInputs(2).initial_state(-1), Contains("initial state index -1"));
  CHECK_THROWS_WITH(BoundaryInputs(0), Contains("nx >= 1"));
}

TEST_CASE("the named inputs are what ProblemData's declarations take, and pass its checks", "[collocation]") {
  ProblemData data(2, 1, 4);
  data.boundary_inputs = BoundaryInputs(2).final_state(1).final_time();
  data.running_cost_inputs = PointInputs(2, 1).control(0).time();
  data.path_constraint_inputs = PointInputs(2, 1).state(0).control(0);
  CHECK(data.boundary_inputs == std::vector<int>{3, 4});
  CHECK(data.running_cost_inputs == std::vector<int>{2, 3});
  CHECK(data.path_constraint_inputs == std::vector<int>{0, 2});
  CHECK_NOTHROW(data.validate());
  // A path constraint reads (x, u) only: the time entry is refused there.
  data.path_constraint_inputs = PointInputs(2, 1).time();
  CHECK_THROWS(data.validate());
}
