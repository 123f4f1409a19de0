#pragma once
/// \file
/// The walk's file formats: the CSV row layout (one header line, SI units and
/// radians) and the one-line JSON summary. The column list here is the contract the
/// docs/cli.md documents and the plotting scripts read.
#include <string>
#include <vector>

#include "hrom/control/optimal_thrust.hpp"
#include "hrom/io/output.hpp"
#include "hrom/sim/walk.hpp"

namespace hrom {

/// Column names in order: t, base pose and velocities, 19 columns per leg (FR, HR,
/// FL, HL), the four EDF forces and the EDF wrench in body axes.
const std::vector<std::string>& walk_csv_columns();

/// The values of one sample in the order of walk_csv_columns(); `out` is resized.
void walk_csv_values(const WalkSample& s, std::vector<double>& out);

/// The columns of a walk with disturbances `d`: walk_csv_columns(), then, only when `d`
/// has them, the disturbance's wrench (dist_fx, dist_fy, dist_fz [N], dist_mx, dist_my,
/// dist_mz [N m], world axes; with a push or wind) and the state the controllers
/// measured (meas_base_x ... meas_omega_z, the 12 body states as named above; with
/// sensor noise). Without disturbances, walk_csv_columns() exactly.
std::vector<std::string> walk_csv_columns(const DisturbanceOptions& d);
/// The values of one sample in the order of walk_csv_columns(d); `out` is resized.
void walk_csv_values(const WalkSample& s, const DisturbanceOptions& d, std::vector<double>& out);

/// Summary of a walk as one JSON object (keys documented in docs/cli.md). The optimizer
/// keys (solve_status ... plan_tracking_error_deg) are null without a report; the last
/// key, `disturbances`, is `disturbances` (DisturbanceOptions::names(): "none", or the
/// kinds that were on, e.g. "push+noise").
JsonLine walk_summary(const WalkResult& r, const std::string& controller, const OptimizerReport* optimizer = nullptr,
                      const std::string& disturbances = "none");
/// The summary of a run whose plan did not converge (PlanNotConverged::report): the
/// same keys as walk_summary(), in the same order, the walk's null (nothing was
/// walked), the optimizer's from the failed solves (plan figures null).
JsonLine plan_failure_summary(const std::string& controller, const OptimizerReport& failed,
                              const std::string& disturbances = "none");

/// The plan CSV's columns: solve, knot, t, the body state (as the walk CSV names it),
/// sigma, the wrench, the EDF forces, t_f; with `joints` (a whole-body plan) then per
/// leg its planned joints, rates and accelerations (`FR_phi` ... `FR_l_ddot`, 36).
const std::vector<std::string>& plan_csv_columns(bool joints = false);
/// The values of one solved plan (index `solve`) with its EDF forces (4 x (N+1)), one
/// row per knot in the order of plan_csv_columns(joints != nullptr), appended to `out`
/// (row after row). `joints`: the whole-body plan on the same knots (its states hold
/// q_L and q_L_dot in core/state.hpp's layout, its first 12 controls u_L), or null.
void plan_csv_values(int solve, const collocation::Solution& plan, const Eigen::MatrixXd& forces,
                     std::vector<double>& out, const collocation::Solution* joints = nullptr);
/// Rows of one solved plan (index `solve`) with its EDF forces (4 x (N+1)) and, when
/// not null, the whole-body plan's joints (as plan_csv_values()).
void write_plan_rows(std::ostream& os, const CsvFormatter& fmt, int solve, const collocation::Solution& plan,
                     const Eigen::MatrixXd& forces, const collocation::Solution* joints = nullptr);

/// The solves CSV: t, status, iterations, wall_ms, function_ms, derivative_ms, cost, success.
const std::vector<std::string>& solves_csv_columns();
/// One row of solves_csv_columns() per solve, in order.
void write_solve_rows(std::ostream& os, const CsvFormatter& fmt, const std::vector<SolveRecord>& solves);

}  // namespace hrom
