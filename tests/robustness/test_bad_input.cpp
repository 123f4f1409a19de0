// Bad input, end to end: each row runs the real hrom-walk with one bad config file,
// --set value, option or output path and checks the exit code, that the one error
// message names the key (and the value where there is one), and that nothing was
// written: the row's folder (a pre-existing out.csv with known content, the config
// files) is byte-identical afterwards, with no temporary `.<name>.tmp.*` left in it.
// docs/robustness.md ("Bad input and its messages") lists every row.
#include <catch2/catch.hpp>
#include <sys/stat.h>
#include <csignal>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include "support/run_command.hpp"
#include "support/mpc_time_limit.hpp"

using namespace hrom::test;
namespace fs = std::filesystem;

namespace {

const std::string kExe = HROM_WALK_EXE;
constexpr int kBadInput = 2;
constexpr int kFailure = 1;
const std::string kSentinel = "t,base_x\n0,0\n# a CSV of an earlier run: must stay byte-identical\n";

struct Row {
  std::string name;
  /// Files written into the row's folder first: name -> bytes.
  std::vector<std::pair<std::string, std::string>> files;
  /// Shell words after the program name; "{dir}" is the row's folder. Without an
  /// --output of its own the row writes to {dir}/out.csv, which exists beforehand.
  std::string args;
  int exit_code = kBadInput;
  /// Substrings the message must contain: the key (or option) and the value.
  std::vector<std::string> mentions;
  /// Prefix that runs the program as another user (see other_user_prefix()).
  std::string prefix;
  /// chmod applied to paths in the folder after the files are written: name -> mode.
  std::vector<std::pair<std::string, mode_t>> modes;
  /// Links made in the folder after the files: name -> target, symbolic (true) or hard.
  std::vector<std::tuple<std::string, std::string, bool>> links;
};

void write_text(const fs::path& path, const std::string& bytes) {
  fs::create_directories(path.parent_path());
  std::ofstream f(path, std::ios::binary);
  f << bytes;
  if (!f) throw std::runtime_error("cannot write " + path.string());
}

/// The row folder's content: relative path -> "dir" or the file's bytes.
std::map<std::string, std::string> snapshot(const fs::path& dir) {
  std::map<std::string, std::string> s;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    const std::string rel = fs::relative(e.path(), dir).string();
    s[rel] = e.is_directory() ? std::string("<dir>") : read_file(e.path().string());
  }
  return s;
}

std::string replace_all(std::string s, const std::string& from, const std::string& to) {
  for (std::size_t p = s.find(from); p != std::string::npos; p = s.find(from, p + to.size())) s.replace(p, from.size(), to);
  return s;
}

/// A fresh folder for one row of this test process (CTest runs cases in parallel).
fs::path row_dir(const std::string& table, std::size_t index) {
  const fs::path d = fs::path(HROM_TEST_TMP) / (std::to_string(getpid()) + "_" + table + "_" + std::to_string(index));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

void run_rows(const std::string& table, const std::vector<Row>& rows) {
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const Row& row = rows[i];
    const fs::path dir = row_dir(table, i);
    write_text(dir / "out.csv", kSentinel);
    for (const auto& [name, bytes] : row.files) write_text(dir / name, bytes);
    for (const auto& [name, mode] : row.modes) ::chmod((dir / name).c_str(), mode);
    for (const auto& [name, target, symbolic] : row.links) {
      if (symbolic) fs::create_symlink(target, dir / name);
      else fs::create_hard_link(dir / target, dir / name);
    }
    std::string args = replace_all(row.args, "{dir}", dir.string());
    if (args.find("--output") == std::string::npos) args += " --output " + (dir / "out.csv").string();
    const auto before = snapshot(dir);
    const std::string cmd = "cd " + dir.string() + " && " + row.prefix + kExe + " " + args + " 2>&1";
    const CommandResult r = run_command(cmd);
    INFO("row " << i << " '" << row.name << "': hrom-walk " << args << "\n-> exit " << r.exit_code << ": " << r.out);
    CHECK(r.exit_code == row.exit_code);
    for (const std::string& m : row.mentions) CHECK(r.out.find(m) != std::string::npos);
    // One error message, on one line (CLI11's parse errors add a usage hint line).
    std::size_t errors = 0;
    for (std::size_t p = r.out.find("error:"); p != std::string::npos; p = r.out.find("error:", p + 1)) ++errors;
    CHECK(errors == 1);
    CHECK(r.out.find("hrom-walk: error: ") == 0);
    // Nothing written: the folder is as it was (no temporary, the old CSV untouched).
    const auto after = snapshot(dir);
    for (const auto& [rel, content] : after) {
      INFO("left behind or changed: " << rel);
      CHECK(rel.find(".tmp.") == std::string::npos);
      CHECK(before.count(rel) == 1);
    }
    CHECK(after == before);
    CHECK(read_file((dir / "out.csv").string()) == kSentinel);
    fs::permissions(dir, fs::perms::owner_all);
    fs::remove_all(dir);
  }
}

/// The default config with one line changed, as a partial file is enough.
Row file_row(std::string name, std::string yaml, std::vector<std::string> mentions) {
  Row r;
  r.name = std::move(name);
  r.files = {{"bad.yaml", std::move(yaml)}};
  r.args = "--config bad.yaml";
  r.mentions = std::move(mentions);
  r.mentions.insert(r.mentions.begin(), "bad.yaml: ");
  return r;
}

Row args_row(std::string name, std::string args, std::vector<std::string> mentions, int code = kBadInput) {
  Row r;
  r.name = std::move(name);
  r.args = std::move(args);
  r.mentions = std::move(mentions);
  r.exit_code = code;
  return r;
}

/// How to run hrom-walk as a user for whom a file with mode 0444 or a folder with
/// 0555 is really read-only. Not root: nothing. Root (chmod does not stop root):
/// setpriv to nobody, when that works here; otherwise nullopt (the rows are skipped).
std::optional<std::string> other_user_prefix() {
  if (::geteuid() != 0) return std::string();
  const std::string p = "setpriv --reuid=65534 --regid=65534 --clear-groups ";
  // That user must be able to run a short walk here: read the shipped config and write
  // in a world-writable folder of this test tree (a clone in a private 0700 folder,
  // as mktemp -d makes, does not allow it).
  const fs::path probe = row_dir("probe", 0);
  fs::permissions(probe, fs::perms::all);
  const bool ok = run_command(p + kExe + " --quiet --duration 0.001 --output " + (probe / "p.csv").string() +
                              " >/dev/null 2>&1")
                      .exit_code == 0;
  fs::remove_all(probe);
  if (ok) return p;
  return std::nullopt;
}

}  // namespace

TEST_CASE("bad config files: exit 2, the key and value named, nothing written", "[robustness][bad-input]") {
  const std::vector<Row> rows = {
      file_row("YAML syntax error", "body:\n  mass: [1\n", {"YAML syntax error at line 3", "end of sequence"}),
      file_row("tab indentation", "body:\n\tmass: 4\n", {"YAML syntax error at line 2"}),
      file_row("unknown key", "body:\n  mas: 4\n", {"unknown key 'body.mas'", "did you mean 'body.mass'?"}),
      file_row("unknown section", "bodee:\n  mass: 4\n", {"unknown key 'bodee.mass'", "did you mean 'body.mass'?"}),
      file_row("wrong type", "body:\n  mass: heavy\n", {"key 'body.mass'", "'heavy'", "must be a number [kg]"}),
      file_row("hex number", "body:\n  mass: 0x10\n", {"key 'body.mass'", "'0x10'", "must be a number"}),
      file_row("a map for a number", "body:\n  mass: {a: 1}\n", {"key 'body.mass'", "a map", "must be a number"}),
      file_row("wrong length", "pd:\n  kp: [1, 2]\n", {"key 'pd.kp'", "[1, 2]", "a list of 3 numbers"}),
      file_row("wrong length of a 4x3", "init:\n  legs: [[0, 0, 0.47], [0, 0, 0.47], [0, 0, 0.47]]\n",
               {"key 'init.legs'", "a list of 4 lists of 3 numbers"}),
      file_row("section as a scalar", "ground: 5\n", {"key 'ground'", "5 is not allowed", "must be a section"}),
      file_row("mass zero", "body:\n  mass: 0\n", {"key 'body.mass'", "0 is not allowed", "must be > 0 [kg]"}),
      file_row("mass negative", "body:\n  mass: -1\n", {"key 'body.mass'", "-1 is not allowed", "> 0"}),
      file_row("inertia not positive definite", "body:\n  inertia: [[0.03, 0.1, 0], [0.1, 0.07, 0], [0, 0, 0.07]]\n",
               {"key 'body.inertia'", "[[0.03, 0.1, 0], [0.1, 0.07, 0], [0, 0, 0.07]]", "positive definite",
                "eigenvalues"}),
      file_row("inertia not symmetric", "body:\n  inertia: [[0.03, 0.01, 0], [0, 0.07, 0], [0, 0, 0.07]]\n",
               {"key 'body.inertia'", "must be symmetric", "[0][1] = 0.01"}),
      file_row("inertia diagonal negative", "body:\n  inertia: [-0.029, 0.073, 0.073]\n",
               {"key 'body.inertia'", "[0][0] = -0.029", "> 0"}),
      file_row("stiffness negative", "ground:\n  stiffness: -1\n", {"key 'ground.stiffness'", "-1 is not allowed", ">= 0 [N/m]"}),
      file_row("damping negative", "ground:\n  damping: -0.5\n", {"key 'ground.damping'", "-0.5 is not allowed", ">= 0"}),
      file_row("mu_static < mu_coulomb", "ground:\n  mu_static: 0.4\n",
               {"key 'ground.mu_static'", "0.4 is not allowed", ">= ground.mu_coulomb = 0.5"}),
      file_row("stribeck_velocity zero", "ground:\n  stribeck_velocity: 0\n",
               {"key 'ground.stribeck_velocity'", "0 is not allowed", "> 0"}),
      file_row("smoothing negative", "ground:\n  smoothing: -0.01\n", {"key 'ground.smoothing'", "-0.01", "> 0"}),
      file_row("dt zero", "sim:\n  dt: 0\n", {"key 'sim.dt'", "0 is not allowed", "> 0 [s]"}),
      file_row("dt too large for the ground", "sim:\n  dt: 0.002\n",
               {"key 'sim.dt'", "0.002 is not allowed", "<= 0.00088", "ground.stiffness k = 8000"}),
      file_row("ground too stiff for dt", "ground:\n  stiffness: 1e9\n",
               {"key 'ground.stiffness'", "1000000000 is not allowed", "<= 4.4e+06 for sim.dt = 0.0001"}),
      file_row("beam width zero", "terrain:\n  width: 0\n", {"key 'terrain.width'", "0 is not allowed", "> 0 [m]"}),
      file_row("max_force negative", "thrusters:\n  max_force: -1\n", {"key 'thrusters.max_force'", "-1", ">= 0 [N]"}),
      file_row("spin not +-1", "thrusters:\n  spin: [1, -1, 0.5, 1]\n", {"key 'thrusters.spin'", "[2] = 0.5", "+1 or -1"}),
      file_row("leg limits crossed", "legs:\n  length_min: 0.6\n  length_max: 0.5\n",
               {"key 'legs.length_min'", "0.6 is not allowed", "< legs.length_max = 0.5"}),
      file_row("max_roll past pi/2", "fall:\n  max_roll: 2\n", {"key 'fall.max_roll'", "2 is not allowed", "pi/2"}),
      file_row("duplicate key", "body:\n  mass: 4\n  mass: 5\n", {"key 'body.mass' is given twice"}),
      file_row("duplicate key across a repeated section", "body:\n  mass: 4\nbody:\n  mass: 5\n",
               {"key 'body.mass' is given twice"}),
      file_row("duplicate key dotted and nested", "body.mass: 4\nbody:\n  mass: 5\n", {"key 'body.mass' is given twice"}),
      file_row("NaN", "body:\n  mass: .nan\n", {"key 'body.mass'", ".nan is not allowed", "a finite number"}),
      file_row("infinity", "ground:\n  stiffness: .inf\n", {"key 'ground.stiffness'", ".inf", "a finite number"}),
      file_row("-infinity", "terrain:\n  height: -.inf\n", {"key 'terrain.height'", "-.inf", "a finite number"}),
      file_row("NaN in a list", "pd:\n  kp: [1, nan, 1]\n", {"key 'pd.kp'", "[1] = nan", "a finite number"}),
      file_row("overflowing number", "sim:\n  duration: 1e999\n", {"key 'sim.duration'", "1e999", "a finite number"}),
      file_row("two YAML documents", "body:\n  mass: 4\n---\nbody:\n  mass: 5\n", {"holds more than one YAML document"}),
      // yaml-cpp 0.7's LoadAll never returned on these (jbeder/yaml-cpp#1040); the
      // loader counts documents with a bound.
      file_row("a stray comma", ",\n", {"holds more than one YAML document (or a stray ','"}),
      file_row("a stray comma after a map", "{a: 1},\n", {"a stray ','"}),
      // Aliases inside their own anchor are cycles; they overflowed the stack once.
      file_row("alias inside its own anchor, map", "body: &a\n  x: *a\n",
               {"YAML nested deeper than 32 levels", "alias inside its own anchor"}),
      file_row("alias inside its own anchor, list", "init:\n  euler: &a [1, *a, 2]\n",
               {"YAML nested deeper than 32 levels"}),
      file_row("top level a list", "[1, 2]\n", {"the config must be a map of sections", "[1, 2]"}),
      file_row("top level a scalar", "hello\n", {"the config must be a map of sections", "'hello'"}),
      file_row("a list as a key", "? [a, b]\n: 1\n", {"['a', 'b'] is not allowed as a key"}),
      file_row("binary bytes", std::string("\x00\x01\x02\x03", 4), {"the config must be a map of sections"}),
      file_row("alias into the wrong section", "body: &a\n  mass: 4\nlegs: *a\n", {"unknown key 'legs.mass'"}),
      args_row("config file missing", "--config {dir}/nope.yaml", {"nope.yaml: cannot read the config file", "No such file"}),
      args_row("config is a folder", "--config {dir}", {"cannot read the config file: it is a folder"}),
  };
  REQUIRE(rows.size() >= 30);
  run_rows("file", rows);
}

TEST_CASE("bad --set values: exit 2, the argument, key and value named, nothing written", "[robustness][bad-input]") {
  const std::vector<Row> rows = {
      args_row("no '='", "--set sim.dt", {"--set sim.dt: expected key=value"}),
      args_row("empty key", "--set =5", {"--set =5: the key before '=' is empty"}),
      args_row("blank key", "--set ' =5'", {"the key before '=' is empty"}),
      args_row("unknown key, suggestion", "--set ground.stifness=6000",
               {"--set ground.stifness=6000: unknown key 'ground.stifness'", "did you mean 'ground.stiffness'?"}),
      args_row("unknown section, suggestion", "--set grund.stiffness=6000",
               {"unknown key 'grund.stiffness'", "did you mean 'ground.stiffness'?"}),
      args_row("unknown key, no near key", "--set zzzzzz=1", {"unknown key 'zzzzzz'", "the sections are body, legs"}),
      args_row("bad enum", "--set terrain.type=sand",
               {"--set terrain.type=sand: key 'terrain.type'", "'sand' is not allowed", "one of flat, beam, none"}),
      args_row("enum as a list", "--set 'terrain.type=[beam]'", {"key 'terrain.type'", "['beam']"}),
      args_row("list too short", "--set 'pd.kp=[1,2]'", {"key 'pd.kp'", "[1, 2] is not allowed", "a list of 3 numbers"}),
      args_row("list too long", "--set 'pd.kp=[1,2,3,4]'", {"key 'pd.kp'", "[1, 2, 3, 4]", "a list of 3 numbers"}),
      args_row("negative list element", "--set 'pd.kp=[1,-1,1]'", {"key 'pd.kp'", "[1] = -1", ">= 0"}),
      args_row("YAML syntax error in the value", "--set 'pd.kp=[1,2'", {"--set pd.kp=[1,2", "YAML syntax error in the value"}),
      args_row("empty value", "--set body.mass=", {"key 'body.mass'", "an empty value", "must be a number"}),
      args_row("NaN", "--set body.mass=nan", {"key 'body.mass'", "nan is not allowed", "a finite number"}),
      args_row("overflow", "--set body.mass=1e999", {"key 'body.mass'", "1e999", "a finite number"}),
      args_row("underflow", "--set body.mass=1e-400", {"key 'body.mass'", "1e-400", "this one is too small"}),
      args_row("control bytes are shown escaped", "--set \"body.mass=$(printf 'a\\tb\\033[31m')\"",
               {"key 'body.mass': 'a\\tb\\x1b[31m' is not allowed"}),
      args_row("a huge value is shown cut", "--set \"body.mass=$(head -c 5000 /dev/zero | tr '\\0' x)\"",
               {"--set body.mass=xxxx", "... (5010 bytes): key 'body.mass': 'xxxx", "... (5000 bytes)' is not allowed"}),
      args_row("section as a map", "--set 'body={mass: 0}'", {"--set body={mass: 0}", "key 'body.mass'", "0 is not allowed"}),
      args_row("section as a scalar", "--set body=5", {"key 'body'", "must be a section"}),
      args_row("dt too large", "--set sim.dt=0.002", {"--set sim.dt=0.002: key 'sim.dt'", "0.002", "<= 0.00088"}),
      args_row("ground too stiff for dt", "--set ground.stiffness=1e9", {"key 'ground.stiffness'", "1000000000", "<= 4.4e+06"}),
      args_row("mu_coulomb above mu_static", "--set ground.mu_coulomb=0.9",
               {"key 'ground.mu_coulomb'", "0.9 is not allowed", "<= ground.mu_static = 0.6"}),
      args_row("control rate above 1/dt", "--set sim.control_rate=20000", {"key 'sim.control_rate'", "20000", "<= 1/sim.dt"}),
      args_row("duration zero", "--set sim.duration=0", {"key 'sim.duration'", "0 is not allowed", "> 0"}),
      // Reach is checked over the whole walk before anything is written; the message
      // names the gait, the leg, the time, the phase and the limit, and the values of
      // the keys that shape the steps (which one is at fault, it cannot know).
      args_row("gait the legs cannot reach", "--set gait.step_height=0.35",
               {"key 'gait'", "the legs cannot follow this gait", "leg FR", "in its swing", "below length_min",
                "gait.step_height = 0.35 m", "gait.lateral_clearance = 0.05 m"}),
      args_row("gait reaching past phi_max", "--set legs.phi_max=0.001 --set gait.velocity=0.5",
               {"key 'gait'", "the legs cannot follow this gait", "strides of 0.375 m (gait.velocity = 0.5 m/s",
                "gait.swing_time = 0.3 s + gait.pause_time = 0.075 s"}),
      args_row("alias inside its own anchor", "--set 'body=&a {x: *a}'",
               {"--set body=&a {x: *a}: YAML nested deeper than 32 levels"}),
      args_row("a later --set wins, still bad", "--set body.mass=5 --set body.mass=-5", {"--set body.mass=-5", "-5"}),
      args_row("a bad value that a later --set replaces", "--set body.mass=-5 --set body.mass=5",
               {"--set body.mass=-5", "key 'body.mass'", "-5 is not allowed"}),
      args_row("a bad --duration that a --set replaces", "--check --duration -2 --set sim.duration=1",
               {"--duration -2 (sim.duration)", "must be > 0"}),
      // The optimal controllers' keys.
      args_row("ocp.intervals not a whole number", "--set ocp.intervals=2.5",
               {"--set ocp.intervals=2.5", "2.5", "an integer in [1, 5000]"}),
      args_row("ocp.Q_attitude not positive", "--set 'ocp.Q_attitude=[1, -1, 1]'",
               {"key 'ocp.Q_attitude'", "[1] = -1", "> 0 (a diagonal entry)"}),
      args_row("ocp.R_wrench of 3 values", "--set 'ocp.R_wrench=[1, 2, 3]'",
               {"key 'ocp.R_wrench'", "4 diagonal values or a 4x4 list"}),
      args_row("ocp.R_wrench not symmetric", "--set 'ocp.R_wrench=[[1,0.5,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]'",
               {"key 'ocp.R_wrench'", "symmetric"}),
      args_row("ocp.hessian unknown", "--set ocp.hessian=newton",
               {"key 'ocp.hessian'", "'newton'", "one of exact, gauss_newton, limited_memory, auto"}),
      args_row("ocp.tf bounds crossed", "--set ocp.tf_min_ratio=1.2", {"ocp.tf_min_ratio", "<= ocp.tf_max_ratio = 1.1"}),
      args_row("ocp.free_tf_min_ratio past tf_max_ratio", "--set ocp.free_tf_min_ratio=1.2",
               {"ocp.free_tf_min_ratio", "<= ocp.tf_max_ratio = 1.1"}),
      args_row("ocp.force_margin past half the EDF range", "--set ocp.force_margin=10",
               {"ocp.force_margin", "< thrusters.max_force / 2 = 9.8 N"}),
      args_row("mpc.period shorter than a control period", "--set mpc.period=0.0001",
               {"mpc.period", ">= 1 / sim.control_rate = 0.001 s"}),
      args_row("mpc.period between two control periods", "--set mpc.period=0.0015",
               {"key 'mpc.period'", "a whole number of control periods", "1.5 of them", "0.001 s and 0.002 s"}),
      // Accepted-but-not-met values: a rate between two step counts, a swing too short
      // to track, an inertia no body has, EDFs that cannot make every wrench.
      args_row("output rate between two step counts", "--set sim.output_rate=300",
               {"key 'sim.output_rate'", "a whole number of sim.dt steps", "300 Hz is 33.3333 steps",
                "303.03 Hz (33 steps) or 294.118 Hz (34 steps)"}),
      args_row("control rate between two step counts", "--set sim.control_rate=3000",
               {"key 'sim.control_rate'", "3000 Hz is 3.33333 steps"}),
      args_row("swing shorter than 10 control periods", "--set gait.swing_time=5e-5",
               {"key 'gait.swing_time'", ">= 10 / sim.control_rate = 0.01 s"}),
      args_row("inertia breaking the triangle inequality", "--set 'body.inertia=[0.01, 0.01, 1]'",
               {"key 'body.inertia'", "must be the inertia of a rigid body", "at most the sum of the other two: here 1 > 0.01 + 0.01 [kg m^2]"}),
      args_row("EDFs on a line: singular allocation", "--set 'thrusters.positions=[[0.2,0,0],[-0.2,0,0],[0.1,0,0],[-0.1,0,0]]'",
               {"key 'thrusters.positions'", "allocation matrix", "is singular"}),
      args_row("no reaction torque: singular allocation", "--set thrusters.torque_coefficient=0",
               {"key 'thrusters.torque_coefficient'", "0 is not allowed", "this one is singular"}),
      args_row("mpc.Q_attitude not positive", "--set 'mpc.Q_attitude=[1, -1, 1]'",
               {"key 'mpc.Q_attitude'", "[1][1] = -1", "> 0 (a diagonal entry)"}),
      args_row("mpc.R_wrench of 3 values", "--set 'mpc.R_wrench=[1, 2, 3]'",
               {"key 'mpc.R_wrench'", "4 diagonal values or a 4x4 list"}),
      args_row("mpc.intervals 0", "--set mpc.intervals=0", {"key 'mpc.intervals'", "0 is not allowed", "an integer in [1, 5000]"}),
      args_row("mpc.threads 0", "--set mpc.threads=0", {"key 'mpc.threads'", "0 is not allowed", "an integer in [1, 256]"}),
      args_row("ocp.threads 1.5", "--set ocp.threads=1.5", {"key 'ocp.threads'", "1.5 is not allowed", "an integer in [1, 256]"}),
      args_row("mpc.ipopt option misspelled", "--set mpc.ipopt.mu_int=0.001",
               {"key 'mpc.ipopt.mu_int'", "Ipopt has no option 'mu_int'", "did you mean 'mu_init'?"}),
      args_row("mpc.ipopt value out of Ipopt's range", "--set mpc.ipopt.mu_init=-1",
               {"key 'mpc.ipopt.mu_init'", "-1 is not allowed", "a number > 0 (Ipopt's mu_init)"}),
      args_row("ocp.ipopt option that has its own key", "--set ocp.ipopt.tol=1e-3",
               {"key 'ocp.ipopt.tol'", "set by ocp.tolerance"}),
  };
  REQUIRE(rows.size() >= 20);
  run_rows("set", rows);
}

TEST_CASE("Ipopt options that would hang, write elsewhere or not take effect: exit 2 before any solve",
          "[robustness][bad-input][ipopt]") {
  // Each run is bounded by `timeout 20`: a hang (reading /dev/zero, opening a FIFO) would be exit 124.
  std::vector<Row> rows = {
      args_row("an options file", "--set mpc.ipopt.option_file_name=opts.txt",
               {"key 'mpc.ipopt.option_file_name'", "no options file", "never reads ./ipopt.opt"}),
      args_row("an options file that never ends", "--set ocp.ipopt.option_file_name=/dev/zero",
               {"key 'ocp.ipopt.option_file_name'", "/dev/zero"}),
      args_row("a log to a device", "--set mpc.ipopt.output_file=/dev/full",
               {"key 'mpc.ipopt'", "output_file", "/dev/full", "not a regular file"}),
      args_row("a log in a missing folder", "--set mpc.ipopt.output_file=no/such/log.txt",
               {"key 'mpc.ipopt'", "no/such/log.txt", "folder 'no/such'"}),
      args_row("a linear solver this Ipopt lacks (ma57)", "--set mpc.ipopt.linear_solver=ma57",
               {"key 'mpc.ipopt'", "linear_solver: \"ma57\"", "a linear solver this Ipopt build can load",
                "mumps", "Invalid_Option"}),
      // Debian's Ipopt 3.11.9 ends the process in its loader for ma97: refused without a trial.
      args_row("a linear solver that would abort (ma97)", "--controller optimal --set ocp.ipopt.linear_solver=ma97",
               {"key 'ocp.ipopt'", "linear_solver: \"ma97\"", "Invalid_Option"}),
      args_row("--check says so too", "--check --set mpc.ipopt.linear_solver=pardiso",
               {"key 'mpc.ipopt'", "pardiso"}),
  };
  rows[0].files = {{"opts.txt", "mu_init 0.001\n"}};
  for (Row& r : rows) r.prefix = "timeout 20 ";
  run_rows("ipopt", rows);
  // An output_file that is a FIFO nobody reads: opening it for writing would block.
  const fs::path fifo = fs::path(HROM_TEST_TMP) / (std::to_string(getpid()) + "_ipopt_log.fifo");
  fs::remove(fifo);
  REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  const CommandResult r =
      run_command("timeout 20 " + kExe + " --check --set mpc.ipopt.output_file=" + fifo.string() + " 2>&1");
  fs::remove(fifo);
  INFO(r.out);
  CHECK(r.exit_code == kBadInput);
  CHECK(r.out.find("ipopt_log.fifo': it exists and is not a regular file") != std::string::npos);
}

TEST_CASE("an ipopt.opt in the working folder is not read, and --check writes nothing", "[robustness][ipopt]") {
  const fs::path plain = row_dir("ipopt_opt", 0), with_file = row_dir("ipopt_opt", 1);
  // Read, these would change every solve (one iteration each) or end the process (ma97).
  write_text(with_file / "ipopt.opt", "max_iter 1\nlinear_solver ma97\n");
  const auto walk = [&](const fs::path& dir) {
    const CommandResult r =
        run_command("cd " + dir.string() + " && " + kExe + " --quiet --controller mpc" + hrom::test::kNoMpcTimeLimitArg +
                    " --duration 0.06 --output w.csv 2>&1");
    INFO(dir << ": exit " << r.exit_code << ": " << r.out);
    CHECK(r.exit_code == 0);
    return read_file((dir / "w.csv").string());
  };
  const std::string expected = walk(plain);
  REQUIRE(expected.size() > 1000);
  CHECK(walk(with_file) == expected);

  // --check: exit 0, one line, nothing created or replaced.
  const fs::path dir = row_dir("check", 0);
  write_text(dir / "out.csv", kSentinel);
  const auto before = snapshot(dir);
  const CommandResult r = run_command("cd " + dir.string() + " && " + kExe +
                                      " --check --controller optimal --plan plan.csv --output out.csv 2>&1");
  INFO(r.out);
  CHECK(r.exit_code == 0);
  CHECK(r.out == "hrom-walk: the arguments and the config are valid (nothing was run)\n");
  CHECK(snapshot(dir) == before);
  for (const fs::path& d : {plain, with_file, dir}) fs::remove_all(d);
}

TEST_CASE("an mpc.period off the knot grid is valid, with a note on stderr unless --quiet", "[robustness][mpc]") {
  const CommandResult noted = run_command(kExe + " --check --set mpc.period=0.015 2>&1");
  INFO(noted.out);
  CHECK(noted.exit_code == 0);
  CHECK(noted.out.find("hrom-walk: note: mpc.period 0.015 s is not a whole number of knot intervals") == 0);
  CHECK(noted.out.find("(mpc.horizon / mpc.intervals = 0.01 s)") != std::string::npos);
  const CommandResult quiet = run_command(kExe + " --check --quiet --set mpc.period=0.015 2>&1");
  CHECK(quiet.exit_code == 0);
  CHECK(quiet.out.empty());
  // The default 10 ms knots take 10 and 20 ms periods; on 20 ms knots 10 ms is off the grid.
  const CommandResult noted_20 = run_command(kExe + " --check --set mpc.period=0.01 --set mpc.horizon=0.5 2>&1");
  CHECK(noted_20.out.find("(mpc.horizon / mpc.intervals = 0.02 s)") != std::string::npos);
  const CommandResult on_grid = run_command(kExe + " --check --set mpc.period=0.01 2>&1");
  CHECK(on_grid.out == "hrom-walk: the arguments and the config are valid (nothing was run)\n");
}

TEST_CASE("the outputs of one run are committed together: a write error replaces none of them",
          "[robustness][output]") {
  // RLIMIT_FSIZE stands in for a full disk: a write past it fails with EFBIG (SIGXFSZ
  // ignored, as the signal would otherwise end the run). The 0.1 s mpc walk writes a
  // plan of about 36 KB and a walk CSV of about 24 KB (120 KB at --rate 1000).
  const std::string limited = "bash -c 'trap \"\" XFSZ; ulimit -f $0; exec \"$@\"' ";
  const std::string args =
      "--quiet --controller mpc" + hrom::test::kNoMpcTimeLimitArg + " --duration 0.1 --plan plan.csv --solves solves.csv";
  std::vector<Row> rows = {
      args_row("the plan does not fit", args, {"cannot write 'plan.csv': writing './.plan.csv.tmp.", "File too large"}, kFailure),
      args_row("the walk CSV does not fit, the plan would", args + " --rate 1000",
               {"out.csv': writing '", ".out.csv.tmp.", "File too large"}, kFailure),
  };
  rows[0].prefix = limited + "30 ";
  rows[1].prefix = limited + "60 ";
  for (Row& r : rows) r.files = {{"plan.csv", kSentinel}, {"solves.csv", kSentinel}};
  run_rows("together", rows);

  // Killed by SIGXFSZ (not ignored): the handler removes every temporary.
  const fs::path dir = row_dir("xfsz", 0);
  for (const char* name : {"out.csv", "plan.csv", "solves.csv"}) write_text(dir / name, kSentinel);
  const auto before = snapshot(dir);
  const CommandResult r = run_command("cd " + dir.string() + " && bash -c 'ulimit -f 30; exec \"$@\"' _ " + kExe +
                                      " " + args + " --output out.csv 2>&1");
  INFO(r.out);
  CHECK(r.exit_code == 128 + SIGXFSZ);
  CHECK(snapshot(dir) == before);
  fs::remove_all(dir);
}

TEST_CASE("a summary that stdout cannot take (full device): exit 1, no file replaced", "[robustness][output]") {
  const fs::path dir = row_dir("summary_full", 0);
  write_text(dir / "out.csv", kSentinel);
  const CommandResult r = run_command(kExe + " --quiet --controller pd --duration 0.05 --summary --output " +
                                      (dir / "out.csv").string() + " 2>&1 >/dev/full");
  INFO(r.out);
  CHECK(r.exit_code == kFailure);
  CHECK(r.out == "hrom-walk: error: cannot write the summary to standard output: No space left on device\n");
  CHECK(read_file((dir / "out.csv").string()) == kSentinel);
  CHECK(snapshot(dir).size() == 1);
  fs::remove_all(dir);
}

TEST_CASE("bad options: exit 2 naming the option and the value, nothing written", "[robustness][bad-input]") {
  std::vector<Row> rows = {
      args_row("duration 0", "--duration 0", {"--duration 0", "sim.duration", "must be > 0 [s]"}),
      args_row("duration -1", "--duration -1", {"--duration -1", "> 0"}),
      args_row("duration nan", "--duration nan", {"--duration nan", "finite"}),
      args_row("duration inf", "--duration inf", {"--duration inf", "finite"}),
      args_row("duration too long", "--duration 1e300", {"--duration 1e+300", "<= 10000 s"}),
      args_row("duration below one step", "--duration 1e-7", {"--duration 1e-07", ">= sim.dt = 0.0001 s"}),
      args_row("duration not a number", "--duration abc", {"--duration", "abc"}),
      args_row("rate 0", "--rate 0", {"--rate 0", "sim.output_rate", "must be > 0 [Hz]"}),
      args_row("rate -5", "--rate -5", {"--rate -5", "> 0"}),
      args_row("rate above 1/dt", "--rate 20000", {"--rate 20000", "sim.output_rate", "<= 1/sim.dt = 10000"}),
      args_row("controller bogus", "--controller bogus", {"--controller: 'bogus' is not one of none, pd, optimal, mpc"}),
      args_row("--plan without an optimal controller", "--controller pd --plan {dir}/plan.csv",
               {"--plan needs --controller optimal or mpc", "'pd'"}),
      args_row("--solves without an optimal controller", "--controller none --solves {dir}/solves.csv",
               {"--solves needs --controller optimal or mpc", "'none'"}),
      args_row("--solves into a missing folder", "--controller mpc --solves {dir}/missing/solves.csv",
               {"cannot write '", "missing/solves.csv'", "No such file or directory"}),
      args_row("--plan and --output both stdout", "--controller optimal --plan - --output -", {"cannot all be stdout"}),
      args_row("unknown flag", "--frobnicate", {"frobnicate"}),
      args_row("option without its value", "--output {dir}/out.csv --config", {"--config: 1 required TEXT missing"}),
      args_row("--set without its value", "--output {dir}/out.csv --set", {"--set: 1 required TEXT missing"}),
      // Not a silent fall-back to the default config.
      args_row("--config ''", "--config ''", {"--config '': empty path"}),
      args_row("HROM_CONFIG_DIR without the file", "", {"HROM_CONFIG_DIR is '/nonexistent-hrom'", "has no husky_carbon.yaml"}),
  };
  rows.back().prefix = "HROM_CONFIG_DIR=/nonexistent-hrom ";
  run_rows("opt", rows);
}

TEST_CASE("bad output paths: a clear error before the run, nothing written", "[robustness][bad-input][output]") {
  std::vector<Row> rows = {
      args_row("folder missing", "--output {dir}/missing/walk.csv",
               {"cannot write '", "missing/walk.csv'", "folder '", "No such file or directory"}),
      args_row("path is a folder", "--output {dir}/sub", {"sub': it is a folder"}),
      args_row("path ends in a slash", "--output {dir}/sub/", {"the path names a folder, not a file"}),
      args_row("empty path", "--output ''", {"cannot write '': empty path"}),
      // Under /dev and /proc a path is written directly (no temporary): it must exist.
      args_row("no such device", "--output /dev/hrom_no_such_device",
               {"cannot write '/dev/hrom_no_such_device': it is not writable", "No such file or directory"}),
      args_row("no such file under /proc", "--output /proc/hrom_walk_test.csv",
               {"cannot write '/proc/hrom_walk_test.csv': it is not writable", "No such file or directory"}),
  };
  if (::geteuid() != 0) rows.back() = args_row("/proc, not root", "--output /proc/hrom_walk_test.csv",
                                               {"cannot write '/proc/hrom_walk_test.csv': folder '/proc'"});
  rows[1].files = {{"sub/keep.txt", "keep\n"}};
  rows[2].files = {{"sub/keep.txt", "keep\n"}};
  run_rows("out", rows);
}

TEST_CASE("an output that is an input, or two outputs that are one file: exit 2 before the run",
          "[robustness][bad-input][output]") {
  const std::string same = "are the same file (after links and '..')";
  std::vector<Row> rows = {
      args_row("--output is the config", "--config my.yaml --output my.yaml",
               {"--config 'my.yaml' and --output 'my.yaml' " + same}),
      args_row("--output is the config, spelled through ..", "--config my.yaml --output sub/../my.yaml",
               {"--config 'my.yaml' and --output 'sub/../my.yaml' " + same}),
      args_row("--config is a symlink to the output", "--config link.yaml --output my.yaml",
               {"--config 'link.yaml' and --output 'my.yaml' " + same}),
      args_row("--plan is a symlink to --output", "--controller mpc --output out.csv --plan link.csv",
               {"--output 'out.csv' and --plan 'link.csv' " + same}),
      args_row("--solves is a hard link to --output", "--controller mpc --output out.csv --solves hard.csv",
               {"--output 'out.csv' and --solves 'hard.csv' " + same}),
      args_row("--plan and --solves one new file", "--controller optimal --plan p.csv --solves ./p.csv",
               {"--plan 'p.csv' and --solves './p.csv' " + same}),
  };
  const std::string config = "sim:\n  duration: 0.01\n";
  for (Row& r : rows) r.files = {{"my.yaml", config}, {"sub/keep.txt", "keep\n"}};
  rows[2].links = {{"link.yaml", "my.yaml", true}};
  rows[3].links = {{"link.csv", "out.csv", true}};
  rows[4].links = {{"hard.csv", "out.csv", false}};
  run_rows("same", rows);
}

TEST_CASE("a config that never ends: refused at once, not read", "[robustness][bad-input][config]") {
  // Each run is bounded by `timeout 20`: a hang would be exit 124, not 2.
  const std::string big(2u << 20, '#');  // 2 MiB of comment
  std::vector<Row> rows = {
      args_row("/dev/zero", "--config /dev/zero", {"/dev/zero: cannot read the config file: it is not a regular file"}),
      args_row("/dev/urandom", "--config /dev/urandom", {"/dev/urandom: cannot read the config file: it is not a regular"}),
      args_row("2 MiB", "--config big.yaml", {"big.yaml: cannot read the config file: it holds 2097152 bytes",
                                              "more than the 1048576 a config file may hold"}),
  };
  rows[2].files = {{"big.yaml", big}};
  for (Row& r : rows) r.prefix = "timeout 20 ";
  run_rows("endless", rows);
  // A FIFO nobody writes to: outside the row folder, whose snapshot would block on it.
  const fs::path fifo = fs::path(HROM_TEST_TMP) / (std::to_string(getpid()) + "_config.fifo");
  fs::remove(fifo);
  REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  const CommandResult r = run_command("timeout 20 " + kExe + " --config " + fifo.string() + " --output - 2>&1");
  fs::remove(fifo);
  INFO(r.out);
  CHECK(r.exit_code == kBadInput);
  CHECK(r.out.find("config.fifo: cannot read the config file: it is not a regular file") != std::string::npos);
}

TEST_CASE("an interrupted run leaves no temporary and the old outputs as they were", "[robustness][output][signals]") {
  for (const std::string sig : {"INT", "TERM", "HUP"}) {
    const fs::path dir = row_dir("signal_" + sig, 0);
    write_text(dir / "out.csv", kSentinel);
    write_text(dir / "plan.csv", kSentinel);
    // A walk of 300 s under mpc takes minutes: the signal comes mid-walk, the outputs'
    // temporaries open.
    const CommandResult r = run_command("timeout -s " + sig + " 1.5 " + kExe + " --quiet --duration 300 --output " +
                                        (dir / "out.csv").string() + " --plan " + (dir / "plan.csv").string() +
                                        " 2>&1");
    INFO("SIG" << sig << ": exit " << r.exit_code << ": " << r.out);
    CHECK(r.exit_code == 124);  // timeout's code for a command it had to signal
    const auto after = snapshot(dir);
    CHECK(after.size() == 2);
    for (const auto& [rel, content] : after) {
      INFO("left behind: " << rel);
      CHECK(rel.find(".tmp.") == std::string::npos);
      CHECK(content == kSentinel);
    }
    fs::remove_all(dir);
  }
}

TEST_CASE("read-only output file and folder: exit 2, the old file untouched", "[robustness][bad-input][output]") {
  const std::optional<std::string> prefix = other_user_prefix();
  if (!prefix) {
    WARN("skipped: running as root and cannot run hrom-walk as another user here (setpriv missing, or the "
         "tree is in a folder that user cannot reach), so chmod 0444 does not make a file read-only");
    return;
  }
  Row file = args_row("existing file mode 0444", "--output {dir}/out.csv", {"cannot write '", "out.csv': the existing file",
                                                                            "Permission denied"});
  file.prefix = *prefix;
  file.modes = {{"out.csv", 0444}, {".", 0777}};  // the folder writable for that user, the file not
  Row folder = args_row("folder mode 0555", "--output {dir}/new.csv", {"cannot write '", "new.csv': folder '",
                                                                        "Permission denied"});
  folder.prefix = *prefix;
  folder.modes = {{".", 0555}};
  run_rows("ro", {file, folder});
}

TEST_CASE("an empty config file means all defaults: the same CSV as the built-in defaults", "[robustness][config]") {
  const fs::path dir = row_dir("empty", 0);
  write_text(dir / "empty.yaml", "");
  write_text(dir / "comment.yaml", "# nothing but a comment\n");
  const auto walk = [&](const std::string& config, const std::string& out) {
    const CommandResult r =
        run_command(kExe + " --quiet" + hrom::test::kNoMpcTimeLimitArg + " --duration 0.05 " + config + " --output " +
                    (dir / out).string() + " 2>&1");
    INFO(config << " -> " << r.out);
    CHECK(r.exit_code == 0);
    return read_file((dir / out).string());
  };
  const std::string shipped = walk("", "shipped.csv");
  REQUIRE(shipped.size() > 1000);
  CHECK(walk("--config " + (dir / "empty.yaml").string(), "empty.csv") == shipped);
  CHECK(walk("--config " + (dir / "comment.yaml").string(), "comment.csv") == shipped);
  fs::remove_all(dir);
}

