// Determinism and threads: walks run at once in several threads give the same CSV,
// byte for byte, as the same walks run one after the other (no global mutable state
// in the walk); Ipopt solves in several threads at once (serialized by the MUMPS lock
// in solve_nlp) each still reach the known answer.
#include <catch2/catch.hpp>

#include <string>
#include <thread>
#include <vector>

#include "collocation/problems.hpp"
#include "hrom/control/pd_thrust.hpp"
#include "hrom/io/config.hpp"
#include "hrom/io/output.hpp"
#include "hrom/io/walk_output.hpp"
#include "hrom/sim/walk.hpp"

namespace {

/// The walk's CSV text, as hrom-walk writes it.
std::string walk_csv(const hrom::Config& cfg) {
  hrom::PdThrust controller(cfg.model, cfg.pd);
  const hrom::CsvFormatter fmt;
  std::string text = fmt.header(hrom::walk_csv_columns()) + "\n", line;
  std::vector<double> values;
  const hrom::WalkResult r = hrom::run_walk(cfg, controller, [&](const hrom::WalkSample& s) {
    hrom::walk_csv_values(s, values);
    fmt.row(line, values.data(), values.size());
    text += line;
    text += '\n';
  });
  text += "# fell " + std::to_string(r.fell) + " distance " + hrom::format_double(r.distance_m) + "\n";
  return text;
}

std::vector<hrom::Config> configs() {
  const std::string path = hrom::default_config_path();
  return {hrom::load_config(path, {"sim.duration=0.6"}),
          hrom::load_config(path, {"sim.duration=0.6", "ground.stiffness=6000", "terrain.width=0.08"}),
          hrom::load_config(path, {"sim.duration=0.6", "pd.lift_share=0.4", "gait.velocity=0.15"}),
          hrom::load_config(path, {"sim.duration=0.6", "terrain.type=flat", "init.euler=[0.1,0,0.05]"})};
}

}  // namespace

TEST_CASE("walks in threads at once give the same CSV bytes as one after the other", "[robustness][threads]") {
  const std::vector<hrom::Config> cfgs = configs();
  std::vector<std::string> serial;
  for (const auto& c : cfgs) serial.push_back(walk_csv(c));
  for (std::size_t i = 1; i < serial.size(); ++i) CHECK(serial[i] != serial[0]);  // four different walks
  REQUIRE(serial[0].size() > 10000);

  // Two walks at once, then all four at once, twice each (different interleavings).
  for (const std::size_t n : {std::size_t(2), cfgs.size()}) {
    for (int round = 0; round < 2; ++round) {
      std::vector<std::string> parallel(n);
      std::vector<std::thread> threads;
      for (std::size_t i = 0; i < n; ++i) threads.emplace_back([&, i] { parallel[i] = walk_csv(cfgs[i]); });
      for (auto& t : threads) t.join();
      for (std::size_t i = 0; i < n; ++i) {
        INFO(n << " threads, round " << round << ", walk " << i);
        CHECK(parallel[i] == serial[i]);
      }
    }
  }
  // The same config in two threads at once.
  std::string a, b;
  std::thread ta([&] { a = walk_csv(cfgs[1]); }), tb([&] { b = walk_csv(cfgs[1]); });
  ta.join();
  tb.join();
  CHECK(a == serial[1]);
  CHECK(b == serial[1]);
}

TEST_CASE("config loading in threads at once gives the same configs", "[robustness][threads]") {
  const std::string path = hrom::default_config_path();
  const std::string want = hrom::config_to_yaml(hrom::load_config(path, {"ground.stiffness=6000"}));
  std::vector<std::string> got(4);
  std::vector<std::thread> threads;
  for (std::size_t i = 0; i < got.size(); ++i)
    threads.emplace_back([&, i] {
      for (int k = 0; k < 20; ++k) got[i] = hrom::config_to_yaml(hrom::load_config(path, {"ground.stiffness=6000"}));
    });
  for (auto& t : threads) t.join();
  for (const auto& g : got) CHECK(g == want);
}

TEST_CASE("Ipopt solves in threads at once (MUMPS lock) reach the known answers", "[robustness][threads][collocation]") {
  using namespace hrom::collocation;
  using namespace hrom::collocation::test;
  const auto block = [] {
    const auto problem = block_move_problem(10);
    return solve(problem, linear_guess(problem, Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 0), 1.0));
  };
  const auto min_time = [] {
    const auto problem = min_time_problem(20);
    return solve(problem, linear_guess(problem, Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 0), 1.0));
  };
  const Solution block_ref = block(), min_time_ref = min_time();
  REQUIRE(block_ref.success());
  REQUIRE(min_time_ref.success());

  // Two of each at once, each thread solving its problem twice in a row.
  constexpr int kThreads = 4;
  std::vector<std::vector<Solution>> sols(kThreads);
  std::vector<std::thread> threads;
  for (int i = 0; i < kThreads; ++i)
    threads.emplace_back([&, i] {
      for (int k = 0; k < 2; ++k) sols[i].push_back(i % 2 == 0 ? block() : min_time());
    });
  for (auto& t : threads) t.join();

  const double tf_discrete = 2.0 / std::sqrt(1.0 - 4.0 / (3.0 * 20 * 20));
  for (int i = 0; i < kThreads; ++i)
    for (const Solution& s : sols[i]) {
      INFO("thread " << i << ": status " << s.status());
      REQUIRE(s.success());
      if (i % 2 == 0) {
        CHECK(s.cost == Approx(12.0).epsilon(1e-7));
        for (int j = 0; j <= 10; ++j) CHECK(s.controls(0, j) == Approx(6.0 - 12.0 * s.times(j)).margin(1e-6));
        // Serialized solves of the same problem are the same computation.
        CHECK(s.iterations() == block_ref.iterations());
        CHECK((s.controls - block_ref.controls).cwiseAbs().maxCoeff() < 1e-9);
      } else {
        CHECK(s.final_time == Approx(tf_discrete).margin(1e-7));
        CHECK(s.iterations() == min_time_ref.iterations());
        CHECK((s.states - min_time_ref.states).cwiseAbs().maxCoeff() < 1e-9);
      }
    }
}
