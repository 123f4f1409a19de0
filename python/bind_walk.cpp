// hrom.Walk, hrom.walk() and the thrust controllers: the closed-loop walk of
// sim/walk.hpp with its rows kept as one NumPy array (the CSV's columns), its summary
// as the dict of the CLI's JSON line, and a controller that may be written in Python.
#include <algorithm>
#include <memory>
#include <optional>
#include <stdexcept>

#include "bindings.hpp"
#include "hrom/io/controllers.hpp"
#include "hrom/io/walk_output.hpp"
#include "hrom/sim/walk.hpp"
#include "hrom/solvers/ipopt/heap.hpp"

namespace hrom::python {

namespace {

/// A ThrustController whose methods a Python subclass overrides. The walk calls
/// compute() without the GIL; it is taken here for the Python code and let go after.
class PyThrustController : public ThrustController {
 public:
  std::string name() const override {
    py::gil_scoped_acquire gil;
    if (py::function f = py::get_override(static_cast<const ThrustController*>(this), "name"))
      return f().cast<std::string>();
    return py::cast(this).get_type().attr("__name__").cast<std::string>();
  }

  ThrustCommand compute(const State& x, double t) override {
    py::gil_scoped_acquire gil;
    py::function f = py::get_override(static_cast<const ThrustController*>(this), "compute");
    if (!f) throw py::type_error(name() + ": a ThrustController subclass must define compute(x, t)");
    // A copy of the state: the array outlives the call when the controller keeps it.
    py::array_t<double> xa(StateLayout::nx);
    std::copy(x.data(), x.data() + StateLayout::nx, xa.mutable_data());
    const py::object r = f(xa, t);
    if (py::isinstance<ThrustCommand>(r)) return r.cast<ThrustCommand>();
    ThrustCommand c;
    const auto forces = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(r);
    if (!forces || forces.size() != 4)
      throw py::value_error(name() + ".compute(x, t) returned " + py::repr(r).cast<std::string>() +
                            ": expected a ThrustCommand or the four EDF forces [N], FR HR FL HL");
    std::copy(forces.data(), forces.data() + 4, c.forces_N.data());
    return c;
  }
};

/// Checks a Python controller's forces before the walk applies them: each finite and
/// within [0, max_force], as the C++ controllers' allocation guarantees.
class CheckedController final : public ThrustController {
 public:
  CheckedController(ThrustController& inner, double max_force_N) : inner_(inner), max_force_N_(max_force_N) {}
  std::string name() const override { return inner_.name(); }
  ThrustCommand compute(const State& x, double t) override {
    ThrustCommand c = inner_.compute(x, t);
    for (int i = 0; i < 4; ++i)
      if (!(c.forces_N(i) >= 0.0 && c.forces_N(i) <= max_force_N_)) {
        py::gil_scoped_acquire gil;
        throw py::value_error(name() + ".compute(x, t = " + py::repr(py::float_(t)).cast<std::string>() +
                              "): forces_N[" + std::to_string(i) + "] = " +
                              py::repr(py::float_(c.forces_N(i))).cast<std::string>() +
                              " N is outside [0, max_force = " + py::repr(py::float_(max_force_N_)).cast<std::string>() +
                              "] (allocate_thrust() gives forces within it)");
      }
    return c;
  }

 private:
  ThrustController& inner_;
  double max_force_N_;
};

/// `values` (rows x cols, row-major) as a NumPy array that owns them (no copy).
py::array rows_array(std::vector<double>&& values, std::size_t cols) {
  auto* owned = new std::vector<double>(std::move(values));
  py::capsule owner(owned, [](void* p) { delete static_cast<std::vector<double>*>(p); });
  const auto n = static_cast<py::ssize_t>(owned->size() / cols);
  return py::array_t<double>({n, static_cast<py::ssize_t>(cols)}, owned->data(), owner);
}

/// {name: data[:, j]}: views of the columns, no copies.
py::dict column_views(const py::array& data, const std::vector<std::string>& names) {
  py::dict out;
  for (std::size_t j = 0; j < names.size(); ++j)
    out[py::str(names[j])] = data[py::make_tuple(py::slice(py::none(), py::none(), py::none()), py::int_(j))];
  return out;
}

}  // namespace

/// A finished (or interrupted) walk: the rows and the summary.
struct WalkRun {
  py::array data;       ///< (rows, columns), the CSV's rows
  py::dict columns;     ///< {name: column view}
  py::dict summary;     ///< the summary's keys
  py::object plan;      ///< {name: column view} of the plan rows, or None
  py::object plan_data; ///< (rows, plan columns), or None
};

/// The Python Walk: a C++ Walk with its controller, its config and its rows.
class PyWalk {
 public:
  PyWalk(const py::object& controller, const py::object& config, const py::object& overrides, bool record,
         bool keep_plans)
      : cfg_(config_from(config, overrides)), record_(record) {
    if (py::isinstance<py::str>(controller)) {
      const std::string name = controller.cast<std::string>();
      {
        py::gil_scoped_release unlocked;
        // As hrom-walk: the whole gait's reach is checked before a plan is solved.
        bool known = false;
        for (const std::string& n : controller_names()) known = known || n == name;
        if (known) (void)make_gait(cfg_);
        try {
          named_ = make_named_controller(name, cfg_);
        } catch (const std::invalid_argument& e) {
          throw std::invalid_argument(std::string("controller: ") + e.what());
        }
      }
      controller_ = named_.controller.get();
      if (named_.optimal) cfg_ = stretch_walk(cfg_, named_.optimal->final_time());
      if (named_.mpc) named_.mpc->keep_plans = keep_plans;
    } else if (py::isinstance<ThrustController>(controller)) {
      py_controller_ = controller;
      checked_ = std::make_unique<CheckedController>(controller.cast<ThrustController&>(), cfg_.model.thrusters.max_force);
      controller_ = checked_.get();
    } else {
      throw py::type_error("controller: a name (none, pd, optimal, mpc) or a hrom.ThrustController, not " +
                           py::repr(controller).cast<std::string>());
    }
    WalkSink sink;
    if (record_)
      sink = [this](const WalkSample& s) {
        walk_csv_values(s, cfg_.disturbance, values_);
        rows_.insert(rows_.end(), values_.begin(), values_.end());
      };
    py::gil_scoped_release unlocked;
    walk_ = std::make_unique<Walk>(cfg_, *controller_, sink);
  }

  bool step(long n) {
    check_usable();
    py::gil_scoped_release unlocked;
    Guard guard(failed_);
    bool running = !walk_->done();
    for (long i = 0; i < n && running; ++i) running = walk_->step();
    guard.ok = true;
    return running;
  }
  bool step_period() { return step(walk_->steps_per_control_period()); }

  WalkRun run() {
    check_usable();
    {
      py::gil_scoped_release unlocked;
      Guard guard(failed_);
      walk_->run();
      guard.ok = true;
    }
    return result();
  }

  /// The rows so far and the summary (complete once done).
  WalkRun result() {
    WalkRun r;
    const std::vector<std::string> columns = walk_csv_columns(cfg_.disturbance);
    const std::size_t cols = columns.size();
    if (walk_->done()) {
      if (!final_data_) final_data_ = rows_array(std::move(rows_), cols);
      r.data = *final_data_;
    } else {
      r.data = rows_array(std::vector<double>(rows_), cols);
    }
    r.columns = column_views(r.data, columns);
    std::optional<OptimizerReport> report;
    if (named_.optimal) report = named_.optimal->report();
    if (named_.mpc) report = named_.mpc->report();
    r.summary = py::module_::import("json").attr("loads")(
        walk_summary(walk_->result(), controller_->name(), report ? &*report : nullptr, cfg_.disturbance.names())
            .str());
    r.plan = r.plan_data = py::none();
    std::vector<double> plan;
    const collocation::Solution* joints = named_.optimal ? named_.optimal->whole_body_plan() : nullptr;
    if (named_.optimal) plan_csv_values(0, named_.optimal->plan(), named_.optimal->plan_forces(), plan, joints);
    if (named_.mpc)
      for (std::size_t k = 0; k < named_.mpc->plans().size(); ++k)
        plan_csv_values(static_cast<int>(k), named_.mpc->plans()[k], named_.mpc->plan_forces(named_.mpc->plans()[k]),
                        plan);
    if (named_.optimal || (named_.mpc && named_.mpc->keep_plans)) {
      const std::vector<std::string>& cols = plan_csv_columns(joints != nullptr);
      py::array pd = rows_array(std::move(plan), cols.size());
      r.plan = column_views(pd, cols);
      r.plan_data = pd;
    }
    return r;
  }

  const Walk& walk() const { return *walk_; }
  const Config& config() const { return cfg_; }
  std::string controller_name() const { return controller_->name(); }

 private:
  /// Marks the walk failed unless the scope ends with ok set (an exception left it).
  struct Guard {
    explicit Guard(bool& failed) : failed_(failed) {}
    ~Guard() {
      if (!ok) failed_ = true;
    }
    bool& failed_;
    bool ok = false;
  };
  void check_usable() const {
    if (failed_)
      throw std::runtime_error("this walk stopped at an error (its controller raised); make a new Walk");
  }

  Config cfg_;
  bool record_;
  NamedController named_;
  py::object py_controller_;  // keeps a Python controller alive as long as the walk
  std::unique_ptr<CheckedController> checked_;
  ThrustController* controller_ = nullptr;
  std::vector<double> rows_, values_;
  std::optional<py::array> final_data_;
  bool failed_ = false;
  std::unique_ptr<Walk> walk_;
};

void bind_walk(py::module_& m) {
  py::class_<ThrustCommand>(m, "ThrustCommand", "What a thrust controller asks of the EDFs for one control period.")
      .def(py::init([](const py::object& forces_N, const py::object& wanted, bool saturated) {
             ThrustCommand c;
             if (!forces_N.is_none()) c.forces_N = forces_N.cast<Vec4<double>>();
             if (!wanted.is_none()) c.wanted = wanted.cast<Vec4<double>>();
             c.saturated = saturated;
             return c;
           }),
           py::arg("forces_N") = py::none(), py::arg("wanted") = py::none(), py::arg("saturated") = false,
           "forces_N: the EDF forces (4,) [N], FR HR FL HL, each in [0, max_force]; wanted: the wrench asked "
           "for (f_z [N], m_x, m_y, m_z [N m]) in body axes (4,); saturated: the wish was beyond the EDFs.")
      .def_readwrite("forces_N", &ThrustCommand::forces_N, "EDF forces (4,) [N], FR HR FL HL.")
      .def_readwrite("wanted", &ThrustCommand::wanted, "The wrench asked for (f_z, m_x, m_y, m_z) (4,), body axes.")
      .def_readwrite("saturated", &ThrustCommand::saturated, "Whether the wish was beyond what the EDFs can make.")
      .def("__repr__", [](const ThrustCommand& c) {
        return "<hrom.ThrustCommand forces_N " + py::repr(py::cast(c.forces_N)).cast<std::string>() +
               (c.saturated ? ", saturated>" : ">");
      });

  py::class_<ThrustController, PyThrustController>(
      m, "ThrustController",
      "A thrust controller. Subclass it in Python (call super().__init__()) and define compute(x, t), "
      "called once per control period with the measured state x (36,) and the time t [s]; it returns a "
      "ThrustCommand or the four EDF forces [N], FR HR FL HL, each within [0, max_force]. name() defaults "
      "to the class name. The walk holds the GIL only during these calls.")
      .def(py::init<>())
      .def("name", &ThrustController::name, "The controller's name, as the summary's 'controller' shows it.")
      .def("compute", &ThrustController::compute, py::arg("x"), py::arg("t"),
           "The command for state x (36,) at time t [s].");
  // The C++ controllers are final in Python too: a subclass's compute() would never be called.
  py::class_<NoThrust, ThrustController>(m, "NoThrust", py::is_final(), "EDFs off.").def(py::init<>());
  py::class_<PdThrust, ThrustController>(m, "PdThrust", py::is_final(),
                                         "The paper's PD thrust controller with a config's pd.* gains (hrom-walk's pd).")
      .def(py::init([](const Config& c) { return PdThrust(c.model, c.pd); }), py::arg("config"))
      .def("wanted_wrench", &PdThrust::wanted_wrench, py::arg("x"),
           "The wanted (f_z [N], m_x, m_y, m_z [N m]) (4,) for state x (36,), before allocation.");

  py::class_<WalkRun>(m, "WalkRun",
                      "A walk's result: run['base_x'] or run.base_x is a column (a view into run.data), named as "
                      "hrom-walk's CSV columns; run.summary is its --summary line as a dict; run.plan the plan "
                      "rows of optimal and mpc (the --plan CSV's columns), else None.")
      .def_readonly("data", &WalkRun::data, "The rows (n, len(columns)): one per output period and the last instant.")
      .def_property_readonly("columns", [](const WalkRun& r) { return py::list(r.columns.attr("keys")()); },
                             "The column names, in the CSV's order.")
      .def_readonly("summary", &WalkRun::summary, "The summary's keys and values (JSON null is None).")
      .def_readonly("plan", &WalkRun::plan,
                    "optimal and mpc: {column: array} of the plan rows (solve, knot, t, body state, sigma, wrench, "
                    "EDF forces, t_f), views into plan_data; None otherwise.")
      .def_readonly("plan_data", &WalkRun::plan_data, "The plan rows (n, len(plan)), or None.")
      .def("__getitem__", [](const WalkRun& r, const std::string& name) {
             if (!r.columns.contains(name)) throw py::key_error("no column '" + name + "' (see WalkRun.columns)");
             return r.columns[py::str(name)];
           },
           py::arg("name"), "The column `name` (n,), a view into data.")
      .def("__getattr__", [](const WalkRun& r, const std::string& name) {
             if (!r.columns.contains(name)) throw py::attribute_error("WalkRun has no column or attribute '" + name + "'");
             return r.columns[py::str(name)];
           })
      .def("__contains__", [](const WalkRun& r, const std::string& name) { return r.columns.contains(name); })
      .def("__len__", [](const WalkRun& r) { return r.data.shape(0); }, "The number of rows.")
      .def("__repr__", [](const WalkRun& r) {
        return "<hrom.WalkRun " + std::to_string(r.data.shape(0)) + " rows, controller " +
               py::str(r.summary["controller"]).cast<std::string>() + ", distance_m " +
               py::repr(r.summary["distance_m"]).cast<std::string>() + ">";
      });

  py::class_<PyWalk>(m, "Walk",
                     "One closed-loop walk, stepped from Python or run to its end (C++'s hrom::Walk). The GIL is "
                     "released while it steps; a Python controller's compute() takes it back for its call. One "
                     "Walk must not be stepped from two threads at once; separate Walks run in parallel.")
      .def(py::init<const py::object&, const py::object&, const py::object&, bool, bool>(),
           py::arg("controller") = "mpc", py::arg("config") = py::none(), py::arg("overrides") = py::none(),
           py::arg("record") = true, py::arg("keep_plans") = true,
           "controller: 'none', 'pd', 'optimal' (its plan is solved here) or 'mpc', or a ThrustController; "
           "config: None (the default file), a path or a Config; overrides as load_config() takes them; "
           "record: keep the rows (sim.output_rate and the last instant); keep_plans: mpc keeps every plan. "
           "Raises OptionError (a bad key or value, a foot out of reach) and PlanNotConverged with the CLI's "
           "messages.")
      .def("step", &PyWalk::step, py::arg("n") = 1,
           "n RK4 steps of sim.dt (fewer when the walk ends); False once the walk is over (sim.duration or a fall).")
      .def("step_period", &PyWalk::step_period,
           "One control period: steps_per_period RK4 steps, the controller called at the first. False once over.")
      .def("run", &PyWalk::run, "Steps to the end and returns result().")
      .def("result", &PyWalk::result,
           "The rows so far and the summary (its metrics complete once done) as a WalkRun.")
      .def_property_readonly("done", [](const PyWalk& w) { return w.walk().done(); }, "Whether the walk is over.")
      .def_property_readonly("time", [](const PyWalk& w) { return w.walk().time(); }, "Simulated time [s].")
      .def_property_readonly("state", [](const PyWalk& w) { return State(w.walk().state()); },
                             "The state (36,) at time (a copy; layout hrom.STATE).")
      .def_property_readonly("steps", [](const PyWalk& w) { return w.walk().steps(); }, "RK4 steps taken.")
      .def_property_readonly("steps_per_period", [](const PyWalk& w) { return w.walk().steps_per_control_period(); },
                             "RK4 steps per control period.")
      .def_property_readonly("fell", [](const PyWalk& w) { return w.walk().result().fell; },
                             "Whether the walk stopped at a fall (so far).")
      .def_property_readonly("config", &PyWalk::config,
                             "The config walked (optimal: with the gait stretched to the plan's t_f).")
      .def_property_readonly("controller_name", &PyWalk::controller_name, "The controller's name.");

  m.def("walk",
        [](const py::object& controller, const py::object& config, const py::object& overrides, bool keep_plans) {
          return PyWalk(controller, config, overrides, true, keep_plans).run();
        },
        py::arg("controller") = "mpc", py::arg("config") = py::none(), py::arg("overrides") = py::none(),
        py::arg("keep_plans") = true,
        "Run one walk to its end, as hrom-walk does, and return its WalkRun: the rows as the CSV's columns, the "
        "summary dict and (optimal, mpc) the plan. Arguments as Walk's.");
  m.def("retain_freed_memory", &solvers::retain_freed_memory,
        "Make this process keep the memory it frees (glibc's mallopt), as hrom-walk does at start: spares "
        "the MPC's solves their page faults. Process-wide and not undone. False where unsupported.");
}

}  // namespace hrom::python
