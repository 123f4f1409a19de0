// Numerical faults, end to end: a walk that reaches the Z-Y-X Euler singularity or a
// state that is not finite (NaN or Inf) stops with exit 3, says what happened and when
// (stderr and the summary's fall_reason / fall_time_s), and keeps the CSV up to the
// fault (committed in place of any old file, every row finite).
#include <catch2/catch.hpp>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include "support/run_command.hpp"

using namespace hrom::test;
namespace fs = std::filesystem;

namespace {

const std::string kExe = HROM_WALK_EXE;
constexpr int kFell = 3;

std::string tmp(const std::string& name) {
  return std::string(HROM_TEST_TMP) + "/" + std::to_string(getpid()) + "_" + name;
}

struct Fault {
  CommandResult run;  ///< stdout: the summary line
  std::string err;    ///< stderr
  std::map<std::string, std::string> summary;
  std::string csv_text;
  Csv csv;
};

/// Run with `args` under `controller` (empty: the default); the output file holds an old
/// CSV first, which a fall replaces.
Fault run_fault(const std::string& name, const std::string& args, const std::string& controller = "pd") {
  const std::string out = tmp(name + ".csv"), err = tmp(name + ".err");
  {
    std::FILE* f = std::fopen(out.c_str(), "w");
    REQUIRE(f);
    std::fputs("old,file\n", f);
    std::fclose(f);
  }
  Fault r;
  const std::string choice = controller.empty() ? "" : " --controller " + controller;
  r.run = run_command(kExe + " --summary" + choice + " " + args + " --output " + out + " 2>" + err);
  r.err = read_file(err);
  if (r.run.out.find('{') != std::string::npos) r.summary = parse_flat_json(r.run.out);
  r.csv_text = read_file(out);
  r.csv = parse_csv(r.csv_text);
  // No temporary left beside the output.
  for (const auto& e : fs::directory_iterator(HROM_TEST_TMP))
    CHECK(e.path().filename().string().find("." + std::to_string(getpid()) + "_" + name + ".csv.tmp.") ==
          std::string::npos);
  std::remove(out.c_str());
  std::remove(err.c_str());
  return r;
}

void check_csv_up_to(const Fault& f, double fall_time) {
  const Csv& c = f.csv;
  REQUIRE(!c.rows.empty());
  CHECK(c.columns.front() == "t");
  CHECK(c.rows.front()[0] == 0.0);
  for (const auto& row : c.rows) {
    REQUIRE(row.size() == c.columns.size());
    for (double v : row) REQUIRE(std::isfinite(v));
    CHECK(row[0] <= fall_time + 1e-12);
  }
}

}  // namespace

TEST_CASE("a walk started at the Euler singularity: exit 3, euler_singularity at the first step", "[robustness][faults]") {
  for (const std::string pitch : {"1.5703", "1.5707963267948966", "-1.5705"}) {
    const Fault f = run_fault("singular", "--set init.stance=free --set 'init.euler=[0," + pitch + ",0]'");
    INFO("pitch " << pitch << ": exit " << f.run.exit_code << "\n" << f.run.out << f.err);
    CHECK(f.run.exit_code == kFell);
    CHECK(f.summary.at("fell") == "true");
    CHECK(f.summary.at("fall_reason") == "euler_singularity");
    CHECK(std::stod(f.summary.at("fall_time_s")) == Approx(1e-4));
    CHECK(f.err.find("hrom-walk: fell at t = 0.0001 s: pitch ") != std::string::npos);
    CHECK(f.err.find("deg is at the Z-Y-X Euler singularity (+-90 deg)") != std::string::npos);
    CHECK(f.err.find("CSV up to the fall in") != std::string::npos);
    // The first row and the state at the fault, whose pitch is within 1e-3 rad of 90 deg.
    check_csv_up_to(f, 1e-4);
    REQUIRE(f.csv.rows.size() == 2);
    CHECK(std::abs(f.csv.rows.back()[f.csv.col("pitch")]) > M_PI / 2 - 1e-3);
  }
}

TEST_CASE("a state driven to Inf mid-walk: exit 3, not_finite with its time, the CSV up to it kept", "[robustness][faults]") {
  // Free flight without gravity, drifting along x at 1e306 m/s from x = 1.79e308 m:
  // x overflows to +inf after (DBL_MAX - 1.79e308) / 1e306 = 0.7694 s, while height,
  // roll and pitch stay fine, so only the finiteness check can catch it.
  const Fault f = run_fault("drift", "--set body.gravity=0 --set terrain.type=none --set init.stance=free "
                                     "--set 'init.position=[1.79e308,0,10]' --set 'init.velocity=[1e306,0,0]'");
  INFO("exit " << f.run.exit_code << "\n" << f.run.out << f.err);
  CHECK(f.run.exit_code == kFell);
  CHECK(f.summary.at("fall_reason") == "not_finite");
  const double t_fault = std::stod(f.summary.at("fall_time_s"));
  CHECK(t_fault == Approx(0.7694).margin(2e-4));
  CHECK(f.err.find("hrom-walk: fell at t = 0.769") != std::string::npos);
  CHECK(f.err.find("the state is not finite (NaN or Inf)") != std::string::npos);
  // Metrics that are not finite are JSON null, the line still parses.
  CHECK(f.summary.at("distance_m") == "null");
  // Every row up to the fault, every 5 ms: 0 .. 0.765 s.
  check_csv_up_to(f, t_fault);
  CHECK(f.csv.rows.size() == 154);
  CHECK(f.csv.rows.back()[0] == Approx(0.765));
}

TEST_CASE("NaN in the first step: exit 3, not_finite at dt, the first row kept", "[robustness][faults]") {
  // omega_x and omega_y at 1e200 rad/s: omega x (I omega) is inf - inf, NaN in the first step.
  // omega^2 overflows: inf - inf = NaN in the first RK4 step.
  const Fault f = run_fault("nan", "--set 'init.omega=[1e200,1e200,0]'");
  INFO("exit " << f.run.exit_code << "\n" << f.run.out << f.err);
  CHECK(f.run.exit_code == kFell);
  CHECK(f.summary.at("fall_reason") == "not_finite");
  CHECK(std::stod(f.summary.at("fall_time_s")) == Approx(1e-4));
  CHECK(f.err.find("fell at t = 0.0001 s: the state is not finite (NaN or Inf)") != std::string::npos);
  check_csv_up_to(f, 1e-4);
  CHECK(f.csv.rows.size() == 1);
}

TEST_CASE("the default controller (mpc) meets NaN and the Euler singularity the same way", "[robustness][faults]") {
  // Its first solve sees the bad state: Ipopt stops on the invalid numbers, that period
  // falls back to PD, and the simulator's checks end the walk at the first step.
  const Fault nan = run_fault("mpc_nan", "--set 'init.omega=[1e200,1e200,0]'", "");
  INFO("exit " << nan.run.exit_code << "\n" << nan.run.out << nan.err);
  CHECK(nan.run.exit_code == kFell);
  CHECK(nan.summary.at("controller") == "mpc");
  CHECK(nan.summary.at("fall_reason") == "not_finite");
  CHECK(nan.summary.at("fallback_count") == "1");
  check_csv_up_to(nan, 1e-4);
  const Fault singular = run_fault("mpc_singular", "--set init.stance=free --set 'init.euler=[0,1.5707963267948966,0]'", "");
  INFO("exit " << singular.run.exit_code << "\n" << singular.run.out << singular.err);
  CHECK(singular.run.exit_code == kFell);
  CHECK(singular.summary.at("fall_reason") == "euler_singularity");
  check_csv_up_to(singular, 1e-4);
}

TEST_CASE("joint gains too stiff for dt are refused before the walk, naming the gain", "[robustness][faults]") {
  // The joints' fastest root |s| = 1e5 1/s needs |s| dt <= 2.5 (RK4 diverges past 2.78):
  // validation refuses it (exit 2) instead of letting RK4 blow up a few steps in.
  const Fault f = run_fault("stiff", "--set joints.kp=1e10 --set joints.kd=2e5");
  INFO("exit " << f.run.exit_code << "\n" << f.run.out << f.err);
  CHECK(f.run.exit_code == 2);
  CHECK(f.err.find("joints.kd") != std::string::npos);
  CHECK(f.err.find("200000") != std::string::npos);
  CHECK(f.csv_text == "old,file\n");  // bad input touches nothing
}
