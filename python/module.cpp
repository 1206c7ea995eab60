// The C++ half of the Python package `ecpd` (CONTRACT.md, "Python"): each function translates
// its arguments to a library call and the result back; python/ecpd/__init__.py builds the
// user-facing objects (dicts, numpy columns, pandas) around it. Errors: ecpd's InputError is
// Python's ValueError with the same message, NumericalError is ecpd.NumericalError. The GIL is
// released while a scenario, a campaign or a tuning runs.
#include <fmt/format.h>
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <memory>
#include <optional>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "common/errors.h"
#include "common/paths.h"
#include "ecpd/version.h"
#include "falsification/falsify.h"
#include "falsification/falsify_output.h"
#include "model/armature.h"
#include "model/robot_model.h"
#include "model/urdf_chain.h"
#include "reports/atomic_file.h"
#include "reports/numeric_csv.h"
#include "reports/simulation_output.h"
#include "reports/tuning_output.h"
#include "reports/verification_output.h"
#include "simulation/closed_loop.h"
#include "simulation/scenario.h"
#include "tuning/tune_run.h"
#include "tuning/tuning_spec.h"
#include "verification/campaign.h"

namespace py = pybind11;
using ecpd::model::RobotModel;

namespace {

// A 1-D float64 copy of an array-like; ValueError naming the argument otherwise. Lengths and
// finiteness are the library's checks (RobotModel::checkJointVector).
Eigen::VectorXd vectorArgument(const py::handle& value, const char* name) {
  auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(value);
  if (!a) throw py::value_error(fmt::format("{}: expected a 1-D sequence of numbers", name));
  if (a.ndim() != 1) {
    std::vector<std::string> shape;
    for (py::ssize_t d = 0; d < a.ndim(); ++d) shape.push_back(std::to_string(a.shape(d)));
    throw py::value_error(
        fmt::format("{}: expected a 1-D array, got shape ({})", name, fmt::join(shape, ", ")));
  }
  return Eigen::Map<const Eigen::VectorXd>(a.data(), a.size());
}

Eigen::VectorXd jointArgument(const RobotModel& robot, const py::handle& value, const char* name) {
  Eigen::VectorXd v = vectorArgument(value, name);
  robot.checkJointVector(v, name);
  return v;
}

// What a Python Model holds: the immutable model and one workspace for its queries (a Python
// call holds the GIL, so no two threads use the workspace at once).
struct PyModel {
  explicit PyModel(std::shared_ptr<const RobotModel> m) : model(std::move(m)), ws(*model) {}
  std::shared_ptr<const RobotModel> model;
  ecpd::model::RobotWorkspace ws;
};

// jointQuery's binding: one py::handle per index I of the arguments.
template <std::size_t>
using Handle = py::handle;

template <class Query, std::size_t... I>
auto overJointVectors(Query query, std::index_sequence<I...>) {
  return [query](PyModel& p, Handle<I>... values) {
    static constexpr const char* kNames[] = {"q", "qd", "tau"};
    return query(p.ws, jointArgument(*p.model, values, kNames[I])...);
  };
}

// A query of the model over N joint vectors for Python: the arguments, q, qd and tau in this
// order, checked as the model's joint vectors (jointArgument), then query(workspace, q, …).
template <std::size_t N, class Query>
auto jointQuery(Query query) {
  static_assert(N >= 1 && N <= 3, "q, qd, tau");
  return overJointVectors(query, std::make_index_sequence<N>());
}

Eigen::Vector3d pointArgument(const py::handle& value, const char* name) {
  const Eigen::VectorXd v = vectorArgument(value, name);
  if (v.size() != 3 || !v.allFinite())
    throw py::value_error(
        fmt::format("{}: {} values, expected 3 finite numbers (x, y, z in m, in the link's frame)",
                    name, v.size()));
  return v;
}

// A query at a point fixed on a link for Python: (link, point in the link's frame in m, q),
// checked, then query(workspace, q, link, point).
template <class Query>
auto atAPointOnALink(Query query) {
  return [query](PyModel& p, const std::string& link, py::handle point, py::handle q) {
    return query(p.ws, jointArgument(*p.model, q, "q"), link, pointArgument(point, "point"));
  };
}

std::unique_ptr<PyModel> makeModel(const std::optional<std::string>& urdf, const std::string& base,
                                   const std::string& tip, const py::object& armature,
                                   const py::handle& gravity) {
  ecpd::model::ChainOptions options;
  options.base = base;
  options.tip = tip;
  const Eigen::VectorXd g = vectorArgument(gravity, "gravity");
  if (g.size() != 3 || !g.allFinite())
    throw py::value_error(
        fmt::format("gravity: {} values, expected 3 finite numbers (x, y, z in m/s²)", g.size()));
  options.gravity = g;
  ecpd::model::Chain chain =
      ecpd::model::loadUrdfChain(urdf ? *urdf : ecpd::bundledFile(ecpd::kBundledUrdf), options);
  if (!armature.is_none()) {  // kg·m², one number for every joint or one per joint (CONTRACT.md)
    Eigen::VectorXd a = py::isinstance<py::float_>(armature) || py::isinstance<py::int_>(armature)
                            ? Eigen::VectorXd::Constant(chain.dof(), armature.cast<double>())
                            : vectorArgument(armature, "armature");
    ecpd::model::setArmature(chain, a, "armature");
  }
  return std::make_unique<PyModel>(std::make_shared<const RobotModel>(std::move(chain)));
}

// The gravity the model takes when none is given (the C++ default), as Python shows it.
std::vector<double> defaultGravity() {
  const Eigen::Vector3d g = ecpd::model::ChainOptions().gravity;
  return {g.x(), g.y(), g.z()};
}

// Columns of a CSV the library writes, as numpy arrays by name (the values exactly as in the
// file the command line writes).
py::dict columns(const ecpd::reports::NumericCsv& csv) {
  py::dict out;
  for (std::size_t k = 0; k < csv.names.size(); ++k)
    out[py::str(csv.names[k])] = py::array_t<double>(csv.columns[k].size(), csv.columns[k].data());
  return out;
}

ecpd::simulation::Scenario scenarioArgument(const std::string& text, bool is_path,
                                            const std::vector<std::string>& overrides) {
  return is_path ? ecpd::simulation::loadScenario(text, overrides)
                 : ecpd::simulation::parseScenario(text, "<dict>", overrides);
}

// Returns (trace columns, budget columns, summary.json text, failure or "").
py::tuple simulate(const std::string& scenario_text, bool is_path,
                   const std::vector<std::string>& overrides,
                   const std::optional<std::string>& out) {
  ecpd::reports::NumericCsv trace, budget;
  std::string summary, failure;
  {
    py::gil_scoped_release release;
    const ecpd::simulation::Scenario scenario = scenarioArgument(scenario_text, is_path, overrides);
    std::optional<ecpd::reports::OutputFolder> folder;  // replaced whole, as the command line does
    if (out) folder.emplace(*out);
    const ecpd::simulation::RunResult run = ecpd::simulation::runScenario(scenario);
    if (folder) ecpd::reports::writeSimulation(folder->staging(), scenario, run), folder->commit();
    trace = ecpd::reports::parseNumericCsv(ecpd::reports::traceCsv(run), "trace.csv");
    budget = ecpd::reports::parseNumericCsv(ecpd::reports::budgetCsv(run), "budget.csv");
    summary = ecpd::reports::summaryJson(scenario, run).dump();
    failure = run.summary.failure;
  }
  return py::make_tuple(columns(trace), columns(budget), summary, failure);
}

// Returns (verification.json text, whether an integrator gave up somewhere).
std::tuple<std::string, bool> verify(const std::string& path,
                                     const std::vector<std::string>& overrides,
                                     const std::optional<std::string>& out, unsigned threads) {
  py::gil_scoped_release release;
  const ecpd::verification::Campaign campaign = ecpd::verification::loadCampaign(path, overrides);
  std::optional<ecpd::reports::OutputFolder> folder;
  if (out) folder.emplace(*out);
  // With an output folder, each scenario's folder is written inside the pool as its runs end.
  const ecpd::verification::CampaignOutcome outcome =
      folder ? ecpd::reports::runAndWriteVerification(folder->staging(), campaign, threads)
             : ecpd::verification::runCampaign(campaign, threads);
  if (folder) folder->commit();
  return {ecpd::reports::verificationJson(campaign, outcome).dump(), outcome.numerical_failure};
}

// Returns (tuning.json text, what went wrong numerically or "").
std::tuple<std::string, std::string> tune(const std::string& path,
                                          const std::optional<std::string>& out, unsigned threads) {
  py::gil_scoped_release release;
  const ecpd::tuning::TuningSpec spec = ecpd::tuning::loadTuningSpec(path);
  std::optional<ecpd::reports::OutputFolder> folder;
  if (out) folder.emplace(*out);
  const ecpd::tuning::TuneOutcome outcome = ecpd::tuning::runTuning(spec, threads);
  if (folder) ecpd::reports::writeTuning(folder->staging(), spec, outcome), folder->commit();
  std::string failure;
  if (!outcome.optimizer_succeeded)
    failure = fmt::format("the optimization did not succeed: Ipopt {}: {}", outcome.result.status,
                          outcome.result.message);
  else if (outcome.verification.numerical_failure)
    failure = "numerical failure in the re-verification";
  return {ecpd::reports::tuningJson(spec, outcome).dump(), failure};
}

}  // namespace

// Returns falsification.json's text. A falsification always has a folder: runs.sqlite is its
// record of finished runs (and what --resume reads).
std::string falsify(const std::string& path, const std::string& out,
                    std::optional<std::size_t> runs, std::optional<std::uint64_t> seed, bool resume,
                    unsigned threads) {
  py::gil_scoped_release release;
  const ecpd::falsification::Distributed world;  // one process: not started by mpirun
  const ecpd::falsification::FalsifySpec spec =
      ecpd::falsification::loadFalsifySpec(path, runs, seed);
  ecpd::reports::prepareOutputDirectory(out);
  ecpd::falsification::FalsifyOptions options;
  options.out = out;
  options.resume = resume;
  options.quiet = true;
  options.threads = threads;
  const ecpd::falsification::FalsifyOutcome outcome =
      ecpd::falsification::runFalsification(spec, options, world);
  ecpd::falsification::writeFalsification(out, spec, outcome);
  return ecpd::falsification::falsificationJson(spec, outcome).dump();
}

PYBIND11_MODULE(_ecpd, m) {
  m.doc() = "ecpd's library: the robot model's dynamics, scenarios, campaigns, tuning";
  m.attr("__version__") = ecpd::kVersion;
  m.attr("git_revision") = ecpd::kGitRevision;

  static py::exception<ecpd::NumericalError> numerical_error(m, "NumericalError",
                                                             PyExc_RuntimeError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const ecpd::InputError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const ecpd::NumericalError& e) {
      numerical_error(e.what());
    }
  });

  py::class_<PyModel>(m, "Model",
                      "A URDF chain from base to tip as a rigid-body model (SI units, rad)")
      .def(py::init(&makeModel), py::arg("urdf") = py::none(),
           py::arg("base") = ecpd::model::ChainOptions().base,
           py::arg("tip") = ecpd::model::ChainOptions().tip, py::arg("armature") = py::none(),
           py::arg("gravity") = defaultGravity(),
           "Loads the URDF (default: the bundled TALOS right arm) between base and tip")
      .def_property_readonly("joints",
                             [](const PyModel& p) {
                               std::vector<std::string> names;
                               for (const auto& j : p.model->chain().joints)
                                 names.push_back(j.name);
                               return names;
                             })
      .def_property_readonly("dof", [](const PyModel& p) { return p.model->dof(); })
      .def("mass_matrix", jointQuery<1>([](auto& r, const auto& q) { return r.massMatrix(q); }),
           py::arg("q"), "M(q), n×n, kg·m²")
      .def("gravity", jointQuery<1>([](auto& r, const auto& q) { return r.gravity(q); }),
           py::arg("q"), "G(q), the joint torques that hold the chain against gravity, N·m")
      .def("coriolis",
           jointQuery<2>([](auto& r, const auto& q, const auto& qd) { return r.coriolis(q, qd); }),
           py::arg("q"), py::arg("qd"), "C(q, qd)·qd, Coriolis and centrifugal torques, N·m")
      .def("coriolis_matrix", jointQuery<2>([](auto& r, const auto& q, const auto& qd) {
             return r.coriolisMatrix(q, qd);
           }),
           py::arg("q"), py::arg("qd"), "the Christoffel-consistent C(q, qd), n×n (Ṁ − 2C skew)")
      .def("kinetic_energy", jointQuery<2>([](auto& r, const auto& q, const auto& qd) {
             return r.kineticEnergy(q, qd);
           }),
           py::arg("q"), py::arg("qd"), "T = ½ qdᵀ M(q) qd, J")
      .def("forward_dynamics",
           jointQuery<3>([](auto& r, const auto& q, const auto& qd, const auto& tau) {
             return r.forwardDynamics(q, qd, tau);
           }),
           py::arg("q"), py::arg("qd"), py::arg("tau"),
           "qdd from joint torques tau (N·m) under gravity")
      .def("jacobian",
           atAPointOnALink([](auto& r, const auto& q, const auto& link, const auto& point) {
             return r.pointJacobian(q, link, point);
           }),
           py::arg("link"), py::arg("point"), py::arg("q"),
           "3×n Jacobian of a point fixed on a link (point in the link frame, m): its world "
           "velocity is J·qd")
      .def("point_position",
           atAPointOnALink([](auto& r, const auto& q, const auto& link, const auto& point) {
             return r.pointPosition(q, link, point);
           }),
           py::arg("link"), py::arg("point"), py::arg("q"),
           "the world position of a point fixed on a link, m");

  m.def("_simulate", &simulate, py::arg("scenario"), py::arg("is_path"), py::arg("overrides"),
        py::arg("out"));
  m.def("_verify", &verify, py::arg("campaign"), py::arg("overrides"), py::arg("out"),
        py::arg("threads"));
  m.def("_tune", &tune, py::arg("tuning"), py::arg("out"), py::arg("threads"));
  m.def("_falsify", &falsify, py::arg("spec"), py::arg("out"), py::arg("runs"), py::arg("seed"),
        py::arg("resume"), py::arg("threads"));
}
