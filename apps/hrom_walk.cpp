// hrom-walk: the 3.5 s narrow-path walk as one command. Thin by design: parse the
// arguments, load the config, run sim/, write the CSV and the summary.
#include <CLI/CLI.hpp>
#include <unistd.h>

#include <chrono>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "hrom/solvers/ipopt/heap.hpp"
#include "hrom/control/optimal_thrust.hpp"
#include "hrom/io/config.hpp"
#include "hrom/io/config_reference.hpp"
#include "hrom/io/controllers.hpp"
#include "hrom/io/csv_writer.hpp"
#include "hrom/io/output.hpp"
#include "hrom/io/walk_output.hpp"
#include "hrom/sim/walk.hpp"

namespace {

// Exit codes (documented in docs/cli.md).
constexpr int kExitOk = 0;
constexpr int kExitFailure = 1;   // could not finish: I/O error, internal error
constexpr int kExitBadInput = 2;  // bad arguments or config; nothing was written
constexpr int kExitFell = 3;      // the robot fell; the CSV holds the walk up to the fall
constexpr int kExitOptimizer = 4; // the optimal controller's plan did not converge; nothing was written

struct BadInput : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Whether paths a and b name one file: the same inode when both exist (hard links
/// too), else the same absolute path once symlinks and '..' are resolved.
bool same_file(const std::string& a, const std::string& b) {
  namespace fs = std::filesystem;
  std::error_code ea, eb;
  if (fs::exists(a, ea) && fs::exists(b, eb)) {
    const bool same = fs::equivalent(a, b, ea);
    return !ea && same;
  }
  const fs::path ca = fs::weakly_canonical(fs::absolute(a, ea), ea);
  const fs::path cb = fs::weakly_canonical(fs::absolute(b, eb), eb);
  return !ea && !eb && ca == cb;
}

/// Throws BadInput when two of the named files are one: an output that is also the
/// config, or two outputs that are one file, would lose one of them. `files` holds
/// (option, path); empty paths and '-' (stdout) are skipped.
void check_distinct_files(const std::vector<std::pair<std::string, std::string>>& files) {
  for (std::size_t i = 0; i < files.size(); ++i)
    for (std::size_t j = i + 1; j < files.size(); ++j) {
      const auto& [opt_a, a] = files[i];
      const auto& [opt_b, b] = files[j];
      // Outputs written directly (/dev/null, a FIFO) may be shared: nothing is renamed there.
      if (a.empty() || b.empty() || a == "-" || b == "-" || !same_file(a, b) ||
          (opt_a != "--config" && hrom::AtomicFile::writes_directly(a)))
        continue;
      throw BadInput(opt_a + " '" + a + "' and " + opt_b + " '" + b +
                     "' are the same file (after links and '..'): give each its own path");
    }
}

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

void check_controller_name(const std::string& name) {
  for (const std::string& known : hrom::controller_names())
    if (name == known) return;
  throw BadInput("--controller: '" + name + "' is not one of none, pd, optimal, mpc");
}

/// What the command line asked for.
struct Options {
  std::string config_path, controller_name = "mpc", output = "walk.csv", plan_path, solves_path, list_keys;
  std::vector<std::string> sets;
  double duration = 3.5, rate = 200.0;
  bool summary = false, quiet = false, check_only = false;
};

void add_options(CLI::App& app, Options& o) {
  app.add_option("--config", o.config_path, "YAML parameter file (default: the shipped config/husky_carbon.yaml)");
  app.add_option("--set", o.sets, "Override any config key, KEY=VALUE (repeatable), e.g. --set terrain.width=0.05")
      ->type_size(1)
      ->allow_extra_args(false);
  app.add_option("--controller", o.controller_name,
                 "Thrust controller: none | pd (the paper's PD wrench) | optimal (one plan for the whole walk) | "
                 "mpc (receding horizon)")
      ->capture_default_str();
  app.add_option("--plan", o.plan_path,
                 "optimal/mpc: write the plan(s) as CSV (knot times, body states, wrench, EDF forces, t_f)");
  app.add_option("--solves", o.solves_path, "optimal/mpc: write one CSV row per Ipopt solve (time, status, "
                                            "iterations, wall time and its parts)");
  app.add_option("--duration", o.duration, "Walk duration [s] (default: the config's sim.duration, 3.5)");
  app.add_option("--output,-o", o.output, "CSV file, '-' for stdout")->capture_default_str();
  app.add_option("--rate", o.rate, "CSV rows per second [Hz] (default: the config's sim.output_rate, 200)");
  app.add_flag("--summary", o.summary,
               "Print one JSON line of metrics (stdout, or stderr when the CSV goes to stdout)");
  app.add_flag("--quiet,-q", o.quiet, "No messages on stderr except errors");
  app.add_flag("--check", o.check_only,
               "Check the arguments, the config and the output paths as a run would, then exit (0 valid, "
               "2 not) without running or writing anything");
  app.add_option("--list-keys", o.list_keys,
                 "Print every config key (unit, value in the loaded config, what is allowed, meaning) and exit: "
                 "text, or markdown (the page docs/config.md is)")
      ->expected(0, 1)
      ->default_str("text")
      ->check(CLI::IsMember({"text", "markdown"}));
  app.set_version_flag("--version", std::string("hrom-walk ") + HROM_VERSION);
}

/// The config of the run: the file, then --duration and --rate as the first overrides (so
/// that a --set of the same key wins), then the --set values; and every check a run would
/// make before writing anything (controller name, gait reach, output paths). Returns
/// kExitOk, a --list-keys exit code (then `listed` is true), or kExitBadInput with the
/// message on stderr.
int load_and_check(const CLI::App& app, Options& o, hrom::Config& cfg, bool& listed) {
  std::string duration_set, rate_set;  // the overrides --duration and --rate became
  try {
    if (app.count("--config") && o.config_path.empty())
      throw BadInput("--config '': empty path (leave --config out for the default config)");
    if (o.config_path.empty()) o.config_path = hrom::default_config_path();
    // In exact round-trip text, so that errors about them can name the option.
    std::vector<std::string> overrides;
    if (app.count("--duration")) {
      duration_set = "--set sim.duration=" + hrom::format_double(o.duration);
      overrides.push_back(duration_set.substr(6));
    }
    if (app.count("--rate")) {
      rate_set = "--set sim.output_rate=" + hrom::format_double(o.rate);
      overrides.push_back(rate_set.substr(6));
    }
    overrides.insert(overrides.end(), o.sets.begin(), o.sets.end());
    cfg = hrom::load_config(o.config_path, overrides);
    if (app.count("--list-keys")) {
      listed = true;
      // The values shown are the loaded config's: the shipped defaults unless --config/--set say otherwise.
      const std::string source = (app.count("--config") ? o.config_path : std::string("config/husky_carbon.yaml")) +
                                 (overrides.empty() ? "" : " with the command line's overrides");
      std::cout << (o.list_keys == "markdown" ? hrom::config_reference_markdown(cfg, source)
                                              : hrom::config_reference_text(cfg));
      return std::cout.flush() ? kExitOk : kExitFailure;
    }
    check_controller_name(o.controller_name);
    if ((!o.plan_path.empty() || !o.solves_path.empty()) && o.controller_name != "optimal" &&
        o.controller_name != "mpc")
      throw BadInput(std::string(o.plan_path.empty() ? "--solves" : "--plan") +
                     " needs --controller optimal or mpc (got '" + o.controller_name + "')");
    (void)hrom::make_gait(cfg);  // reachability of the whole gait, before anything is written
    check_distinct_files(
        {{"--config", o.config_path}, {"--output", o.output}, {"--plan", o.plan_path}, {"--solves", o.solves_path}});
    hrom::AtomicFile::check_writable(o.output);
    for (const std::string* p : {&o.plan_path, &o.solves_path})
      if (!p->empty()) {
        if (*p == "-" && o.output == "-") throw BadInput("--plan/--solves and --output cannot all be stdout ('-')");
        hrom::AtomicFile::check_writable(*p);
      }
  } catch (const hrom::ConfigError& e) {
    std::string msg = e.what();
    for (const auto& [set, option] :
         {std::pair{duration_set, std::string("--duration")}, std::pair{rate_set, std::string("--rate")}})
      if (!set.empty() && msg.rfind(set + ":", 0) == 0)
        msg = option + " " + set.substr(set.find('=') + 1) + " (" + set.substr(6, set.find('=') - 6) + ")" +
              msg.substr(set.size());
    std::cerr << "hrom-walk: error: " << msg << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "hrom-walk: error: " << e.what() << "\n";
    return kExitBadInput;
  }
  return kExitOk;
}

/// The plan and solves side files of an optimal or mpc run, complete but not yet renamed
/// into place (null where not asked for).
struct SideFiles {
  std::unique_ptr<hrom::AtomicFile> plan, solves;
};

SideFiles write_side_files(const Options& o, const hrom::NamedController& choice, const hrom::CsvFormatter& fmt) {
  SideFiles files;
  if (!o.plan_path.empty()) {
    files.plan = std::make_unique<hrom::AtomicFile>(o.plan_path);
    const hrom::collocation::Solution* joints = choice.optimal ? choice.optimal->whole_body_plan() : nullptr;
    files.plan->stream() << fmt.header(hrom::plan_csv_columns(joints != nullptr)) << '\n';
    if (choice.optimal)
      hrom::write_plan_rows(files.plan->stream(), fmt, 0, choice.optimal->plan(), choice.optimal->plan_forces(),
                            joints);
    if (choice.mpc)
      for (std::size_t k = 0; k < choice.mpc->plans().size(); ++k)
        hrom::write_plan_rows(files.plan->stream(), fmt, static_cast<int>(k), choice.mpc->plans()[k],
                              choice.mpc->plan_forces(choice.mpc->plans()[k]));
  }
  if (!o.solves_path.empty()) {
    files.solves = std::make_unique<hrom::AtomicFile>(o.solves_path);
    files.solves->stream() << fmt.header(hrom::solves_csv_columns()) << '\n';
    hrom::write_solve_rows(files.solves->stream(), fmt,
                           choice.optimal ? choice.optimal->solves() : choice.mpc->solves());
  }
  return files;
}

/// The one-line report on stderr after a walk that did not fall.
void report_walk(const Options& o, const std::string& controller, const hrom::WalkResult& r,
                 const std::optional<hrom::OptimizerReport>& report) {
  std::cerr << "hrom-walk: " << controller << ": walked " << r.distance_m << " m in " << r.duration_s
            << " s, max |roll| " << r.max_abs_roll_deg << " deg, peak EDF force " << r.thrust_max_N << " N, "
            << r.realtime_factor << "x real time" << (o.output == "-" ? "" : ", wrote " + o.output) << "\n";
  if (report)
    std::cerr << "hrom-walk: " << report->solve_count << " solve(s), " << report->solve_status << ", median "
              << report->solve_ms_median << " ms, max " << report->solve_ms_max << " ms, " << report->fallback_count
              << " fallback(s) to PD"
              << (report->deadline_misses ? ", " + std::to_string(report->deadline_misses) + " past mpc.deadline"
                                          : "")
              << "\n";
}

/// Runs the walk of walk_cfg under the chosen controller and writes the CSV, the side
/// files and the summary, every file renamed into place only once all are complete.
/// Returns kExitOk, kExitFell or (on an error, with the message on stderr) kExitFailure.
int walk_and_write(const Options& o, const hrom::Config& walk_cfg, hrom::NamedController& choice, bool show_progress) {
  hrom::ThrustController& controller = *choice.controller;
  try {
    hrom::AtomicFile csv(o.output);
    std::ostream& os = csv.stream();
    const hrom::CsvFormatter fmt;
    const hrom::DisturbanceOptions& dist = walk_cfg.disturbance;
    const std::vector<std::string> columns = hrom::walk_csv_columns(dist);
    os << fmt.header(columns) << '\n';
    std::vector<double> values;
    // The rows' text is made on a thread of its own, beside the walk (io/csv_writer.hpp).
    hrom::CsvRowWriter rows(os, fmt, columns.size());
    Progress progress(walk_cfg.sim.duration, show_progress);
    if (choice.mpc) choice.mpc->on_solve = [&](const hrom::SolveRecord& r) { progress.update(r.t); };
    const hrom::WalkResult r = hrom::run_walk(walk_cfg, controller, [&](const hrom::WalkSample& s) {
      hrom::walk_csv_values(s, dist, values);
      rows.push(values.data());
      progress.update(s.t);
    });
    rows.finish();
    progress.finish();
    std::optional<hrom::OptimizerReport> report;
    if (choice.optimal) report = choice.optimal->report();
    if (choice.mpc) report = choice.mpc->report();
    // The side files are written after the walk; nothing is renamed into place before
    // all of them are complete (commit_together below).
    SideFiles side = write_side_files(o, choice, fmt);
    // The summary goes out first, so that a stdout that cannot take it (a full device,
    // a closed pipe) fails the run before any file is replaced; then every file at once.
    if (o.summary) {
      std::ostream& summary_os = o.output == "-" ? std::cerr : std::cout;
      errno = 0;
      summary_os << hrom::walk_summary(r, controller.name(), report ? &*report : nullptr, dist.names()).str()
                 << std::endl;
      if (!summary_os) {
        const int err = errno;
        throw std::runtime_error(std::string("cannot write the summary to ") +
                                 (o.output == "-" ? "standard error" : "standard output") +
                                 (err ? std::string(": ") + std::strerror(err) : std::string()));
      }
    }
    std::vector<hrom::AtomicFile*> files;
    for (hrom::AtomicFile* f : {side.plan.get(), side.solves.get(), &csv})
      if (f) files.push_back(f);
    hrom::commit_together(files);
    if (r.fell) {
      std::cerr << "hrom-walk: fell at t = " << r.fall_time_s << " s: " << r.fall_message
                << " (CSV up to the fall in " << o.output << ")\n";
      return kExitFell;
    }
    if (!o.quiet) report_walk(o, controller.name(), r, report);
    return kExitOk;
  } catch (const std::exception& e) {
    std::cerr << "hrom-walk: error: " << e.what() << "\n";
    return kExitFailure;
  }
}

}  // namespace

int main(int argc, char** argv) {
  // Ipopt's MUMPS allocates and frees its workspace at every solve; keeping the freed
  // memory spares the MPC walk its page faults (about a third of its time).
  (void)hrom::solvers::retain_freed_memory();
  CLI::App app{"hrom-walk: thrust-assisted trot of the Husky Carbon reduced-order model on a narrow path.\n"
               "Writes the walk as CSV (SI units, radians) and, with --summary, one JSON line of metrics."};
  Options o;
  add_options(app, o);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    std::cerr << "hrom-walk: error: " << e.what() << "\nRun with --help for usage.\n";
    return kExitBadInput;
  }

  hrom::Config cfg;
  bool listed = false;
  if (const int code = load_and_check(app, o, cfg, listed); code != kExitOk || listed) return code;
  if (!o.quiet && o.controller_name == "mpc")
    if (const std::string note = hrom::off_grid_period_note(cfg.mpc); !note.empty())
      std::cerr << "hrom-walk: note: " << note << "\n";
  if (o.check_only) {
    if (!o.quiet) std::cerr << "hrom-walk: the arguments and the config are valid (nothing was run)\n";
    return kExitOk;
  }

  // The optimal controller's plan is solved before anything is written: a plan that does
  // not converge is an error of its own (exit 4), with no output files.
  const bool show_progress = !o.quiet && isatty(STDERR_FILENO);
  hrom::NamedController choice;
  try {
    if (show_progress && o.controller_name == "optimal")
      std::fputs("hrom-walk: solving the optimal plan of the whole walk...\n", stderr);
    choice = hrom::make_named_controller(o.controller_name, cfg);
  } catch (const hrom::PlanNotConverged& e) {
    std::cerr << "hrom-walk: error: " << e.what() << "\n";
    // A sweep records the failed plan as a row (apps/sweep): its solve status and
    // iterations, no walk. No file is written.
    if (o.summary)
      (o.output == "-" ? std::cerr : std::cout) << hrom::plan_failure_summary(o.controller_name, e.report, cfg.disturbance.names()).str()
                                                << std::endl;
    return kExitOptimizer;
  } catch (const std::exception& e) {
    std::cerr << "hrom-walk: error: " << e.what() << "\n";
    return o.controller_name == "optimal" ? kExitOptimizer : kExitFailure;
  }
  // An optimal plan with a free t_f is walked on the gait stretched to it.
  const hrom::Config walk_cfg = choice.optimal ? hrom::stretch_walk(cfg, choice.optimal->final_time()) : cfg;
  if (choice.mpc) choice.mpc->keep_plans = !o.plan_path.empty();
  return walk_and_write(o, walk_cfg, choice, show_progress);
}
