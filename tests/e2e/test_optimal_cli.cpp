// End-to-end: the optimal thrust controllers through hrom-walk, checked from the CSVs
// and the summary only (as a user sees them), against the PD baseline on the same walk.
#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <unistd.h>

#include "support/run_command.hpp"
#include "support/mpc_time_limit.hpp"

using namespace hrom::test;

namespace {

const std::string kExe = HROM_WALK_EXE;
std::string tmp(const std::string& name) {
  return std::string(HROM_TEST_TMP) + "/" + std::to_string(getpid()) + "_" + name;
}
constexpr double kMaxForce = 19.6;  // thrusters.max_force of the shipped config

/// One walk with a controller (the default walk, or with the extra hrom-walk arguments
/// `extra`, its files named after `tag`), its summary, CSV, plan and solves files.
struct Run {
  CommandResult run;
  std::map<std::string, std::string> summary;
  Csv csv, plan;
  std::vector<std::vector<std::string>> solves;  ///< rows of the solves CSV, header first
  explicit Run(const std::string& controller, const std::string& extra = "", const std::string& tag = "") {
    const std::string out = tmp(tag + controller + ".csv"), plan_file = tmp(tag + controller + "_plan.csv"),
                      solves_file = tmp(tag + controller + "_solves.csv");
    const bool optimizer = controller == "optimal" || controller == "mpc";
    const std::string no_time_limit = controller == "mpc" ? hrom::test::kNoMpcTimeLimitArg : "";
    run = run_command(kExe + " --quiet --summary --controller " + controller + no_time_limit + extra + " --output " + out +
                      (optimizer ? " --plan " + plan_file + " --solves " + solves_file : std::string()));
    summary = parse_flat_json(run.out);
    csv = parse_csv(read_file(out));
    std::remove(out.c_str());
    if (!optimizer) return;
    plan = parse_csv(read_file(plan_file));
    std::istringstream in(read_file(solves_file));
    std::remove(plan_file.c_str());
    std::remove(solves_file.c_str());
    std::string line, cell;
    while (std::getline(in, line)) {
      std::vector<std::string> row;
      std::stringstream rs(line);
      while (std::getline(rs, cell, ',')) row.push_back(cell);
      solves.push_back(row);
    }
  }
  double num(const std::string& key) const { return std::stod(summary.at(key)); }
};

const Run& walk(const std::string& controller) {
  static std::map<std::string, Run> runs;
  auto it = runs.find(controller);
  if (it == runs.end()) it = runs.emplace(controller, Run(controller)).first;
  return it->second;
}

/// The checks both optimal controllers must pass on the default walk.
void check_walks_on_the_beam(const Run& r) {
  INFO(r.run.out);
  REQUIRE(r.run.exit_code == 0);
  CHECK(r.summary.at("fell") == "false");
  CHECK(r.num("duration_s") == Approx(3.5));
  CHECK(r.num("feet_off_path") == 0);
  const std::string status = r.summary.at("solve_status");
  CHECK((status == "Solve_Succeeded" || status == "Solved_To_Acceptable_Level"));
  for (const char* leg : {"FR", "HR", "FL", "HL"}) {
    const int k = r.csv.col(std::string("thrust_") + leg);
    for (const auto& row : r.csv.rows) {
      CHECK(row[k] >= 0.0);
      CHECK(row[k] <= kMaxForce);
    }
  }
  CHECK(r.num("thrust_max_N") <= kMaxForce);
  // The plan CSV: the documented columns, EDF forces inside the bounds.
  REQUIRE(!r.plan.rows.empty());
  CHECK(r.plan.columns.front() == "solve");
  CHECK(r.plan.columns.back() == "t_f");
  for (const char* leg : {"FR", "HR", "FL", "HL"})
    for (const auto& row : r.plan.rows) {
      CHECK(row[r.plan.col(std::string("thrust_") + leg)] >= 0.0);
      CHECK(row[r.plan.col(std::string("thrust_") + leg)] <= kMaxForce);
    }
  // The solves CSV: a header and one row per solve, as many as the summary counts.
  REQUIRE(r.solves.size() >= 2);
  CHECK(r.solves.front() == std::vector<std::string>{"t", "status", "iterations", "wall_ms", "function_ms",
                                                          "derivative_ms", "cost", "success", "read_t",
                                                          "applied_t", "late", "predict_ms"});
  CHECK(static_cast<double>(r.solves.size() - 1) == r.num("solve_count"));
  for (std::size_t i = 1; i < r.solves.size(); ++i) {  // the evaluations are parts of the solve
    const double wall = std::stod(r.solves[i][3]), fun = std::stod(r.solves[i][4]), der = std::stod(r.solves[i][5]);
    CHECK(fun > 0.0);
    CHECK(der > 0.0);
    CHECK(fun + der <= wall);
  }
  CHECK(r.num("solve_ms_median") > 0.0);
  CHECK(r.num("solve_ms_max") >= r.num("solve_ms_p99"));
  CHECK(r.num("solve_ms_p99") >= r.num("solve_ms_p95"));
  CHECK(r.num("solve_ms_p95") >= r.num("solve_ms_median"));
}

}  // namespace

TEST_CASE("optimal: one plan for the whole walk, converged, on the beam, within the EDF bounds",
          "[e2e][optimal]") {
  const Run& r = walk("optimal");
  check_walks_on_the_beam(r);
  CHECK(r.num("solve_count") == 1);
  CHECK(r.num("t_f") == Approx(3.5));
  // The plan has the config's 175 intervals, one solve, at walk times 0 .. t_f.
  CHECK(r.plan.rows.size() == 176);
  CHECK(r.plan.rows.back()[r.plan.col("t")] == Approx(r.num("t_f")));
  // Consistent with its own simulation: attitude within 1 degree of the plan throughout.
  CHECK(r.num("plan_tracking_error_deg") < 1.0);
}

TEST_CASE("mpc: a solve every 20 ms, warm started, converged, on the beam, within the EDF bounds",
          "[e2e][mpc]") {
  const Run& r = walk("mpc");
  check_walks_on_the_beam(r);
  CHECK(r.num("solve_count") == 175);  // 3.5 s / 20 ms
  CHECK(r.num("t_f") == Approx(0.25));  // mpc.horizon
  CHECK(r.num("fallback_count") >= 0);
  int failed = 0;
  for (std::size_t k = 1; k < r.solves.size(); ++k) {
    failed += r.solves[k][7] == "0";  // success
    CHECK(r.solves[k][10] == "0");  // late: no mpc.deadline by default
    CHECK(r.solves[k][8] == r.solves[k][9]);  // read_t = applied_t: no mpc.latency by default
    CHECK(std::stod(r.solves[k][11]) == 0.0);  // predict_ms: nothing to predict without it
  }
  CHECK(r.num("deadline_misses") == 0);
  CHECK(failed == r.num("fallback_count"));
  CHECK(r.num("plan_tracking_error_deg") < 1.0);
}

TEST_CASE("optimal with FR known dead from 1.0 s: the plan gives it no force from then on, not before",
          "[e2e][optimal][disturbance]") {
  const Run r("optimal",
              " --set disturbance.fault.mode=off --set disturbance.fault.fan=FR --set disturbance.fault.start=1.0"
              " --set disturbance.fault.known=true",
              "fr_known_");
  INFO(r.run.out);
  REQUIRE(r.run.exit_code == 0);
  CHECK(r.summary.at("solve_status") == "Solve_Succeeded");
  CHECK(r.summary.at("fell") == "false");
  CHECK(r.num("duration_s") == Approx(3.5));
  CHECK(r.num("solve_count") == 1);  // t_f fixed: the fault's knots are placed once
  const int t = r.plan.col("t"), fr = r.plan.col("thrust_FR"), fl = r.plan.col("thrust_FL");
  int after = 0, before = 0;
  double fl_after = 0.0;
  for (const auto& row : r.plan.rows) {
    if (row[t] >= 1.0 - 1e-9) {
      ++after;
      CHECK(std::abs(row[fr]) <= 1e-6);  // bounded to zero, to the solver's tolerance
      fl_after = std::max(fl_after, row[fl]);
    } else {
      ++before;
      CHECK(row[fr] >= 0.3 - 1e-6);  // ocp.force_margin: the four-fan bounds, not forced to zero
    }
  }
  CHECK(after == 126);  // knots 50 .. 175 at 20 ms
  CHECK(before == 50);
  CHECK(fl_after > 0.3);  // the working fans carry on
  // The walk: FR gives nothing from 1.0 s on.
  const int tw = r.csv.col("t"), fw = r.csv.col("thrust_FR");
  for (const auto& row : r.csv.rows)
    if (row[tw] >= 1.0 + 1e-3) CHECK(row[fw] == 0.0);
}

// Against PD on the same walk: each optimal controller's RMS attitude error is at most
// 0.7 of PD's, and its peak EDF force is no higher than PD's.
namespace {
void check_against_pd(const char* controller) {
  const Run& pd = walk("pd");
  REQUIRE(pd.run.exit_code == 0);
  const Run& r = walk(controller);
  REQUIRE(r.run.exit_code == 0);
  INFO(controller << ": rms " << r.num("rms_attitude_error_deg") << " deg vs pd " << pd.num("rms_attitude_error_deg")
                  << " deg; peak " << r.num("thrust_max_N") << " N vs pd " << pd.num("thrust_max_N") << " N");
  CHECK(r.num("rms_attitude_error_deg") <= 0.7 * pd.num("rms_attitude_error_deg"));
  CHECK(r.num("thrust_max_N") <= pd.num("thrust_max_N"));
}
}  // namespace

TEST_CASE("optimal against pd: RMS attitude error <= 0.7 x pd's, peak EDF force not higher",
          "[e2e][optimal]") {
  check_against_pd("optimal");
}

TEST_CASE("mpc against pd: RMS attitude error <= 0.7 x pd's, peak EDF force not higher",
          "[e2e][mpc]") {
  check_against_pd("mpc");
}

// Commands a fan can follow: the MPC's fans travel at most twice as far as PD's, and
// 95 % of their rates stay under 50 N/s (docs/controllers.md, "How busy the fans are").
TEST_CASE("mpc against pd: the fans' travel at most 2 x pd's, the 95th percentile rate under 50 N/s",
          "[e2e][mpc]") {
  const Run& pd = walk("pd");
  const Run& r = walk("mpc");
  REQUIRE(pd.run.exit_code == 0);
  REQUIRE(r.run.exit_code == 0);
  INFO("travel " << r.num("thrust_total_variation_N") << " N vs pd " << pd.num("thrust_total_variation_N")
                 << " N; p95 rate " << r.num("thrust_rate_p95_Nps") << " N/s");
  CHECK(r.num("thrust_total_variation_N") <= 2.0 * pd.num("thrust_total_variation_N"));
  CHECK(r.num("thrust_rate_p95_Nps") <= 50.0);
}

TEST_CASE("a plan that does not converge: exit 4, the status named, nothing written", "[e2e][optimal][errors]") {
  const std::string out = tmp("not_converged.csv");
  std::ofstream(out) << "keep\n";
  const CommandResult r =
      run_command(kExe + " --quiet --controller optimal --set ocp.max_iterations=1 --output " + out + " 2>&1");
  CHECK(r.exit_code == 4);
  CHECK(r.out.find("did not converge") != std::string::npos);
  CHECK(r.out.find("Maximum_Iterations_Exceeded") != std::string::npos);
  CHECK(read_file(out) == "keep\n");
  std::remove(out.c_str());
}

/// The keys of a one-line JSON object, in order.
static std::vector<std::string> json_keys(const std::string& line) {
  std::vector<std::string> keys;
  for (std::size_t i = line.find("{\""); i != std::string::npos; i = line.find(",\"", i + 1)) {
    const std::size_t end = line.find("\":", i + 2);
    if (end == std::string::npos) break;
    keys.push_back(line.substr(i + 2, end - i - 2));
  }
  return keys;
}

// A sweep records such a run as a row (apps/sweep): the summary line is still printed.
TEST_CASE("a plan that does not converge, with --summary: a walk's keys, the walk's null, the solves' named",
          "[e2e][optimal][errors]") {
  const std::string out = tmp("not_converged_summary.csv");
  std::remove(out.c_str());
  const std::string walk_args = kExe + " --quiet --summary --controller optimal --duration 0.3 --output " + out;
  const CommandResult ok = run_command(walk_args);
  REQUIRE(ok.exit_code == 0);
  std::remove(out.c_str());
  for (const char* objective : {"tracking", "min_time"}) {
    INFO("ocp.objective " << objective);
    const CommandResult r = run_command(walk_args + " --set ocp.max_iterations=2 --set ocp.objective=" + objective +
                                        " 2>/dev/null");
    CHECK(r.exit_code == 4);
    CHECK(json_keys(r.out) == json_keys(ok.out));
    const auto s = parse_flat_json(r.out);
    CHECK(s.at("controller") == "optimal");
    CHECK(s.at("objective") == objective);
    CHECK(s.at("solve_status") == "Maximum_Iterations_Exceeded");
    CHECK(s.at("solve_iterations") == "2");
    CHECK(s.at("solve_count") == "1");  // min_time: its tracking start is the solve that failed
    CHECK(std::stod(s.at("t_f")) == Approx(0.3));
    for (const char* k : {"duration_s", "distance_m", "fell", "steps", "plan_tracking_error_deg", "active_constraints"})
      CHECK(s.at(k) == "null");
    CHECK(!std::ifstream(out).good());
  }
}

TEST_CASE("mpc.ipopt and ocp.ipopt reach Ipopt, after hrom's own options", "[e2e][mpc][optimal]") {
  // Ipopt's own list of the options it was given, written to its output_file: the
  // config's mu_init must replace the MPC's measured 1e-4. The MPC's default solver is
  // hrom's interior point, which writes no such file.
  const std::string ipopt_log = tmp("mpc_ipopt.txt"), out = tmp("mpc_ipopt.csv");
  const CommandResult r = run_command(kExe + " --quiet --duration 0.04 --output " + out +
                                      " --set mpc.solver=ipopt --set mpc.ipopt.output_file=" + ipopt_log +
                                      " --set mpc.ipopt.file_print_level=5 --set mpc.ipopt.print_user_options=yes"
                                      " --set mpc.ipopt.mu_init=0.002 2>&1");
  REQUIRE(r.exit_code == 0);
  const std::string log = read_file(ipopt_log);
  INFO(log.substr(0, 2000));
  CHECK(log.find("List of user-set options") != std::string::npos);
  CHECK(log.find("mu_init = 0.002") != std::string::npos);
  CHECK(log.find("mu_init = 0.0001") == std::string::npos);
  CHECK(log.find("perturb_always_cd = yes") != std::string::npos);  // the measured ones stay
  std::remove(ipopt_log.c_str());

  // The plan's: one iteration is enough to see Ipopt write its file (exit 4: not converged).
  const std::string plan_log = tmp("plan_ipopt.txt");
  const CommandResult p = run_command(kExe + " --quiet --controller optimal --set ocp.max_iterations=1 --output " +
                                      out + " --set ocp.ipopt.output_file=" + plan_log +
                                      " --set ocp.ipopt.file_print_level=5 2>&1");
  CHECK(p.exit_code == 4);
  CHECK(read_file(plan_log).find("Number of Iterations") != std::string::npos);
  std::remove(plan_log.c_str());
  std::remove(out.c_str());
}

// The realistic preset: fans that lag their commands (config/husky_carbon_realistic.yaml)
// and the MPC's latency in the loop. Under the same lag, mpc walks the whole walk with
// at most 0.65 of PD's RMS attitude error, and no fan's force leaves [0, max_force]. The
// preset's latency is each solve's measured wall time, which depends on the machine's
// load; the test fixes it at 60 ms, above what a loaded 2-core machine measures, so
// that its result does not.
TEST_CASE("realistic preset: mpc walks behind lagging fans, RMS <= 0.65 x pd's, forces in range",
          "[e2e][mpc][realistic]") {
  const std::string preset =
      std::string(" --config ") + HROM_SOURCE_CONFIG_DIR + "/husky_carbon_realistic.yaml --set mpc.latency=0.06";
  const Run pd("pd", preset, "realistic_"), mpc("mpc", preset, "realistic_");
  REQUIRE(pd.run.exit_code == 0);
  REQUIRE(mpc.run.exit_code == 0);
  INFO("rms " << mpc.num("rms_attitude_error_deg") << " deg vs pd " << pd.num("rms_attitude_error_deg") << " deg");
  CHECK(mpc.num("rms_attitude_error_deg") <= 0.65 * pd.num("rms_attitude_error_deg"));
  for (const Run* r : {&pd, &mpc})
    for (const char* leg : {"FR", "HR", "FL", "HL"}) {
      const int k = r->csv.col(std::string("thrust_") + leg), kc = r->csv.col(std::string("thrust_cmd_") + leg);
      double lag = 0.0;
      for (const auto& row : r->csv.rows) {
        CHECK(row[k] >= 0.0);
        CHECK(row[k] <= kMaxForce);
        lag = std::max(lag, std::abs(row[k] - row[kc]));
      }
      CHECK(lag > 0.01);  // the preset's fans do lag their commands
    }
}

// A solve every 10 ms, each plan taking over 10 ms after its state was read, from the
// state predicted for then: the 100 Hz controller of docs/controllers.md "Real time",
// with a fixed latency so that the walk does not depend on the machine. Its knots are
// 10 ms apart (mpc.horizon 0.25 s, 25 intervals), so that every warm start is an exact
// shift. It holds the bar: at most 0.7 of PD's RMS attitude error, with no EDF
// force above PD's peak.
TEST_CASE("mpc at 100 Hz with a 10 ms latency: RMS <= 0.7 x pd's, peak force <= pd's", "[e2e][mpc][latency]") {
  const std::string rate = " --set mpc.period=0.01 --set mpc.latency=0.01 --set mpc.horizon=0.25";
  const Run pd("pd", "", "hz100_"), mpc("mpc", rate, "hz100_");
  REQUIRE(pd.run.exit_code == 0);
  REQUIRE(mpc.run.exit_code == 0);
  CHECK(mpc.summary.at("fell") == "false");
  CHECK(mpc.num("solve_count") == 350);  // 3.5 s / 10 ms
  CHECK(mpc.num("fallback_count") == 0);
  for (std::size_t k = 2; k < mpc.solves.size(); ++k) {  // after the first, which runs before the walk
    INFO("solve " << k - 1);
    CHECK(std::stod(mpc.solves[k][9]) - std::stod(mpc.solves[k][8]) == Approx(0.01).margin(1e-9));
  }
  INFO("rms " << mpc.num("rms_attitude_error_deg") << " deg vs pd " << pd.num("rms_attitude_error_deg")
              << " deg; peak " << mpc.num("thrust_max_N") << " N vs pd " << pd.num("thrust_max_N") << " N");
  CHECK(mpc.num("rms_attitude_error_deg") <= 0.7 * pd.num("rms_attitude_error_deg"));
  CHECK(mpc.num("thrust_max_N") <= pd.num("thrust_max_N"));
}
