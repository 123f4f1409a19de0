// Loading configs: the shipped files, partial files, overrides, inertia forms, and
// the dump / reload round trip.
#include <catch2/catch.hpp>

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <set>
#include <vector>
#include <sstream>

#include "hrom/io/config.hpp"
#include "io/comma_locale.hpp"

using namespace hrom;

namespace {

const std::string kConfigDir = HROM_SOURCE_CONFIG_DIR;

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// The name at the start of `s` ([A-Za-z_]+) when a ':' follows it, else "".
std::string name_before_colon(const std::string& s) {
  std::size_t n = 0;
  while (n < s.size() && (std::isalpha(static_cast<unsigned char>(s[n])) || s[n] == '_')) ++n;
  return n > 0 && n < s.size() && s[n] == ':' ? s.substr(0, n) : "";
}

/// Dotted keys of a block-style YAML file like config/husky_carbon.yaml, by its lines:
/// a "name:" with nothing after it (but a comment) opens a section one level deeper
/// than its indent, any other "name: value" is a key of the innermost open section.
std::set<std::string> keys_in_file(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::vector<std::pair<std::size_t, std::string>> open;  // (indent, name) of the open sections
  std::set<std::string> keys;
  while (std::getline(in, line)) {
    const std::size_t indent = line.find_first_not_of(' ');
    if (indent == std::string::npos || line[indent] == '#') continue;
    const std::string name = name_before_colon(line.substr(indent));
    if (name.empty()) continue;
    while (!open.empty() && open.back().first >= indent) open.pop_back();
    std::string rest = line.substr(indent + name.size() + 1);
    const std::size_t hash = rest.find('#');
    if (hash != std::string::npos) rest = rest.substr(0, hash);
    const bool section = rest.find_first_not_of(' ') == std::string::npos;
    std::string dotted;
    for (const auto& level : open) dotted += level.second + ".";
    if (section)
      open.emplace_back(indent, name);
    else
      keys.insert(dotted + name);
  }
  return keys;
}

}  // namespace

TEST_CASE("the schema has exactly the keys of config/husky_carbon.yaml") {
  const std::set<std::string> expected = {
      "body.mass", "body.inertia", "body.gravity",
      "legs.hip_positions", "legs.nominal_length", "legs.length_min", "legs.length_max", "legs.phi_max",
      "legs.gamma_max", "legs.phi_rate_max", "legs.gamma_rate_max", "legs.length_rate_max",
      "ground.stiffness", "ground.damping", "ground.mu_coulomb", "ground.mu_static", "ground.mu_viscous",
      "ground.stribeck_velocity", "ground.smoothing",
      "terrain.type", "terrain.width", "terrain.height", "terrain.depth",
      "thrusters.positions", "thrusters.max_force", "thrusters.torque_coefficient", "thrusters.time_constant",
      "thrusters.max_rate", "thrusters.spin",
      "init.stance", "init.edge_margin", "init.position", "init.euler", "init.velocity", "init.omega", "init.legs",
      "gait.velocity", "gait.swing_time", "gait.pause_time", "gait.step_height", "gait.lateral_clearance",
      "gait.stance_width", "gait.swing_forward", "gait.swing_lateral", "gait.swing_vertical",
      "joints.kp", "joints.kd", "pd.kp", "pd.kd", "pd.lift_share",
      "sim.dt", "sim.duration", "sim.control_rate", "sim.output_rate", "sim.seed",
      "fall.min_height", "fall.max_roll", "fall.max_pitch", "fall.max_unsupported_time", "fall.max_rise",
      "ocp.Q_attitude", "ocp.Q_rate", "ocp.R_wrench", "ocp.R_rate", "ocp.speed_weight", "ocp.force_margin", "ocp.force_budget",
      "ocp.intervals", "ocp.objective", "ocp.legs", "ocp.edge_margin", "ocp.swing_clearance", "ocp.max_height_change", "ocp.max_slip_speed",
      "ocp.stance_lift", "ocp.max_sink", "ocp.joint_acceleration_weight", "ocp.time_weight", "ocp.min_time_tracking_weight", "ocp.max_roll",
      "ocp.max_pitch", "ocp.tf_min_ratio", "ocp.free_tf_min_ratio", "ocp.tf_max_ratio", "ocp.min_time_step", "ocp.smoothing.penetration", "ocp.smoothing.force",
      "ocp.smoothing.edge", "ocp.smoothing.friction", "ocp.solver", "ocp.hessian", "ocp.max_iterations", "ocp.free_max_iterations", "ocp.tolerance",
      "ocp.threads", "mpc.Q_attitude", "mpc.Q_rate", "mpc.R_wrench", "mpc.R_rate", "mpc.horizon", "mpc.intervals", "mpc.period",
      "mpc.plan_start", "mpc.feedback_scale", "mpc.full_range_tilt", "mpc.solver", "mpc.hessian",
      "mpc.max_iterations", "mpc.tolerance",
      "mpc.max_solve_time", "mpc.latency", "mpc.deadline", "mpc.threads", "ocp.ipopt", "mpc.ipopt",
      "disturbance.push.force", "disturbance.push.torque", "disturbance.push.point", "disturbance.push.start",
      "disturbance.push.duration", "disturbance.wind.force", "disturbance.wind.gust_intensity",
      "disturbance.wind.gust_time_constant", "disturbance.noise.attitude", "disturbance.noise.rate",
      "disturbance.noise.position", "disturbance.noise.velocity", "disturbance.noise.attitude_bias",
      "disturbance.noise.rate_bias", "disturbance.noise.position_bias", "disturbance.noise.velocity_bias",
      "disturbance.noise.delay", "disturbance.fault.mode", "disturbance.fault.fan", "disturbance.fault.start",
      "disturbance.fault.force", "disturbance.fault.fraction", "disturbance.fault.known",
      "disturbance.mismatch.mass_scale", "disturbance.mismatch.inertia_scale", "disturbance.mismatch.com_offset",
      "disturbance.mismatch.edf_gain_scale", "disturbance.mismatch.ground_stiffness_scale",
      "disturbance.mismatch.friction_scale"};
  std::set<std::string> schema_keys;
  for (const auto& k : config_keys()) {
    schema_keys.insert(k.key);
    CHECK_FALSE(k.description.empty());
  }
  CHECK(config_keys().size() == expected.size());  // no key listed twice
  CHECK(schema_keys == expected);
  CHECK(keys_in_file(kConfigDir + "/husky_carbon.yaml") == expected);
}

TEST_CASE("the shipped config equals the built-in defaults") {
  const Config c = load_config(kConfigDir + "/husky_carbon.yaml");
  const Config d;
  // Every key, exactly: the dump prints each value in shortest round-trip form.
  CHECK(config_to_yaml(c) == config_to_yaml(d));
  // And a few by hand, in case the dump itself were wrong.
  CHECK(c.model.mass == d.model.mass);
  CHECK(c.model.inertia_B() == d.model.inertia_B());
  CHECK(c.model.gravity_W == d.model.gravity_W);
  CHECK(c.model.hip_B == d.model.hip_B);
  CHECK(c.model.ground.stiffness == d.model.ground.stiffness);
  CHECK(c.model.ground.smoothing == d.model.ground.smoothing);
  CHECK(c.model.terrain.type == d.model.terrain.type);
  CHECK(c.model.thrusters.position_B == d.model.thrusters.position_B);
  CHECK(c.model.thrusters.spin == d.model.thrusters.spin);
  CHECK(c.init.position_W == d.init.position_W);
  CHECK(c.init.legs == d.init.legs);
  CHECK(c.gait.swing_vertical == d.gait.swing_vertical);
  CHECK(c.pd.kd == d.pd.kd);
  CHECK(c.sim.dt == d.sim.dt);
  CHECK(c.fall.max_pitch == d.fall.max_pitch);
}

TEST_CASE("the lab-inertia config loads with its inertia and step") {
  const Config c = load_config(kConfigDir + "/husky_carbon_lab_inertia.yaml");
  CHECK(c.model.inertia_B()(0, 0) == 0.0031);
  CHECK(c.model.inertia_B()(1, 1) == 0.0047);
  CHECK(c.model.inertia_B()(2, 2) == 0.0035);
  CHECK(c.model.inertia_B()(0, 1) == 0.0);
  CHECK(c.sim.dt == 1e-5);
  CHECK(c.model.mass == Config().model.mass);
}

TEST_CASE("a partial config keeps the defaults for every key it leaves out") {
  const Config c = load_config_from_string("ground:\n  stiffness: 6000\nterrain: {type: flat}\ngait:\n");
  Config expected;
  expected.model.ground.stiffness = 6000;
  expected.model.terrain.type = TerrainType::flat;
  CHECK(c.model.ground.stiffness == 6000.0);
  CHECK(config_to_yaml(c) == config_to_yaml(expected));
  CHECK(config_to_yaml(load_config_from_string("")) == config_to_yaml(Config()));
  CHECK(config_to_yaml(load_config_from_string("# only a comment\n")) == config_to_yaml(Config()));
}

TEST_CASE("overrides set scalars, vectors, lists of lists and choices") {
  const Config c = load_config_from_string(
      "", {"ground.stiffness=6000", "pd.kp=[1, 2, 3]", "thrusters.positions=[[0.3,-0.1,0],[-0.3,-0.1,0],[0.3,0.1,0],[-0.3,0.1,0.01]]",
           "terrain.type=flat", "body.gravity=1.62", "gait.swing_forward=[0, 0.1, 0.2, 0.5, 0.8, 0.9, 1]",
           "thrusters.spin=[-1, 1, 1, -1]", " sim.duration = 2"});
  CHECK(c.model.ground.stiffness == 6000.0);
  CHECK(c.pd.kp == Vec3<double>(1, 2, 3));
  CHECK(c.model.thrusters.position_B[0] == Vec3<double>(0.3, -0.1, 0));
  CHECK(c.model.thrusters.position_B[3] == Vec3<double>(-0.3, 0.1, 0.01));
  CHECK(c.model.terrain.type == TerrainType::flat);
  CHECK(c.model.gravity_W == Vec3<double>(0, 0, -1.62));
  CHECK(c.gait.swing_forward[1] == 0.1);
  CHECK(c.model.thrusters.spin == Vec4<double>(-1, 1, 1, -1));
  CHECK(c.sim.duration == 2.0);
}

TEST_CASE("mpc.latency takes none, measured or seconds, and round-trips") {
  CHECK(load_config_from_string("").mpc.latency == MpcLatency::none);
  const Config m = load_config_from_string("", {"mpc.latency=measured"});
  CHECK(m.mpc.latency == MpcLatency::measured);
  const Config f = load_config_from_string("", {"mpc.latency=0.0125"});
  CHECK(f.mpc.latency == MpcLatency::fixed);
  CHECK(f.mpc.latency_s == 0.0125);
  CHECK(load_config_from_string("", {"mpc.latency=0"}).mpc.latency == MpcLatency::none);
  for (const Config* c : {&m, &f}) {
    const Config r = load_config_from_string(config_to_yaml(*c));
    CHECK(r.mpc.latency == c->mpc.latency);
    CHECK(r.mpc.latency_s == c->mpc.latency_s);
  }
  CHECK(config_value_text(f, "mpc.latency") == "0.0125");
  CHECK(config_value_text(m, "mpc.latency") == "measured");
}

TEST_CASE("mpc.solver takes ipopt or interior_point, and round-trips") {
  CHECK(load_config_from_string("").mpc.solver == OcpSolver::interior_point);
  CHECK(load_config_from_string("", {"mpc.solver=ipopt"}).mpc.solver == OcpSolver::ipopt);
  const Config c = load_config_from_string("", {"mpc.solver=interior_point"});
  CHECK(c.mpc.solver == OcpSolver::interior_point);
  CHECK(load_config_from_string(config_to_yaml(c)).mpc.solver == OcpSolver::interior_point);
  CHECK(config_value_text(c, "mpc.solver") == "interior_point");
}

TEST_CASE("a section can be overridden as a map, and dotted keys work inside a file") {
  const Config c = load_config_from_string("ground.damping: 100\n", {"ground={stiffness: 7000, mu_static: 0.7}"});
  CHECK(c.model.ground.damping == 100.0);
  CHECK(c.model.ground.stiffness == 7000.0);
  CHECK(c.model.ground.mu_static == 0.7);
}

TEST_CASE("overrides apply after the file, in order") {
  const std::string file = "ground:\n  stiffness: 5000\n  damping: 200\n";
  const Config c = load_config_from_string(file, {"ground.stiffness=6000", "ground.stiffness=7000"});
  CHECK(c.model.ground.stiffness == 7000.0);
  CHECK(c.model.ground.damping == 200.0);
  // A bad value is refused where it is given, even when an override would replace it.
  CHECK_THROWS_WITH(load_config_from_string("body: {mass: -1}", {"body.mass=3"}),
                    "<string>: key 'body.mass': -1 is not allowed: must be > 0 [kg]");
  CHECK_THROWS_WITH(load_config_from_string("", {"body.mass=-1", "body.mass=3"}),
                    "--set body.mass=-1: key 'body.mass': -1 is not allowed: must be > 0 [kg]");
}

TEST_CASE("inertia as three diagonal values or as a symmetric 3x3 list") {
  const Config diag = load_config_from_string("body: {inertia: [0.1, 0.2, 0.3]}");
  CHECK(diag.model.inertia_B() == Mat3<double>(Vec3<double>(0.1, 0.2, 0.3).asDiagonal()));
  const Config full =
      load_config_from_string("body:\n  inertia: [[0.15, 0.01, 0], [0.01, 0.2, -0.02], [0, -0.02, 0.3]]\n");
  Mat3<double> I;
  I << 0.15, 0.01, 0, 0.01, 0.2, -0.02, 0, -0.02, 0.3;
  CHECK(full.model.inertia_B() == I);
  CHECK((full.model.inertia_inv_B() * I - Mat3<double>::Identity()).norm() < 1e-12);
  // The dump writes the full matrix back and it reloads exactly.
  CHECK(load_config_from_string(config_to_yaml(full)).model.inertia_B() == I);
}

TEST_CASE("config_to_yaml round-trips a changed config exactly") {
  Config c;
  c.model.mass = 13.0 / 3.0;
  c.model.ground.stiffness = 12345.678901234567;
  c.model.terrain.type = TerrainType::none;
  c.init.euler = Vec3<double>(0.1, -0.2, 1e-17);
  c.gait.swing_lateral[3] = 0.7;
  c.model.gravity_W = Vec3<double>(0, 0, 0);
  const Config r = load_config_from_string(config_to_yaml(c));
  CHECK(r.model.mass == c.model.mass);
  CHECK(r.model.ground.stiffness == c.model.ground.stiffness);
  CHECK(r.model.terrain.type == TerrainType::none);
  CHECK(r.init.euler == c.init.euler);
  CHECK(r.gait.swing_lateral[3] == 0.7);
  CHECK(r.model.gravity_W == Vec3<double>(0, 0, 0));
  CHECK(config_to_yaml(r) == config_to_yaml(c));
}

TEST_CASE("max_stable_dt follows 0.2 min(sqrt(m/(4k)), m/(4d))") {
  Model m;  // 4.4 kg, 8000 N/m, 250 N s/m: the damping term binds
  CHECK(max_stable_dt(m) == Approx(0.2 * 4.4 / 1000.0).epsilon(1e-14));
  m.ground.damping = 0.0;
  CHECK(max_stable_dt(m) == Approx(0.2 * std::sqrt(4.4 / 32000.0)).epsilon(1e-14));
  m.ground.stiffness = 0.0;
  CHECK(std::isinf(max_stable_dt(m)));
  // The shipped step is within the limit, and a step just above the limit is refused.
  CHECK(Config().sim.dt <= max_stable_dt(Config().model));
  CHECK_NOTHROW(load_config_from_string("", {"sim.dt=0.0008", "sim.control_rate=1250", "sim.output_rate=250"}));
  CHECK_THROWS_AS(load_config_from_string("", {"sim.dt=0.00089"}), ConfigError);
}

TEST_CASE("validate_config checks a config built in code") {
  Config c;
  CHECK_NOTHROW(validate_config(c));
  c.model.ground.mu_static = 0.1;
  try {
    validate_config(c, "sweep #3");
    FAIL("no error");
  } catch (const ConfigError& e) {
    CHECK(e.key() == "ground.mu_static");
    CHECK(std::string(e.what()) == "sweep #3: key 'ground.mu_static': 0.1 is not allowed: must be >= "
                                   "ground.mu_coulomb = 0.5 [-]");
  }
  c = Config();
  c.init.omega_B(1) = std::nan("");
  CHECK_THROWS_WITH(validate_config(c), Catch::Contains("key 'init.omega': [1] = nan is not allowed: must be a finite number"));
}

TEST_CASE("default_config_path prefers $HROM_CONFIG_DIR, then the source tree") {
  const char* old = std::getenv("HROM_CONFIG_DIR");
  const std::string saved = old ? old : "";
  ::unsetenv("HROM_CONFIG_DIR");
  CHECK(default_config_path() == kConfigDir + "/husky_carbon.yaml");
  // A folder without the file is an error, not a silent fallback.
  ::setenv("HROM_CONFIG_DIR", "/nonexistent-hrom-dir", 1);
  CHECK_THROWS_WITH(default_config_path(), Catch::Contains("HROM_CONFIG_DIR is '/nonexistent-hrom-dir'") &&
                                               Catch::Contains("has no husky_carbon.yaml"));
  // A folder with it wins.
  const std::string dir = std::string(HROM_SOURCE_CONFIG_DIR) + "/.";
  ::setenv("HROM_CONFIG_DIR", dir.c_str(), 1);
  CHECK(default_config_path() == dir + "/husky_carbon.yaml");
  if (old)
    ::setenv("HROM_CONFIG_DIR", saved.c_str(), 1);
  else
    ::unsetenv("HROM_CONFIG_DIR");
  CHECK_FALSE(read_text(default_config_path()).empty());
}

TEST_CASE("the config search puts the installed prefix before the source tree but not for the build tree's programs") {
  const std::string src = "/src/hrom/config", inst = "/opt/hrom/share/hrom/config", build = "/src/hrom/build";
  // A program of the user's own, elsewhere: its own prefix, then the installed files.
  CHECK(config_search_order("/home/u/app/bin/my_app", build, src, inst) ==
        std::vector<std::string>{"/home/u/app/bin/../share/hrom/config", inst, src});
  // hrom's own tests and apps read the tree they were built from.
  CHECK(config_search_order(build + "/apps/hrom-walk", build, src, inst) ==
        std::vector<std::string>{build + "/apps/../share/hrom/config", src, inst});
  // A sibling folder whose name starts like the build folder's is not inside it.
  CHECK(config_search_order("/src/hrom/build-asan/app", build, src, inst).at(1) == inst);
  // Folders not known are left out.
  CHECK(config_search_order("", "", "", inst) == std::vector<std::string>{inst});
  // This test program lives in the build tree.
  const auto dirs = default_config_dirs();
  REQUIRE(dirs.size() >= 2);
  CHECK(dirs[1] == kConfigDir);
}

TEST_CASE("numbers are read and written the same under a decimal-comma locale") {
  const hrom_test::CommaLocaleScope comma;
  const Config c = load_config_from_string("ground: {stiffness: 6000.5}", {"pd.kp=[1.5, 2, 0.25]"});
  CHECK(c.model.ground.stiffness == 6000.5);
  CHECK(c.pd.kp == Vec3<double>(1.5, 2, 0.25));
  CHECK(config_to_yaml(c).find("stiffness: 6000.5  # N/m") != std::string::npos);
  CHECK_THROWS_WITH(load_config_from_string("", {"ground.damping=-0.5"}), Catch::Contains("-0.5 is not allowed"));
}

TEST_CASE("config_value_text gives one key's value") {
  const Config c = load_config_from_string("", {"pd.kp=[40, 20, 0.5]", "terrain.type=none"});
  CHECK(config_value_text(c, "pd.kp") == "[40, 20, 0.5]");
  CHECK(config_value_text(c, "terrain.type") == "none");
  CHECK(config_value_text(c, "body.gravity") == "9.81");
  CHECK(config_value_text(c, "body.inertia") == "[0.029, 0.073, 0.073]");
  CHECK_THROWS_WITH(config_value_text(c, "pd.kpp"), "unknown key 'pd.kpp' (did you mean 'pd.kp'?)");
}

TEST_CASE("ocp.ipopt and mpc.ipopt take Ipopt options, typed by Ipopt's registry") {
  using hrom::solvers::IpoptOption;
  // A file's map, then one entry added and one replaced by --set, each typed as Ipopt
  // registers it: mu_init a number (even written "1"), print_level an integer,
  // mu_strategy a string.
  const Config c = load_config_from_string("mpc: {ipopt: {mu_init: 1, mu_strategy: adaptive}}",
                                           {"mpc.ipopt.print_level=3", "mpc.ipopt.mu_strategy=monotone",
                                            "ocp.ipopt.output_file=plan ipopt.txt"});
  REQUIRE(c.mpc.ipopt.size() == 3);
  CHECK(c.mpc.ipopt.at("mu_init") == IpoptOption(1.0));
  CHECK(c.mpc.ipopt.at("print_level") == IpoptOption(3));
  CHECK(c.mpc.ipopt.at("mu_strategy") == IpoptOption(std::string("monotone")));
  CHECK(c.ocp.ipopt.at("output_file") == IpoptOption(std::string("plan ipopt.txt")));
  CHECK(config_value_text(c, "mpc.ipopt") == "{mu_init: 1, mu_strategy: \"monotone\", print_level: 3}");
  // The map's own key replaces the whole map; {} empties it.
  CHECK(load_config_from_string("", {"mpc.ipopt.mu_init=0.01", "mpc.ipopt={print_level: 2}"}).mpc.ipopt ==
        hrom::solvers::IpoptOptions{{"print_level", 2}});
  CHECK(load_config_from_string("mpc: {ipopt: {mu_init: 0.5}}", {"mpc.ipopt={}"}).mpc.ipopt.empty());
  // The defaults have none.
  CHECK(Config().ocp.ipopt.empty());
  CHECK(Config().mpc.ipopt.empty());
}

TEST_CASE("Ipopt option maps round-trip through config_to_yaml, odd strings included") {
  Config c;
  c.mpc.ipopt = {{"mu_init", 1.0 / 3.0}, {"print_level", 0}, {"linear_solver", std::string("mumps")}};
  c.ocp.ipopt = {{"output_file", std::string("a \"quoted\" name: with\\slash")}};
  const std::string yaml = config_to_yaml(c);
  INFO(yaml);
  const Config r = load_config_from_string(yaml);
  CHECK(r.mpc.ipopt == c.mpc.ipopt);
  CHECK(r.ocp.ipopt == c.ocp.ipopt);
  CHECK(config_to_yaml(r) == yaml);
}

TEST_CASE("validate_config checks Ipopt option maps built in code") {
  Config c;
  c.mpc.ipopt["mu_init"] = 1;  // an int for a number option: Ipopt would refuse it
  CHECK_THROWS_WITH(validate_config(c),
                    "config: key 'mpc.ipopt': mu_init: 1 is not allowed: must be a number > 0 (Ipopt's mu_init)");
  c.mpc.ipopt = {{"mu_init", -1.0}};
  CHECK_THROWS_WITH(validate_config(c), Catch::Contains("mu_init: -1 is not allowed: must be a number > 0"));
  c.mpc.ipopt = {{"no_such_option", 1}};
  CHECK_THROWS_WITH(validate_config(c), Catch::Contains("Ipopt has no option 'no_such_option'"));
  c.mpc.ipopt = {{"max_cpu_time", 1.0}};
  CHECK_THROWS_WITH(validate_config(c), Catch::Contains("Ipopt's max_cpu_time is set by mpc.max_solve_time"));
  c.mpc.ipopt = {{"mu_strategy", std::string("adaptive")}, {"print_level", 5}};
  CHECK_NOTHROW(validate_config(c));
}
