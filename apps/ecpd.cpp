// ecpd: the command line (CONTRACT.md). Each subcommand parses its flags and calls the library.
#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include <csignal>
#include <filesystem>
#include <iostream>

#include "apps/cli_values.h"
#include "common/cleanup.h"
#include "common/errors.h"
#include "common/input_file.h"
#include "common/paths.h"
#include "common/progress.h"
#include "ecpd/version.h"
#include "falsification/falsify.h"
#include "falsification/falsify_output.h"
#include "model/armature.h"
#include "model/body_regions.h"
#include "model/robot_model.h"
#include "model/urdf_chain.h"
#include "reports/atomic_file.h"
#include "reports/browser.h"
#include "reports/model_report.h"
#include "reports/simulation_output.h"
#include "reports/tuning_output.h"
#include "reports/verification_output.h"
#include "reports/verification_report.h"
#include "simulation/closed_loop.h"
#include "simulation/scenario.h"
#include "tuning/tune_run.h"
#include "tuning/tuning_spec.h"
#include "verification/campaign.h"

namespace {

struct ModelArgs {
  std::string urdf;
  std::string base = ecpd::model::ChainOptions().base;
  std::string tip = ecpd::model::ChainOptions().tip;
  std::string q;
  std::string qd;
  std::string gravity = fmt::format("{}", fmt::join(ecpd::model::ChainOptions().gravity, ","));
  bool json = false;
  bool repair_inertia = false;
  std::string armature;  // X or CSV, kg·m²
  std::string srdf;
  std::string contact;     // LINK[:x,y,z]
  std::string direction;   // X,Y,Z
  std::string body_model;  // the body-region table (default: the bundled one)
};

void addModelCommand(CLI::App& app, ModelArgs& args) {
  CLI::App* cmd = app.add_subcommand(
      "model", "Load a URDF chain and evaluate its dynamics (M, G, C, Coriolis) at (q, qd)");
  cmd->add_option("--urdf", args.urdf, "URDF file (default: the bundled TALOS right arm)");
  cmd->add_option("--base", args.base, "base link, fixed to the world")->capture_default_str();
  cmd->add_option("--tip", args.tip, "tip link; links rigidly below it ride on it")
      ->capture_default_str();
  cmd->add_option("--q", args.q, "joint positions, comma-separated (rad or m; default 0)");
  cmd->add_option("--qd", args.qd, "joint velocities, comma-separated (default 0)");
  cmd->add_option("--gravity", args.gravity, "gravity in the base frame, m/s²")
      ->capture_default_str();
  cmd->add_flag("--json", args.json, "print JSON (joints, M, G, coriolis, C, ...)");
  cmd->add_flag("--repair-inertia", args.repair_inertia,
                "replace an unphysical composite inertia by the nearest physical one");
  cmd->add_option(
      "--armature", args.armature,
      "reflected rotor inertia, kg·m²: one number (every joint) or one per joint, comma-separated "
      "(overrides --srdf)");
  cmd->add_option("--srdf", args.srdf,
                  "SRDF whose <rotor_params> give the armature (rotor inertia × gear ratio²)");
  cmd->add_option(
      "--contact", args.contact,
      "LINK[:x,y,z]: print the effective mass at that point of the link (m, link frame) and the "
      "permissible speed per ISO/TS 15066 body region");
  cmd->add_option("--direction", args.direction,
                  "X,Y,Z: the world direction of --contact's effective mass (default: the point's "
                  "velocity at --qd)");
  cmd->add_option("--body-model", args.body_model,
                  "body-region table for --contact (default: the bundled one)");
}

// LINK[:x,y,z] of --contact.
std::pair<std::string, Eigen::Vector3d> parseContactPoint(const std::string& text) {
  using namespace ecpd;
  const auto colon = text.find(':');
  const std::string link = text.substr(0, colon);
  if (link.empty())
    throw InputError(fmt::format("--contact '{}': expected LINK or LINK:x,y,z", text));
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  if (colon != std::string::npos) {
    const Eigen::VectorXd p = apps::parseCsvVector(text.substr(colon + 1), "--contact (the point)");
    if (p.size() != 3)
      throw InputError(
          fmt::format("--contact: the point has {} values, expected x,y,z (m)", p.size()));
    point = p;
  }
  return {link, point};
}

int runModel(const ModelArgs& args) {
  using namespace ecpd;
  model::ChainOptions options;
  options.base = args.base;
  options.tip = args.tip;
  options.repair_inertia = args.repair_inertia;
  const Eigen::VectorXd g = apps::parseCsvVector(args.gravity, "--gravity");
  if (g.size() != 3)
    throw InputError(fmt::format("--gravity: {} values, expected 3 (x,y,z in m/s²)", g.size()));
  options.gravity = g;
  const std::string urdf = args.urdf.empty() ? bundledFile(kBundledUrdf) : args.urdf;
  model::Chain chain = model::loadUrdfChain(urdf, options);
  if (!args.srdf.empty())
    model::setArmature(
        chain,
        model::armatureFromRotorParams(model::loadSrdfRotorParams(args.srdf), chain, args.srdf),
        "--srdf");
  if (!args.armature.empty()) {
    const Eigen::VectorXd a = apps::parseCsvVector(args.armature, "--armature");
    model::setArmature(chain, a.size() == 1 ? Eigen::VectorXd::Constant(chain.dof(), a[0]) : a,
                       "--armature");
  }
  const model::RobotModel model(std::move(chain));
  model::RobotWorkspace robot(model);
  const int n = robot.dof();
  const Eigen::VectorXd q =
      args.q.empty() ? Eigen::VectorXd::Zero(n) : apps::parseCsvVector(args.q, "--q");
  const Eigen::VectorXd qd =
      args.qd.empty() ? Eigen::VectorXd::Zero(n) : apps::parseCsvVector(args.qd, "--qd");
  model.checkJointVector(q, "--q");
  model.checkJointVector(qd, "--qd");
  if (!args.contact.empty()) {
    const auto [link, point] = parseContactPoint(args.contact);
    model.pointOnBody(link, point);  // an unknown link is refused here, by name
    Eigen::Vector3d direction = robot.pointJacobian(q, link, point) * qd;
    if (!args.direction.empty()) {
      const Eigen::VectorXd d = apps::parseCsvVector(args.direction, "--direction");
      if (d.size() != 3)
        throw InputError(fmt::format("--direction: {} values, expected X,Y,Z", d.size()));
      direction = d;
    }
    if (!(direction.norm() > 0.0))
      throw InputError(args.direction.empty()
                           ? "--contact: the point does not move at --qd; give --direction X,Y,Z"
                           : "--direction: the zero vector has no direction");
    const model::BodyModel table = model::loadBodyModel(
        args.body_model.empty() ? model::bundledBodyModelPath() : args.body_model);
    if (args.json)
      std::cout << reports::contactReportJson(robot, q, link, point, direction, table).dump(2)
                << "\n";
    else
      std::cout << reports::contactReportText(robot, q, link, point, direction, table);
    return 0;
  }
  if (!args.direction.empty() || !args.body_model.empty())
    throw InputError("--direction and --body-model go with --contact");
  if (args.json)
    std::cout << reports::modelReportJson(robot, q, qd).dump(2) << "\n";
  else
    std::cout << reports::modelReportText(robot, q, qd);
  return 0;
}

struct SimulateArgs {
  std::string scenario;
  std::string out = "out/simulate";
  std::vector<std::string> set;
};

void addSimulateCommand(CLI::App& app, SimulateArgs& args) {
  CLI::App* cmd = app.add_subcommand(
      "simulate", "Run one closed-loop scenario; write trace.csv and summary.json");
  cmd->add_option("scenario", args.scenario, "scenario file (YAML)")->required();
  cmd->add_option("--out", args.out, "output folder")->capture_default_str();
  cmd->add_option("--set", args.set, "override a scenario field: dotted.path=VALUE (repeatable)");
}

int runSimulate(const SimulateArgs& args) {
  using namespace ecpd;
  const simulation::Scenario scenario = simulation::loadScenario(args.scenario, args.set);
  reports::OutputFolder out(args.out);
  const simulation::RunResult run = simulation::runScenario(scenario);
  reports::writeSimulation(out.staging(), scenario, run);
  out.commit();
  const auto& s = run.summary;
  std::cout << fmt::format(
      "{}: peak L {:.4f} J (limit {:g} J), time over limit {:.3f} s, settle {}\n", scenario.name,
      s.peak_energy_J, scenario.controller.law.energy_limit, s.time_over_limit_s,
      s.settle_time_s ? fmt::format("{:.3f} s", *s.settle_time_s) : "never");
  std::cout << fmt::format(
      "{}: {} steps, {} RHS evaluations, {:.3f} s wall; wrote {}/trace.csv and {}/summary.json\n",
      integrators::toString(scenario.method), s.integrator.steps, s.integrator.rhs_evaluations,
      s.wall_s, args.out, args.out);
  if (!s.failure.empty()) {
    std::cerr << "ecpd: numerical failure: " << s.failure
              << " (the trace up to t = " << run.trace.back().t << " s is kept)\n";
    return 3;
  }
  return 0;
}

struct VerifyArgs {
  std::string campaign;
  std::string out = "out/verify";
  std::vector<std::string> set;
  bool quiet = false;
  bool pdf = false;
};

// The flags every long command shares (CONTRACT.md, "Common flags of the long commands").
void addLongRunFlags(CLI::App* cmd, bool& quiet, bool& pdf) {
  cmd->add_flag("--quiet", quiet, "no progress on stderr");
  cmd->add_flag("--pdf", pdf, "also write report.pdf beside report.html (headless Chromium)");
}

void addVerifyCommand(CLI::App& app, VerifyArgs& args) {
  CLI::App* cmd = app.add_subcommand(
      "verify",
      "Run a campaign and check every property; with no file, the bundled thesis campaign");
  cmd->add_option("campaign", args.campaign,
                  "campaign file (YAML); default scenarios/thesis-campaign.yaml");
  cmd->add_option("--out", args.out, "output folder")->capture_default_str();
  cmd->add_option("--set", args.set,
                  "override a field of every scenario: dotted.path=VALUE (repeatable)");
  addLongRunFlags(cmd, args.quiet, args.pdf);
}

int runVerify(const VerifyArgs& args) {
  using namespace ecpd;
  const std::string file =
      args.campaign.empty() ? bundledFile("scenarios/thesis-campaign.yaml") : args.campaign;
  const verification::Campaign campaign = verification::loadCampaign(file, args.set);
  reports::OutputFolder out(args.out);
  verification::CampaignOutcome outcome;
  {
    Progress progress("verify " + campaign.name, campaign.scenarios.size(), args.quiet);
    outcome = reports::runAndWriteVerification(
        out.staging(), campaign, 0, [&](const std::string& name) { progress.finished(name); });
  }
  if (args.pdf) reports::printToPdf(out.staging() + "/report.html", out.staging() + "/report.pdf");
  out.commit();
  int unexpected = 0, total = 0;
  for (const auto& o : outcome.scenarios)
    for (std::size_t i = 0; i < o.properties.size(); ++i) {
      if (o.scenario.role != simulation::Role::Subject) continue;
      ++total;
      if (!verification::asExpected(o.properties[i], o.expected[i])) {
        ++unexpected;
        std::cout << fmt::format("  unexpected: {} {} is {} (expected {}): {}\n", o.scenario.name,
                                 o.properties[i].id, o.properties[i].pass ? "pass" : "fail",
                                 simulation::toString(o.expected[i].status),
                                 o.properties[i].detail);
      }
    }
  std::cout << fmt::format(
      "{}: requirements {}; regression verdict {} ({} of {} subject properties as recorded, {} "
      "scenarios); wrote {}/verification.json and {}/report.html{}\n",
      campaign.name, verification::toString(outcome.requirements),
      verification::toString(outcome.verdict), total - unexpected, total, outcome.scenarios.size(),
      args.out, args.out, args.pdf ? " and report.pdf" : "");
  if (outcome.numerical_failure) {
    std::cerr << "ecpd: numerical failure: an integrator gave up in at least one scenario (see its "
                 "summary.json)\n";
    return 3;
  }
  return outcome.verdict == verification::Verdict::Pass ? 0 : 1;
}

struct ReportArgs {
  std::string dir;
  unsigned threads = 0;
  bool pdf = false;
};

void addReportCommand(CLI::App& app, ReportArgs& args) {
  CLI::App* cmd = app.add_subcommand(
      "report",
      "Rebuild DIR/report.html of an earlier `ecpd verify` or `ecpd tune` from DIR's files alone");
  cmd->add_option("dir", args.dir,
                  "the output folder of ecpd verify (verification.json, one folder per scenario) "
                  "or of ecpd tune "
                  "(tuning.json, verification/, before/)")
      ->required();
  cmd->add_option("--threads", args.threads, "threads drawing the panels (0 = one per core)")
      ->capture_default_str();
  cmd->add_flag("--pdf", args.pdf, "also write report.pdf beside report.html (headless Chromium)");
}

int runReport(const ReportArgs& args) {
  // A tuning folder holds tuning.json and its re-verification in verification/.
  if (std::filesystem::exists(args.dir + "/tuning.json")) {
    ecpd::reports::writeReportFromDirectory(args.dir + "/verification", args.threads);
    ecpd::reports::writeTuningReportFromDirectory(args.dir);
    if (args.pdf) {
      ecpd::reports::printToPdf(args.dir + "/verification/report.html",
                                args.dir + "/verification/report.pdf");
      ecpd::reports::printToPdf(args.dir + "/report.html", args.dir + "/report.pdf");
    }
    std::cout << fmt::format("wrote {}/verification/report.html and {}/report.html{}\n", args.dir,
                             args.dir, args.pdf ? " (and report.pdf beside each)" : "");
    return 0;
  }
  ecpd::reports::writeReportFromDirectory(args.dir, args.threads);
  if (args.pdf) ecpd::reports::printToPdf(args.dir + "/report.html", args.dir + "/report.pdf");
  std::cout << fmt::format("wrote {}/report.html{}\n", args.dir, args.pdf ? " and report.pdf" : "");
  return 0;
}

struct TuneArgs {
  std::string file;
  std::string out = "out/tune";
  bool quiet = false;
  bool pdf = false;
};

void addTuneCommand(CLI::App& app, TuneArgs& args) {
  CLI::App* cmd = app.add_subcommand("tune",
                                     "Tune the law's parameters with Ipopt on the training "
                                     "scenarios, then re-verify on training and validation");
  cmd->add_option("tuning", args.file, "tuning file (YAML), e.g. scenarios/tune-thesis.yaml")
      ->required();
  cmd->add_option("--out", args.out, "output folder")->capture_default_str();
  addLongRunFlags(cmd, args.quiet, args.pdf);
}

int runTune(const TuneArgs& args) {
  using namespace ecpd;
  const tuning::TuningSpec spec = tuning::loadTuningSpec(args.file);
  reports::OutputFolder out(args.out);
  tuning::TuneOutcome outcome;
  {
    Progress progress("tune " + spec.name, tuning::progressSteps(spec), args.quiet);
    outcome = tuning::runTuning(spec, 0, [&](const std::string& step) { progress.finished(step); });
  }
  reports::writeTuning(out.staging(), spec, outcome);
  if (args.pdf) {
    reports::printToPdf(out.staging() + "/verification/report.html",
                        out.staging() + "/verification/report.pdf");
    reports::printToPdf(out.staging() + "/report.html", out.staging() + "/report.pdf");
  }
  out.commit();
  for (const auto& f : outcome.feasibility) std::cout << "feasibility: " << f.message << "\n";
  std::cout << fmt::format(
      "{}: Ipopt {} after {} iterations; objective {:.6g} -> {:.6g}; re-verification {}; "
      "{} simulations, {:.1f} s; wrote {}/tuned.yaml, {}/tuning.json and {}/report.html\n",
      spec.name, outcome.result.status, outcome.result.iterations, outcome.result.objective_start,
      outcome.optimizer_succeeded ? outcome.result.objective_final : outcome.result.objective_best,
      verification::toString(outcome.verification.verdict), outcome.simulations, outcome.wall_s,
      args.out, args.out, args.out);
  if (!outcome.optimizer_succeeded) {
    std::cerr << "ecpd: the optimization did not succeed: Ipopt " << outcome.result.status << ": "
              << outcome.result.message
              << " (the best point found is in tuned.yaml and tuning.json)\n";
    return 3;
  }
  if (outcome.verification.numerical_failure) {
    std::cerr
        << "ecpd: numerical failure in the re-verification (see verification/*/summary.json)\n";
    return 3;
  }
  return outcome.verification.verdict == verification::Verdict::Pass ? 0 : 1;
}

struct FalsifyArgs {
  std::string spec;
  std::string out = "out/falsify";
  std::optional<std::size_t> runs;
  std::optional<std::uint64_t> seed;
  unsigned threads = 0;
  bool resume = false, quiet = false, pdf = false;
};

void addFalsifyCommand(CLI::App& app, FalsifyArgs& args) {
  CLI::App* cmd = app.add_subcommand(
      "falsify",
      "Sample a class of pushes, bound the violation probability, search for the worst push");
  cmd->add_option("spec", args.spec,
                  "falsification spec (YAML), e.g. scenarios/falsify-thesis.yaml")
      ->required();
  cmd->add_option("--out", args.out, "output folder")->capture_default_str();
  cmd->add_option("--runs", args.runs, "sampled runs (overrides sampling.runs)");
  cmd->add_option("--seed", args.seed, "design seed (overrides sampling.seed)");
  cmd->add_option("--threads", args.threads, "threads per process (0 = one per core)")
      ->capture_default_str();
  cmd->add_flag("--resume", args.resume, "complete an interrupted run from DIR/runs.sqlite");
  cmd->add_flag("--quiet", args.quiet, "no progress on stderr");
  cmd->add_flag("--pdf", args.pdf, "also write DIR/report.pdf");
}

int runFalsify(const FalsifyArgs& args) {
  using namespace ecpd;
  const falsification::Distributed world;  // MPI when started by mpirun
  const falsification::FalsifySpec spec =
      falsification::loadFalsifySpec(args.spec, args.runs, args.seed);
  if (world.rank() == 0)
    reports::prepareOutputDirectory(args.out);  // --resume: runs.sqlite must be there
  world.barrier();
  falsification::FalsifyOptions options;
  options.out = args.out;
  options.resume = args.resume;
  options.quiet = args.quiet;
  options.threads = args.threads;
  const falsification::FalsifyOutcome outcome =
      falsification::runFalsification(spec, options, world);
  if (world.rank() != 0) return 0;
  falsification::writeFalsification(args.out, spec, outcome);
  if (args.pdf) reports::printToPdf(args.out + "/report.html", args.out + "/report.pdf");
  std::cout << falsification::coverageStatement(spec, outcome) << "\n";
  std::cout << fmt::format("wrote {0}/falsification.json, {0}/report.html, {0}/runs.sqlite{1}\n",
                           args.out,
                           outcome.worst ? fmt::format(", {}/worst/scenario.yaml", args.out) : "");
  if (outcome.failed == spec.runs && outcome.search.empty()) return 3;
  const bool violated =
      outcome.violations > 0 || (outcome.worst && outcome.worst->robustness < 0.0);
  return violated ? 1 : 0;
}

}  // namespace

// Every message is one line: a newline or a control character from a file or a library
// would otherwise break it (or reach the terminal as an escape sequence).
std::string oneLine(const std::string& message) { return ecpd::printableForMessage(message, 2000); }

int main(int argc, char** argv) {
  ecpd::removeTemporariesOnSignals();  // before any thread starts
  std::signal(SIGXFSZ,
              SIG_IGN);  // a file-size limit (ulimit -f) fails a write with a message, not a kill
  CLI::App app{"ecpd: verification, tuning and reports for energy-limiting adaptive PD control"};
  app.set_version_flag("--version",
                       fmt::format("ecpd {} ({})", ecpd::kVersion, ecpd::kGitRevision));
  app.require_subcommand(1);
  ModelArgs model_args;
  addModelCommand(app, model_args);
  SimulateArgs simulate_args;
  addSimulateCommand(app, simulate_args);
  VerifyArgs verify_args;
  addVerifyCommand(app, verify_args);
  TuneArgs tune_args;
  addTuneCommand(app, tune_args);
  ReportArgs report_args;
  addReportCommand(app, report_args);
  FalsifyArgs falsify_args;
  addFalsifyCommand(app, falsify_args);
  std::string names;
  bool known = false;
  for (const auto* sub : app.get_subcommands({})) {
    names += (names.empty() ? "" : ", ") + sub->get_name();
    known = known || (argc > 1 && sub->get_name() == argv[1]);
  }
  if (argc > 1 && argv[1][0] != '-' && !known) {
    std::cerr << "ecpd: unknown command '" << oneLine(argv[1]) << "'; expected one of: " << names
              << " (ecpd --help)\n";
    return 2;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    const CLI::App* sub = nullptr;
    for (const auto* s : app.get_subcommands()) sub = s;
    std::cerr << "ecpd: " << (sub ? sub->get_name() + ": " : std::string()) << oneLine(e.what())
              << " (see ecpd " << (sub ? sub->get_name() + " " : std::string()) << "--help)\n";
    return 2;
  }
  try {
    if (app.got_subcommand("model")) return runModel(model_args);
    if (app.got_subcommand("simulate")) return runSimulate(simulate_args);
    if (app.got_subcommand("verify")) return runVerify(verify_args);
    if (app.got_subcommand("tune")) return runTune(tune_args);
    if (app.got_subcommand("report")) return runReport(report_args);
    if (app.got_subcommand("falsify")) return runFalsify(falsify_args);
  } catch (const ecpd::InputError& e) {
    std::cerr << "ecpd: " << oneLine(e.what()) << "\n";
    return 2;
  } catch (const ecpd::NumericalError& e) {
    std::cerr << "ecpd: numerical failure: " << oneLine(e.what()) << "\n";
    return 3;
  } catch (const ecpd::ResourceError& e) {
    std::cerr << "ecpd: " << oneLine(e.what()) << "\n";
    return 3;
  } catch (const std::filesystem::filesystem_error& e) {
    std::cerr << "ecpd: " << oneLine(e.path1().string()) << ": " << oneLine(e.code().message())
              << "\n";
    return 2;
  } catch (const std::bad_alloc&) {
    std::cerr << "ecpd: out of memory\n";
    return 3;
  } catch (const std::exception& e) {
    std::cerr << "ecpd: internal error: " << oneLine(e.what()) << "\n";
    return 3;
  }
  return 2;
}
