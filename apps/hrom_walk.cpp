// hrom-walk: the 3.5 s narrow-path walk as one command. Thin by design: parse the
// arguments, load the config, run sim/, write the CSV and the summary.
#include <CLI/CLI.hpp>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "hrom/control/pd_thrust.hpp"
#include "hrom/io/config.hpp"
#include "hrom/io/output.hpp"
#include "hrom/io/walk_output.hpp"
#include "hrom/sim/walk.hpp"

namespace {

// Exit codes (documented in the README).
constexpr int kExitOk = 0;
constexpr int kExitFailure = 1;   // could not finish: I/O error, internal error
constexpr int kExitBadInput = 2;  // bad arguments or config; nothing was written
constexpr int kExitFell = 3;      // the robot fell; the CSV holds the walk up to the fall

struct BadInput : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Progress on stderr for runs long enough to wait for (more than a second), only when
/// stderr is a terminal: simulated time done, elapsed and remaining wall time.
class Progress {
 public:
  Progress(double duration, bool enabled)
      : duration_(duration), enabled_(enabled), start_(std::chrono::steady_clock::now()), last_(start_) {}
  void update(double t) {
    if (!enabled_) return;
    const auto now = std::chrono::steady_clock::now();
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    if (elapsed < 1.0 || std::chrono::duration<double>(now - last_).count() < 0.25 || t <= 0.0) return;
    last_ = now;
    const double remaining = elapsed * (duration_ - t) / t;
    std::fprintf(stderr, "\rhrom-walk: t = %.2f / %.2f s, %.1f s elapsed, about %.1f s left   ", t, duration_,
                 elapsed, remaining);
    shown_ = true;
  }
  void finish() {
    if (shown_) std::fputs("\n", stderr);
  }

 private:
  double duration_;
  bool enabled_, shown_ = false;
  std::chrono::steady_clock::time_point start_, last_;
};

std::unique_ptr<hrom::ThrustController> make_controller(const std::string& name, const hrom::Config& cfg) {
  if (name == "none") return std::make_unique<hrom::NoThrust>();
  if (name == "pd") return std::make_unique<hrom::PdThrust>(cfg.model, cfg.pd);
  throw BadInput("--controller: '" + name + "' is not one of none, pd");
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"hrom-walk: thrust-assisted trot of the Husky Carbon reduced-order model on a narrow path.\n"
               "Writes the walk as CSV (SI units, radians) and, with --summary, one JSON line of metrics."};
  std::string config_path, controller_name = "pd", output = "walk.csv";
  std::vector<std::string> sets;
  double duration = 3.5, rate = 200.0;
  bool summary = false, quiet = false;
  app.add_option("--config", config_path, "YAML parameter file (default: the shipped config/husky_carbon.yaml)");
  app.add_option("--set", sets, "Override any config key, KEY=VALUE (repeatable), e.g. --set terrain.width=0.05")
      ->type_size(1)
      ->allow_extra_args(false);
  app.add_option("--controller", controller_name, "Thrust controller: none | pd")->capture_default_str();
  app.add_option("--duration", duration, "Walk duration [s] (default: the config's sim.duration, 3.5)");
  app.add_option("--output,-o", output, "CSV file, '-' for stdout")->capture_default_str();
  app.add_option("--rate", rate, "CSV rows per second [Hz] (default: the config's sim.output_rate, 200)");
  app.add_flag("--summary", summary, "Print one JSON line of metrics (stdout, or stderr when the CSV goes to stdout)");
  app.add_flag("--quiet,-q", quiet, "No messages on stderr except errors");
  app.set_version_flag("--version", std::string("hrom-walk ") + HROM_VERSION);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    std::cerr << "hrom-walk: error: " << e.what() << "\nRun with --help for usage.\n";
    return kExitBadInput;
  }

  hrom::Config cfg;
  std::unique_ptr<hrom::ThrustController> controller;
  std::string duration_set, rate_set;  // the overrides --duration and --rate became
  try {
    if (config_path.empty()) config_path = hrom::default_config_path();
    // --duration and --rate, when given, are the first overrides (so a --set of the same key
    // wins), in exact round-trip text, and errors about them name the option.
    std::vector<std::string> overrides;
    if (app.count("--duration")) {
      duration_set = "--set sim.duration=" + hrom::format_double(duration);
      overrides.push_back(duration_set.substr(6));
    }
    if (app.count("--rate")) {
      rate_set = "--set sim.output_rate=" + hrom::format_double(rate);
      overrides.push_back(rate_set.substr(6));
    }
    overrides.insert(overrides.end(), sets.begin(), sets.end());
    cfg = hrom::load_config(config_path, overrides);
    controller = make_controller(controller_name, cfg);
    (void)hrom::make_gait(cfg);  // reachability of the whole gait, before anything is written
    hrom::AtomicFile::check_writable(output);
  } catch (const hrom::ConfigError& e) {
    std::string msg = e.what();
    for (const auto& [set, option] : {std::pair{duration_set, std::string("--duration")}, std::pair{rate_set, std::string("--rate")}})
      if (!set.empty() && msg.rfind(set + ":", 0) == 0)
        msg = option + " " + set.substr(set.find('=') + 1) + " (" + set.substr(6, set.find('=') - 6) + ")" +
              msg.substr(set.size());
    std::cerr << "hrom-walk: error: " << msg << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "hrom-walk: error: " << e.what() << "\n";
    return kExitBadInput;
  }

  try {
    hrom::AtomicFile csv(output);
    std::ostream& os = csv.stream();
    const hrom::CsvFormatter fmt;
    os << fmt.header(hrom::walk_csv_columns()) << '\n';
    std::vector<double> values;
    std::string line;
    Progress progress(cfg.sim.duration, !quiet && isatty(STDERR_FILENO));
    const hrom::WalkResult r = hrom::run_walk(cfg, *controller, [&](const hrom::WalkSample& s) {
      hrom::walk_csv_values(s, values);
      fmt.row(line, values.data(), values.size());
      os << line << '\n';
      progress.update(s.t);
    });
    progress.finish();
    csv.commit();
    if (summary) (output == "-" ? std::cerr : std::cout) << hrom::walk_summary(r, controller->name()).str() << std::endl;
    if (r.fell) {
      std::cerr << "hrom-walk: fell at t = " << r.fall_time_s << " s: " << r.fall_message << " (CSV up to the fall in "
                << output << ")\n";
      return kExitFell;
    }
    if (!quiet)
      std::cerr << "hrom-walk: " << controller->name() << ": walked " << r.distance_m << " m in " << r.duration_s
                << " s, max |roll| " << r.max_abs_roll_deg << " deg, peak EDF force " << r.thrust_max_N << " N, "
                << r.realtime_factor << "x real time" << (output == "-" ? "" : ", wrote " + output) << "\n";
    return kExitOk;
  } catch (const std::exception& e) {
    std::cerr << "hrom-walk: error: " << e.what() << "\n";
    return kExitFailure;
  }
}
