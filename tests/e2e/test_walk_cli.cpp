// End-to-end: run the hrom-walk program as a user would and check what it writes,
// from the CSV and the summary only.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <unistd.h>

#include "hrom/io/config.hpp"
#include "support/run_command.hpp"

using namespace hrom::test;

namespace {

const std::string kExe = HROM_WALK_EXE;
/// A file name of this test process alone (CTest runs test cases as parallel processes).
std::string tmp(const std::string& name) {
  return std::string(HROM_TEST_TMP) + "/" + std::to_string(getpid()) + "_" + name;
}

/// The default walk under pd, run once and shared by the checks below.
struct DefaultWalk {
  CommandResult run;
  std::map<std::string, std::string> summary;
  Csv csv;
  std::string csv_text;
  DefaultWalk() {
    const std::string out = tmp("default_walk.csv");
    std::remove(out.c_str());
    run = run_command(kExe + " --quiet --summary --controller pd --output " + out);
    summary = parse_flat_json(run.out);
    csv_text = read_file(out);
    csv = parse_csv(csv_text);
    std::remove(out.c_str());
  }
  static const DefaultWalk& get() {
    static const DefaultWalk w;
    return w;
  }
};

}  // namespace

TEST_CASE("the default config under pd: on the 0.10 m beam walks 0.25-0.40 m in 3.5 s without falling", "[e2e][walk]") {
  const auto& w = DefaultWalk::get();
  INFO(w.run.out);
  REQUIRE(w.run.exit_code == 0);
  CHECK(w.summary.at("controller") == "pd");
  CHECK(w.summary.at("fell") == "false");
  CHECK(std::stod(w.summary.at("duration_s")) == Approx(3.5));
  const double d = std::stod(w.summary.at("distance_m"));
  CHECK(d >= 0.25);
  CHECK(d <= 0.40);
  CHECK(std::stod(w.summary.at("avg_speed_mps")) == Approx(d / 3.5).epsilon(1e-6));
  // From the CSV: progress, attitude, EDF forces, feet.
  const Csv& c = w.csv;
  REQUIRE(c.rows.size() >= 700);
  CHECK(c.rows.back()[c.col("t")] == Approx(3.5));
  CHECK(c.rows.back()[c.col("base_x")] - c.rows.front()[c.col("base_x")] == Approx(d).margin(1e-6));
  double max_roll = 0, max_pitch = 0;
  for (const auto& r : c.rows) {
    max_roll = std::max(max_roll, std::abs(r[c.col("roll")]));
    max_pitch = std::max(max_pitch, std::abs(r[c.col("pitch")]));
  }
  CHECK(max_roll * 180 / M_PI < 5.0);
  CHECK(max_pitch * 180 / M_PI < 5.0);
}

TEST_CASE("default walk: every EDF force within 0..max_force and never saturated", "[e2e][walk]") {
  const auto& w = DefaultWalk::get();
  REQUIRE(w.run.exit_code == 0);
  const Csv& c = w.csv;
  const double max_force = 19.6;  // thrusters.max_force of the shipped config
  for (const char* leg : {"FR", "HR", "FL", "HL"}) {
    const int k = c.col(std::string("thrust_") + leg);
    for (const auto& r : c.rows) {
      CHECK(r[k] >= 0.0);
      CHECK(r[k] <= max_force);
    }
  }
  CHECK(std::stod(w.summary.at("thrust_saturated_fraction")) == 0.0);
  CHECK(std::stod(w.summary.at("thrust_max_N")) <= max_force);
  // The mean over the CSV's rows (every 5 ms) samples the summary's (every 1 ms).
  double sum_rows = 0.0;
  for (const char* leg : {"FR", "HR", "FL", "HL"})
    for (const auto& r : c.rows) sum_rows += r[c.col(std::string("thrust_") + leg)];
  const double mean_rows = sum_rows / (4.0 * static_cast<double>(c.rows.size()));
  const double mean = std::stod(w.summary.at("thrust_mean_N"));
  CHECK(mean >= std::stod(w.summary.at("thrust_min_N")));
  CHECK(mean <= std::stod(w.summary.at("thrust_max_N")));
  CHECK(mean == Approx(mean_rows).epsilon(0.02));
  // The forces' travel from the CSV's rows (every 5 ms) is at most the summary's, which
  // sums over every control period (1 ms): a coarser sampling skips back-and-forths.
  double tv_rows = 0.0, tv_fans_max = 0.0;
  for (const char* leg : {"FR", "HR", "FL", "HL"}) {
    const int k = c.col(std::string("thrust_") + leg);
    double tv = 0.0;
    for (std::size_t i = 1; i < c.rows.size(); ++i) tv += std::abs(c.rows[i][k] - c.rows[i - 1][k]);
    tv_rows = std::max(tv_rows, tv);
    // Each fan's own travel, the same bound.
    const double tv_fan = std::stod(w.summary.at(std::string("thrust_total_variation_") + leg + "_N"));
    CHECK(tv > 0.0);
    CHECK(tv <= tv_fan * (1.0 + 1e-6));
    tv_fans_max = std::max(tv_fans_max, tv_fan);
  }
  const double tv_summary = std::stod(w.summary.at("thrust_total_variation_N"));
  CHECK(tv_fans_max == tv_summary);
  CHECK(tv_rows > 0.0);
  CHECK(tv_rows <= tv_summary * (1.0 + 1e-6));
  CHECK(std::stod(w.summary.at("thrust_rate_p95_Nps")) > 0.0);
}

TEST_CASE("default walk: every foot in contact stands on the beam", "[e2e][walk]") {
  const auto& w = DefaultWalk::get();
  REQUIRE(w.run.exit_code == 0);
  const Csv& c = w.csv;
  const double half_width = 0.05;
  long contacts = 0;
  for (const char* leg : {"FR", "HR", "FL", "HL"}) {
    const int kc = c.col(std::string(leg) + "_contact"), ky = c.col(std::string(leg) + "_foot_y");
    for (const auto& r : c.rows)
      if (r[kc] > 0.5) {
        ++contacts;
        CHECK(std::abs(r[ky]) <= half_width);
      }
  }
  CHECK(contacts > 1000);
  CHECK(w.summary.at("feet_off_path") == "0");
}

TEST_CASE("CSV header: the documented columns in order", "[e2e][csv]") {
  const auto& w = DefaultWalk::get();
  const Csv& c = w.csv;
  const std::vector<std::string> head = {"t", "base_x", "base_y", "base_z", "yaw", "pitch", "roll",
                                         "base_vx", "base_vy", "base_vz", "omega_x", "omega_y", "omega_z",
                                         "FR_phi", "FR_gamma", "FR_l"};
  REQUIRE(c.columns.size() == 13 + 4 * 19 + 4 + 6 + 4);
  for (size_t k = 0; k < head.size(); ++k) CHECK(c.columns[k] == head[k]);
  CHECK(c.columns[13 + 18] == "FR_contact");
  CHECK(c.columns[13 + 19] == "HR_phi");
  CHECK(c.columns[13 + 76] == "thrust_FR");
  CHECK(c.columns[13 + 76 + 9] == "wrench_mz");
  CHECK(c.columns[13 + 76 + 10] == "thrust_cmd_FR");
  CHECK(c.columns.back() == "thrust_cmd_HL");
  for (const auto& r : c.rows) REQUIRE(r.size() == c.columns.size());
}

TEST_CASE("the same config gives a byte-identical CSV", "[e2e][determinism]") {
  const auto& w = DefaultWalk::get();
  const std::string out = tmp("again.csv");
  const CommandResult r = run_command(kExe + " --quiet --controller pd --output " + out);
  REQUIRE(r.exit_code == 0);
  CHECK(read_file(out) == w.csv_text);
  std::remove(out.c_str());
}

TEST_CASE("the default controller is mpc", "[e2e][walk]") {
  // 0.1 s: five solves, one per 20 ms period.
  const std::string out = tmp("mpc.csv");
  const CommandResult r = run_command(kExe + " --quiet --summary --duration 0.1 --output " + out);
  std::remove(out.c_str());
  INFO(r.out);
  REQUIRE(r.exit_code == 0);
  const auto s = parse_flat_json(r.out);
  CHECK(s.at("controller") == "mpc");
  CHECK(s.at("solve_count") == "5");
  CHECK(s.at("fell") == "false");
}

TEST_CASE("without thrust the walk falls or rolls past 20 degrees, and the summary says so", "[e2e][walk]") {
  const std::string out = tmp("none.csv");
  const CommandResult r = run_command(kExe + " --quiet --summary --controller none --output " + out + " 2>/dev/null");
  const auto s = parse_flat_json(r.out);
  CHECK(s.at("controller") == "none");
  const bool fell = s.at("fell") == "true";
  CHECK((fell || std::stod(s.at("max_abs_roll_deg")) > 20.0));
  if (fell) {
    CHECK(r.exit_code == 3);
    CHECK(s.at("fall_reason") != "null");
    CHECK(std::stod(s.at("fall_time_s")) < 3.5);
    // The CSV holds the walk up to the fall.
    const Csv c = parse_csv(read_file(out));
    REQUIRE(!c.rows.empty());
    CHECK(c.rows.back()[c.col("t")] == Approx(std::stod(s.at("fall_time_s"))).margin(1e-9));
  }
  std::remove(out.c_str());
}

TEST_CASE("output to stdout: the CSV on stdout and the summary on stderr", "[e2e][cli]") {
  const std::string err = tmp("stderr.txt");
  const CommandResult r = run_command(kExe + " --quiet --summary --duration 0.05 --output - 2>" + err);
  const std::string err_text = read_file(err);
  std::remove(err.c_str());
  REQUIRE(r.exit_code == 0);
  const Csv c = parse_csv(r.out);
  CHECK(c.columns.front() == "t");
  CHECK(c.rows.size() == 11);  // 0, 5 ms, ..., 50 ms at 200 Hz
  const auto s = parse_flat_json(err_text);
  CHECK(std::stod(s.at("duration_s")) == Approx(0.05));
}

TEST_CASE("the rate option sets the rows per second", "[e2e][cli]") {
  const CommandResult r = run_command(kExe + " --quiet --duration 0.1 --rate 50 --output -");
  REQUIRE(r.exit_code == 0);
  CHECK(parse_csv(r.out).rows.size() == 6);
}

TEST_CASE("bad input exits 2 with a message naming the argument, and writes nothing", "[e2e][cli][errors]") {
  const std::string out = tmp("must_not_exist.csv");
  std::remove(out.c_str());
  struct Case {
    std::string args, mention;
  };
  const std::vector<Case> cases = {
      {"--controller fancy", "fancy"},
      {"--set ground.stifness=1", "ground.stiffness"},
      {"--set ground.stiffness=-5", "ground.stiffness"},
      {"--duration -1", "--duration"},
      {"--set terrain.width=0", "terrain.width"},
      {"--config /nonexistent/x.yaml", "/nonexistent/x.yaml"},
      {"--unknown-flag", "unknown-flag"},
  };
  for (const Case& k : cases) {
    const CommandResult r = run_command(kExe + " " + k.args + " --output " + out + " 2>&1");
    INFO(k.args << " -> " << r.out);
    CHECK(r.exit_code == 2);
    CHECK(r.out.find(k.mention) != std::string::npos);
    CHECK_FALSE(file_exists(out));
  }
}

TEST_CASE("help and version exit 0", "[e2e][cli]") {
  CHECK(run_command(kExe + " --help").exit_code == 0);
  const CommandResult v = run_command(kExe + " --version");
  CHECK(v.exit_code == 0);
  // The version is CMake's project version, in one place (CMakeLists.txt's project()).
  CHECK(v.out.find(std::string("hrom-walk ") + HROM_VERSION) != std::string::npos);
}

TEST_CASE("the list-keys option prints every key with the loaded config's value, as text or Markdown", "[e2e][cli][config]") {
  const CommandResult text = run_command(kExe + " --list-keys --set terrain.width=0.05");
  REQUIRE(text.exit_code == 0);
  CHECK(text.out.find("terrain.width [m] = 0.05\n") != std::string::npos);
  const CommandResult md = run_command(kExe + " --list-keys=markdown");
  REQUIRE(md.exit_code == 0);
  CHECK(md.out.rfind("# Config keys\n", 0) == 0);
  for (const auto& k : hrom::config_keys()) {
    INFO(k.key);
    CHECK(md.out.find("| `" + k.key + "` | " + k.unit + " | ") != std::string::npos);
  }
  CHECK(md.out.find("| `terrain.width` | m | `0.1` | > 0 | ") != std::string::npos);
  CHECK(md.out.find("## Rules between keys") != std::string::npos);
  CHECK(run_command(kExe + " --list-keys=html 2>&1").exit_code == 2);
}

TEST_CASE("outputs that cannot be renamed onto (/dev/null, a FIFO) are written directly", "[e2e][cli]") {
  const CommandResult r = run_command(kExe + " --controller pd -o /dev/null --summary");
  INFO(r.out);
  REQUIRE(r.exit_code == 0);
  const auto s = parse_flat_json(r.out);
  CHECK(s.at("controller") == "pd");
  CHECK(s.at("fell") == "false");
  // Both optimal side files may go to /dev/null too: they are not "the same file".
  CHECK(run_command(kExe + " --controller mpc --check -o /dev/null --plan /dev/null --solves /dev/null").exit_code == 0);
  // A FIFO gets the whole CSV, header first.
  const std::string fifo = tmp("walk.fifo");
  std::remove(fifo.c_str());
  REQUIRE(run_command("mkfifo " + fifo).exit_code == 0);
  const CommandResult piped =
      run_command("(cat " + fifo + " | wc -l) & " + kExe + " --controller pd --duration 0.2 -q -o " + fifo + "; wait");
  std::remove(fifo.c_str());
  CHECK(piped.exit_code == 0);
  CHECK(piped.out.find("42") != std::string::npos);  // the header and 41 rows at 200 Hz
}

TEST_CASE("an output name too long for its temporary is refused before the run, nothing written", "[e2e][cli]") {
  const std::string out = tmp(std::string(250, 'n') + ".csv");
  const CommandResult r = run_command(kExe + " --controller pd --duration 0.1 -o " + out + " 2>&1");
  INFO(r.out);
  CHECK(r.exit_code == 2);
  CHECK(r.out.find("would pass the folder's") != std::string::npos);
  CHECK_FALSE(file_exists(out));
}
