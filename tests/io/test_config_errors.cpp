// Bad config inputs: each must fail with a ConfigError naming the key, the source
// and what is allowed.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "hrom/io/config.hpp"

using namespace hrom;

namespace {

struct BadInput {
  std::string yaml;              ///< config text ("" when the override is the bad part)
  std::vector<std::string> set;  ///< overrides
  std::string key;               ///< expected ConfigError::key()
  std::string message;           ///< expected substring of what()
};

/// The source the message must start with: the last override if any, else the text.
std::string expected_source(const BadInput& b) { return b.set.empty() ? "<string>: " : "--set " + b.set.back() + ": "; }

// clang-format off
const std::vector<BadInput> kBadInputs = {
  // wrong type, shape or length
  {"body: {mass: abc}", {}, "body.mass", "key 'body.mass': 'abc' is not allowed: must be a number [kg]"},
  {"body: {mass: [1, 2]}", {}, "body.mass", "[1, 2] is not allowed: must be a number [kg]"},
  {"body: 5", {}, "body", "key 'body': 5 is not allowed: must be a section: a map of body.mass, body.inertia, body.gravity"},
  {"ground: {stiffness: {a: 1}}", {}, "ground.stiffness", "a map is not allowed: must be a number [N/m]"},
  {"", {"body.mass="}, "body.mass", "an empty value is not allowed: must be a number [kg]"},
  {"body: {inertia: [1, 2]}", {}, "body.inertia", "must be a list of 3 diagonal values or a 3x3 list of numbers [kg m^2]"},
  {"gait: {swing_forward: [0, 1]}", {}, "gait.swing_forward", "[0, 1] is not allowed: must be a list of 7 numbers [-]"},
  {"", {"thrusters.spin=[1, -1, 1]"}, "thrusters.spin", "must be a list of 4 numbers, each +1 or -1 [-]"},
  {"init: {legs: [[0, 0, 0.47]]}", {}, "init.legs", "must be a list of 4 lists of 3 numbers (FR, HR, FL, HL) [rad, rad, m]"},
  {"", {"thrusters.positions=[[0.2,-0.1,0],[0.2,0.1],[0,0,0],[0,0,0]]"}, "thrusters.positions",
   "key 'thrusters.positions': [1] = [0.2, 0.1] is not allowed: must be a list of 3 numbers [m]"},
  {"legs: {hip_positions: [[0,0,0],[0,0,0],[0,x,0],[0,0,0]]}", {}, "legs.hip_positions", "[2][1] = 'x' is not allowed: must be a number [m]"},
  {"", {"terrain.type=grass"}, "terrain.type", "'grass' is not allowed: must be one of flat, beam, none"},
  {"[1, 2]", {}, "", "the config must be a map of sections (body, legs, ground"},
  // NaN and Inf
  {"", {"body.mass=.nan"}, "body.mass", ".nan is not allowed: must be a finite number [kg]"},
  {"sim: {dt: .inf}", {}, "sim.dt", ".inf is not allowed: must be a finite number [s]"},
  {"", {"init.position=[0, 0, nan]"}, "init.position", "[2] = nan is not allowed: must be a finite number [m]"},
  {"", {"ground.damping=1e999"}, "ground.damping", "1e999 is not allowed: must be a finite number [N s/m]"},
  // ranges of single keys
  {"body: {mass: 0}", {}, "body.mass", "0 is not allowed: must be > 0 [kg]"},
  {"body: {inertia: [0.1, -0.1, 0.1]}", {}, "body.inertia", "[1][1] = -0.1 is not allowed: must be > 0 (a diagonal entry) [kg m^2]"},
  {"body: {inertia: [[1, 0.1, 0], [0.2, 1, 0], [0, 0, 1]]}", {}, "body.inertia", "must be symmetric (entry [0][1] = 0.1 but [1][0] = 0.2) [kg m^2]"},
  {"body: {inertia: [[1, 2, 0], [2, 1, 0], [0, 0, 1]]}", {}, "body.inertia", "[[1, 2, 0], [2, 1, 0], [0, 0, 1]] is not allowed: must be positive definite (its eigenvalues are ["},
  {"", {"body.gravity=-9.81"}, "body.gravity", "-9.81 is not allowed: must be >= 0 [m/s^2]"},
  {"", {"ground.stiffness=-5"}, "ground.stiffness", "--set ground.stiffness=-5: key 'ground.stiffness': -5 is not allowed: must be >= 0 [N/m]"},
  {"ground: {damping: -1}", {}, "ground.damping", "-1 is not allowed: must be >= 0 [N s/m]"},
  {"", {"ground.mu_coulomb=-0.1"}, "ground.mu_coulomb", "-0.1 is not allowed: must be >= 0 [-]"},
  {"", {"ground.mu_viscous=-1"}, "ground.mu_viscous", "must be >= 0 [N s/m]"},
  {"", {"ground.stribeck_velocity=0"}, "ground.stribeck_velocity", "0 is not allowed: must be > 0 [m/s]"},
  {"", {"ground.smoothing=-0.01"}, "ground.smoothing", "-0.01 is not allowed: must be > 0 [m/s]"},
  {"terrain: {type: flat, width: 0}", {}, "terrain.width", "0 is not allowed: must be > 0 [m]"},
  {"", {"thrusters.max_force=-1"}, "thrusters.max_force", "-1 is not allowed: must be >= 0 [N]"},
  {"", {"thrusters.torque_coefficient=-0.01"}, "thrusters.torque_coefficient", "must be >= 0 [N m/N]"},
  {"", {"thrusters.spin=[1, -1, 0.5, 1]"}, "thrusters.spin", "[2] = 0.5 is not allowed: must be +1 or -1 [-]"},
  {"", {"legs.length_min=0"}, "legs.length_min", "0 is not allowed: must be > 0 [m]"},
  {"", {"legs.phi_max=2"}, "legs.phi_max", "2 is not allowed: must be in (0, pi/2 = 1.5707963267948966] [rad]"},
  {"", {"legs.gamma_max=0"}, "legs.gamma_max", "must be in (0, pi/2 = 1.5707963267948966] [rad]"},
  {"", {"sim.dt=0"}, "sim.dt", "0 is not allowed: must be > 0 [s]"},
  {"", {"sim.dt=5e-55"}, "sim.dt", ">= sim.duration / 1e10 = 3.5e-10 s (at most 1e10 RK4 steps)"},
  {"", {"sim.duration=-1"}, "sim.duration", "must be > 0 [s]"},
  {"", {"sim.control_rate=0"}, "sim.control_rate", "must be > 0 [Hz]"},
  {"", {"sim.output_rate=0"}, "sim.output_rate", "must be > 0 [Hz]"},
  {"", {"gait.velocity=-0.1"}, "gait.velocity", "must be >= 0 [m/s]"},
  {"", {"gait.swing_time=0"}, "gait.swing_time", "must be > 0 [s]"},
  {"", {"gait.pause_time=-0.1"}, "gait.pause_time", "must be >= 0 [s]"},
  {"", {"gait.step_height=-0.01"}, "gait.step_height", "must be >= 0 [m]"},
  {"", {"gait.lateral_clearance=-0.01"}, "gait.lateral_clearance", "must be >= 0 [m]"},
  {"", {"gait.stance_width=-0.01"}, "gait.stance_width", "must be >= 0 [m]"},
  {"", {"joints.kp=-1"}, "joints.kp", "must be >= 0 [1/s^2]"},
  {"", {"joints.kd=-1"}, "joints.kd", "must be >= 0 [1/s]"},
  {"", {"pd.kp=[1, -1, 1]"}, "pd.kp", "[1] = -1 is not allowed: must be >= 0 [N m/rad]"},
  {"", {"pd.kd=[1, 1, -0.5]"}, "pd.kd", "[2] = -0.5 is not allowed: must be >= 0 [N m s/rad]"},
  {"", {"pd.lift_share=1.5"}, "pd.lift_share", "1.5 is not allowed: must be in [0, 1] [-]"},
  {"", {"fall.min_height=0"}, "fall.min_height", "must be > 0 [m]"},
  {"", {"fall.max_roll=1.5707963267948966"}, "fall.max_roll", "must be in (0, pi/2 = 1.5707963267948966) [rad]"},
  {"", {"fall.max_pitch=0"}, "fall.max_pitch", "must be in (0, pi/2 = 1.5707963267948966) [rad]"},
  // rules between keys: the key set last is named
  {"ground: {mu_static: 0.4}", {}, "ground.mu_static", "0.4 is not allowed: must be >= ground.mu_coulomb = 0.5 [-]"},
  {"", {"ground.mu_coulomb=0.7"}, "ground.mu_coulomb", "0.7 is not allowed: must be <= ground.mu_static = 0.6 [-]"},
  {"", {"legs.nominal_length=0.7"}, "legs.nominal_length", "0.7 is not allowed: must be in [legs.length_min, legs.length_max] = [0.2, 0.6] [m]"},
  {"", {"legs.length_min=0.7"}, "legs.length_min", "0.7 is not allowed: must be < legs.length_max = 0.6 [m]"},
  {"", {"legs.length_max=0.4"}, "legs.length_max", "0.4 is not allowed: must be >= legs.nominal_length = 0.47 [m]"},
  {"", {"sim.dt=0.01"}, "sim.dt", "0.01 is not allowed: must be <= 0.00088 = 0.2 min(sqrt(m/(4k)), m/(4d)) with body.mass m = 4.4 kg"},
  {"", {"ground.stiffness=1e9"}, "ground.stiffness", "1000000000 is not allowed: must be <= 4.4e+06 for sim.dt = 0.0001 s and body.mass = 4.4 kg"},
  {"", {"ground.damping=5000"}, "ground.damping", "must be <= 2200 for sim.dt = 0.0001 s and body.mass = 4.4 kg"},
  {"", {"sim.control_rate=20000"}, "sim.control_rate", "20000 is not allowed: must be <= 1/sim.dt = 10000"},
  {"", {"sim.output_rate=1e5"}, "sim.output_rate", "100000 is not allowed: must be <= 1/sim.dt = 10000"},
  {"sim: {control_rate: 5000}", {"sim.dt=0.0005"}, "sim.dt", "0.0005 is not allowed: must be <= 1/sim.control_rate = 0.0002"},
  {"sim: {control_rate: 5000, dt: 0.0005}", {}, "sim.control_rate", "5000 is not allowed: must be <= 1/sim.dt = 2000"},
  // Ipopt option maps: names and values checked against Ipopt's own registry
  {"", {"mpc.ipopt.mu_int=0.001"}, "mpc.ipopt.mu_int", "key 'mpc.ipopt.mu_int': Ipopt has no option 'mu_int' (did you mean 'mu_init'?)"},
  {"ocp: {ipopt: {nonsense_option_name: 1}}", {}, "ocp.ipopt.nonsense_option_name", "key 'ocp.ipopt.nonsense_option_name': Ipopt has no option 'nonsense_option_name'"},
  {"", {"mpc.ipopt.mu_init=-1"}, "mpc.ipopt.mu_init", "key 'mpc.ipopt.mu_init': -1 is not allowed: must be a number > 0 (Ipopt's mu_init)"},
  {"", {"mpc.ipopt.mu_init=small"}, "mpc.ipopt.mu_init", "'small' is not allowed: must be a number > 0 (Ipopt's mu_init)"},
  {"", {"ocp.ipopt.print_level=2.5"}, "ocp.ipopt.print_level", "2.5 is not allowed: must be an integer in [0, 12] (Ipopt's print_level)"},
  {"", {"mpc.ipopt.mu_strategy=fast"}, "mpc.ipopt.mu_strategy", "'fast' is not allowed: must be one of monotone, adaptive (Ipopt's mu_strategy)"},
  {"", {"mpc.ipopt.tol=0.001"}, "mpc.ipopt.tol", "key 'mpc.ipopt.tol': Ipopt's tol is set by mpc.tolerance; use that key"},
  {"", {"mpc.ipopt.max_cpu_time=1"}, "mpc.ipopt.max_cpu_time", "Ipopt's max_cpu_time is set by mpc.max_solve_time; use that key"},
  {"ocp: {ipopt: {hessian_approximation: exact}}", {}, "ocp.ipopt.hessian_approximation", "Ipopt's hessian_approximation is set by ocp.hessian"},
  {"", {"ocp.ipopt.max_iter=5"}, "ocp.ipopt.max_iter", "Ipopt's max_iter is set by ocp.max_iterations"},
  {"mpc: {ipopt: [mu_init, 1]}", {}, "mpc.ipopt", "key 'mpc.ipopt': ['mu_init', 1] is not allowed: must be a map of Ipopt option names to values"},
  {"mpc: {ipopt: {mu_init: [1, 2]}}", {}, "mpc.ipopt.mu_init", "[1, 2] is not allowed: must be a number > 0 (Ipopt's mu_init)"},
  {"mpc: {ipopt: {mu_init: .nan}}", {}, "mpc.ipopt.mu_init", ".nan is not allowed: must be a number > 0"},
  {"mpc:\n  ipopt:\n    print_level: 1\n    print_level: 2\n", {}, "mpc.ipopt.print_level", "<string>: key 'mpc.ipopt.print_level' is given twice"},
  {"", {"mpc.solver=mumps"}, "mpc.solver", "'mumps' is not allowed: must be one of ipopt, interior_point"},
  {"", {"mpc.hessian=limited_memory"}, "mpc.hessian", "limited_memory is not allowed: must be exact, gauss_newton or auto with mpc.solver interior_point"},
  {"", {"ocp.hessian=limited_memory", "ocp.solver=interior_point"}, "ocp.solver", "interior_point is not allowed: must be ipopt with ocp.hessian limited_memory"},
  {"", {"ocp.solver=interior_point", "ocp.legs=free"}, "ocp.legs", "free is not allowed: must be scripted with ocp.solver interior_point"},
  {"", {"ocp.legs=free", "ocp.solver=interior_point"}, "ocp.solver", "interior_point is not allowed: must be ipopt with ocp.legs free (the whole-body plan runs on Ipopt)"},
  // a choice or a number
  {"", {"mpc.latency=soon"}, "mpc.latency", "'soon' is not allowed: must be one of none, measured, or a number [s]"},
  {"", {"mpc.latency=-0.01"}, "mpc.latency", "-0.01 is not allowed: must be >= 0 [s]"},
  {"", {"mpc.latency=[1]"}, "mpc.latency", "must be one of none, measured, or a number"},
  {"", {"mpc.deadline=-1"}, "mpc.deadline", "-1 is not allowed: must be >= 0 [s]"},
  // unknown keys and bad overrides
  {"ground: {stifness: 1}", {}, "ground.stifness", "unknown key 'ground.stifness' (did you mean 'ground.stiffness'?)"},
  {"", {"terrain.widht=0.2"}, "terrain.widht", "unknown key 'terrain.widht' (did you mean 'terrain.width'?)"},
  {"grund: {damping: 1}", {}, "grund.damping", "(did you mean 'ground.damping'?)"},
  {"", {"stiffness=1"}, "stiffness", "(did you mean 'ground.stiffness'?)"},
  {"zzzzzzzz: 1", {}, "zzzzzzzz", "unknown key 'zzzzzzzz' (the sections are body, legs, ground"},
  {"", {"sim.dt"}, "", "--set sim.dt: expected key=value"},
  {"", {"=5"}, "", "--set =5: the key before '=' is empty"},
  {"", {"ground.stiffness=[1, 2"}, "ground.stiffness", "--set ground.stiffness=[1, 2: YAML syntax error in the value"},
  {"ground:\n  stiffness: 1\n  stiffness: 2\n", {}, "ground.stiffness", "key 'ground.stiffness' is given twice"},
  {"ground:\n  stiffness: [1, 2\n", {}, "", "<string>: YAML syntax error at line 3, column 1"},
};
// clang-format on

}  // namespace

TEST_CASE("bad inputs fail with the key, the source and what is allowed") {
  REQUIRE(kBadInputs.size() >= 25);
  for (const BadInput& b : kBadInputs) {
    INFO("yaml: " << b.yaml);
    for (const auto& s : b.set) INFO("--set " << s);
    bool threw = false;
    try {
      load_config_from_string(b.yaml, b.set);
    } catch (const ConfigError& e) {
      threw = true;
      const std::string what = e.what();
      INFO("what(): " << what);
      CHECK(e.key() == b.key);
      CHECK(what.rfind(expected_source(b), 0) == 0);
      CHECK(what.find(b.message) != std::string::npos);
    }
    CHECK(threw);
  }
}

TEST_CASE("the error message format is exactly <source>: key '<k>': <v> is not allowed: must be <rule> [<unit>]") {
  CHECK_THROWS_WITH(load_config_from_string("", {"ground.stiffness=-5"}),
                    "--set ground.stiffness=-5: key 'ground.stiffness': -5 is not allowed: must be >= 0 [N/m]");
  CHECK_THROWS_WITH(load_config_from_string("ground: {stifness: 1}", {}, "my.yaml"),
                    "my.yaml: unknown key 'ground.stifness' (did you mean 'ground.stiffness'?)");
}

TEST_CASE("a rule between keys names the key the user set last, with its source") {
  // The file's mu_static is fine against the default mu_coulomb; the override breaks it.
  CHECK_THROWS_WITH(load_config_from_string("ground: {mu_static: 0.55}", {"ground.mu_coulomb=0.58"}),
                    "--set ground.mu_coulomb=0.58: key 'ground.mu_coulomb': 0.58 is not allowed: must be <= "
                    "ground.mu_static = 0.55 [-]");
  // Set later by an override, mu_static is the one named.
  CHECK_THROWS_WITH(load_config_from_string("ground: {mu_coulomb: 0.58}", {"ground.mu_static=0.55"}),
                    Catch::StartsWith("--set ground.mu_static=0.55: key 'ground.mu_static'"));
  // An error in a later override is named even when an earlier one is fine.
  CHECK_THROWS_WITH(load_config_from_string("", {"sim.dt=2e-4", "sim.output_rate=1e6"}),
                    Catch::StartsWith("--set sim.output_rate=1e6: key 'sim.output_rate'"));
}

TEST_CASE("file errors name the path and the reason") {
  CHECK_THROWS_WITH(load_config("/nonexistent/hrom.yaml"),
                    "/nonexistent/hrom.yaml: cannot read the config file: No such file or directory");
  CHECK_THROWS_WITH(load_config("/tmp"), "/tmp: cannot read the config file: it is a folder");
  // A file of our own in the temp folder (several test runs may share a build folder).
  const std::string path =
      (std::filesystem::temp_directory_path() / ("hrom_test_io_" + std::to_string(::getpid()) + ".yaml")).string();
  {
    std::ofstream f(path);
    f << "body:\n  mass: 4.4\n  inertia: [1, 2\n";
  }
  try {
    load_config(path);
    FAIL("no error");
  } catch (const ConfigError& e) {
    CHECK(std::string(e.what()).rfind(path + ": YAML syntax error at line 4, column 1", 0) == 0);
    CHECK(e.key().empty());
  }
  {
    std::ofstream f(path);
    f << "body:\n  mass: -4.4\n";
  }
  CHECK_THROWS_WITH(load_config(path), path + ": key 'body.mass': -4.4 is not allowed: must be > 0 [kg]");
  // The file's bad value is named, not the override's: the file gave it first.
  CHECK_THROWS_WITH(load_config(path, {"body.mass=-1"}),
                    path + ": key 'body.mass': -4.4 is not allowed: must be > 0 [kg]");
  std::remove(path.c_str());
}

TEST_CASE("YAML nested past the parser's guard names hrom's depth limit, in a file and in a --set value") {
  const std::string deep = std::string(2500, '[') + std::string(2500, ']');
  CHECK_THROWS_WITH(load_config_from_string("ground: " + deep, {}, "deep.yaml"),
                    Catch::StartsWith("deep.yaml: YAML nested deeper than 32 levels (at line 1, column"));
  // Deeper than hrom's limit but within the parser's: the node graph check says the same limit.
  CHECK_THROWS_WITH(load_config_from_string("ground: " + std::string(40, '[') + std::string(40, ']'), {}, "d.yaml"),
                    Catch::StartsWith("d.yaml: YAML nested deeper than 32 levels"));
  try {
    load_config_from_string("", {"ground.stiffness=" + deep});
    FAIL("a value nested 2500 levels deep was taken");
  } catch (const ConfigError& e) {
    CHECK(e.key() == "ground.stiffness");
    CHECK_THAT(e.what(), Catch::Contains(": YAML nested deeper than 32 levels (at column"));
  }
}

TEST_CASE("a --set value holding several YAML documents is refused, not cut to its first") {
  for (const std::string value : {"0.2\n---\n0.3", "0.2\n...\n---\n0.3", "{stiffness: 1}\n--- {stiffness: 2}"}) {
    INFO("value: " << value);
    try {
      load_config_from_string("", {"terrain.width=" + value});
      FAIL("a value of two documents was taken");
    } catch (const ConfigError& e) {
      CHECK(e.key() == "terrain.width");
      CHECK_THAT(e.what(), Catch::Contains("the value holds more than one YAML document"));
    }
  }
  // One document, with or without its markers, is still a value.
  CHECK(load_config_from_string("", {"terrain.width=--- 0.2"}).model.terrain.width == 0.2);
  CHECK(load_config_from_string("", {"terrain.width=0.2\n..."}).model.terrain.width == 0.2);
}
