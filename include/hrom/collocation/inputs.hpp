#pragma once
/// \file
/// Names for the entries of the points a problem's functions read, for the structure
/// declarations `running_cost_inputs`, `path_constraint_inputs` and `boundary_inputs`
/// (ProblemData) in place of bare index lists:
///
///   problem.boundary_inputs = BoundaryInputs(nx).final_state(0).final_time();
///   auto p = q.with_running_cost(effort, CostQuadrature::simpson, PointInputs(nx, nu).controls());
#include <vector>

namespace hrom::collocation {

/// Entries of a point z = (x, u, t): state i is entry i, control k entry nx + k, the time
/// entry nx + nu. A path constraint reads (x, u) only, so its inputs take no time().
class PointInputs {
 public:
  /// For nx states and nu controls; std::invalid_argument unless nx >= 1 and nu >= 0.
  PointInputs(int nx, int nu);
  /// State i (0 <= i < nx; std::invalid_argument naming i otherwise), all states.
  ///@{
  PointInputs& state(int i);
  PointInputs& states();
  ///@}
  /// Control k (0 <= k < nu; std::invalid_argument naming k otherwise), all controls.
  ///@{
  PointInputs& control(int k);
  PointInputs& controls();
  ///@}
  /// The time t.
  PointInputs& time();
  /// The entries named so far, ascending, each once.
  std::vector<int> indices() const;
  /// The same, where ProblemData wants an index list.
  operator std::vector<int>() const { return indices(); }  // NOLINT(google-explicit-constructor)

 private:
  int nx_, nu_;
  std::vector<int> list_;
};

/// Entries of the boundary point b = (x_0, x_N, t_f): x_0's entry i is i, x_N's entry i
/// is nx + i, t_f is 2 nx.
class BoundaryInputs {
 public:
  /// For nx states; std::invalid_argument unless nx >= 1.
  explicit BoundaryInputs(int nx);
  /// Entry i of x_0 (0 <= i < nx; std::invalid_argument naming i otherwise), all of x_0.
  ///@{
  BoundaryInputs& initial_state(int i);
  BoundaryInputs& initial_states();
  ///@}
  /// Entry i of x_N (0 <= i < nx; std::invalid_argument naming i otherwise), all of x_N.
  ///@{
  BoundaryInputs& final_state(int i);
  BoundaryInputs& final_states();
  ///@}
  /// The final time t_f.
  BoundaryInputs& final_time();
  /// The entries named so far, ascending, each once.
  std::vector<int> indices() const;
  /// The same, where ProblemData wants an index list.
  operator std::vector<int>() const { return indices(); }  // NOLINT(google-explicit-constructor)

 private:
  int nx_;
  std::vector<int> list_;
};

}  // namespace hrom::collocation
