#pragma once
// A closed-loop scenario (CONTRACT.md, "Scenario file"): read from YAML, with `--set`
// overrides, validated completely before anything runs.
#include <yaml-cpp/yaml.h>
#include <Eigen/Core>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "controller/controller.h"
#include "integrators/integrator.h"
#include "model/body_regions.h"
#include "model/chain.h"
#include "model/robot_model.h"
#include "model/urdf_chain.h"

namespace ecpd::simulation {

// Limits on a run (README, "Limits"), checked when the scenario is read.
inline constexpr double kMaxRate_hz = 1e6;                 // control ticks of 1 µs at the fastest
inline constexpr long kMaxTicks = 2000000;                 // rows of trace.csv (2000 s at 1 kHz)
inline constexpr double kContinuousOutputPeriod_s = 1e-3;  // the continuous-time law's rows
// The trace itself is on disk (trace.h): its space is claimed when the run starts.

enum class ForceProfile {
  Step,   // full magnitude on [start, end), after an optional linear rise of `rise` seconds
  Ramp,   // linear from 0 at start to the magnitude at end, then off (the gradual push)
  Pulse,  // half sine on [start, end]
};

struct ForceDisturbance {
  std::string link;
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  // in the link's frame, m
  // Direction: a world unit vector, or the tangent of a joint (fixed at the force's onset):
  // the direction in which a force at the point turns that joint positively fastest.
  std::string tangent_of;  // joint name, or empty
  Eigen::Vector3d world_direction = Eigen::Vector3d::Zero();
  double magnitude = 0.0;                     // N; negative pushes the other way
  double start = 0.0, end = 0.0, rise = 0.0;  // s
  ForceProfile profile = ForceProfile::Step;

  // The magnitude (N, signed) at time t.
  double magnitudeAt(double t) const;
  // The times at which the force, or its slope, jumps: the integrator restarts there.
  std::vector<double> switchTimes() const;
};

struct ReferenceStep {
  double t = 0.0;
  Eigen::VectorXd q;
};

enum class SettleRelativeTo {
  Reference,   // band × |q_ref| of the joint (rad; band itself where q_ref = 0)
  Deflection,  // band × the joint's largest |q − q_ref| after the first disturbance began
};

struct SettleSpec {
  std::string joint;
  double band = 0.02;
  SettleRelativeTo relative_to = SettleRelativeTo::Reference;
};

// A subject decides the verdicts; a baseline is run and shown for comparison only.
enum class Role { Subject, Baseline };
// What a property of a subject is expected to come out as (the regression verdict's reference).
enum class Expectation { Pass, Fail };
const char* toString(Role role);                // "subject" | "baseline"
const char* toString(Expectation expectation);  // "pass" | "fail"

// One `expect` entry: the outcome recorded for a property, and why it is that.
struct Expect {
  Expectation status = Expectation::Pass;
  std::string why;  // never empty for an entry of the file; empty for the default (pass)
};

// `contacts:` (CONTRACT.md): a point of a link where the robot may touch a person, the body
// region it would touch and how; property contact_energy holds ½ μ v² there to the region's
// L_max.
struct ContactPoint {
  std::string link;
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  // in the link's frame, m
  model::BodyRegion region;                         // from the scenario's body-region table
  model::ContactType contact = model::ContactType::Transient;
  double energy_limit_J = 0.0;  // the region's L_max = F²/(2k) for `contact`
};

struct Scenario {
  std::string source;  // the file, for messages and provenance
  std::string name;
  Role role = Role::Subject;
  std::map<std::string, Expect> expect;  // property id -> expectation; absent: pass
  // model
  std::string urdf;  // resolved path
  std::string base = model::ChainOptions().base;
  std::string tip = model::ChainOptions().tip;
  bool joint_friction = false;  // joint_friction: urdf
  bool joint_stops = true;      // joint_stops: urdf
  double mass_scale = 1.0;
  // model.armature / model.srdf: the reflected rotor inertia per joint (kg·m²; zeros without
  // either), for the plant and the controller's model alike. srdf: the resolved file, or empty.
  Eigen::VectorXd armature;
  std::string srdf;
  // Per joint of the chain: a continuous joint, whose error q − q_ref wraps to [−π, π] (as the
  // controller forms it). Empty (a scenario built by hand): none wraps.
  std::vector<bool> wraps;
  // Where controller.law.energy_limit came from: "value", or "body_region:REGION:CONTACT".
  std::string energy_limit_source = "value";
  std::string body_model;  // the body-region table read (a path), or empty when none was needed
  std::vector<ContactPoint> contacts;
  // controller: the law's parameters and options as the controller takes them (the URDF's
  // effort and position limits are added when the run starts, from the scenario's model)
  controller::ControllerConfig controller;
  // initial state and reference
  Eigen::VectorXd q0, qd0, q_ref;
  std::vector<ReferenceStep> reference_steps;
  std::vector<ForceDisturbance> disturbances;
  double duration = 0.0;
  std::optional<SettleSpec> settle;
  // Without integrator.method: defaultMethod(controller), set when the file is read.
  integrators::Method method = integrators::Method::CvodeBdf;
  integrators::Tolerances tolerances;

  // Seconds between rows of the trace: the control period, or kContinuousOutputPeriod_s for
  // the continuous-time law; the run has ticks() of them (duration is a whole number of them).
  double outputPeriod() const;
  long ticks() const;
  // The reference in force at time t (steps apply from their time on).
  const Eigen::VectorXd& referenceAt(double t) const;
  // The end of the last disturbance (0 with none): settle time counts from here.
  double lastDisturbanceEnd() const;
};

// Reads and validates. `overrides` are "dotted.path=VALUE" strings (--set), VALUE in YAML
// syntax, applied before validation. Joint-vector fields are checked against the joint names
// of the scenario's own model, so the model is loaded here (names only). Throws InputError
// naming the file and the field.
// One "dotted.path=VALUE" assignment (--set) applied to a scenario's YAML tree, as parseScenario
// applies its overrides (the falsifier builds each drawn scenario this way). Throws InputError.
void applyOverride(YAML::Node root, const std::string& assignment, const std::string& source);

// The method a scenario gets when its file names none, from the measured table in
// ARCHITECTURE.md ("Performance"): the sampled law's right-hand side is not stiff within a tick
// and jumps at every tick, so a one-step explicit method that keeps its step across ticks
// (arkode-erk) is 4–6× faster than BDF restarted each tick; the continuous-time law carries the
// wrist's stiff damping mode (kd·λmax(M⁻¹) ≈ 3,000 s⁻¹), where BDF (cvode-bdf) takes the fewest
// evaluations.
integrators::Method defaultMethod(const controller::ControllerConfig& controller);

Scenario loadScenario(const std::string& path, const std::vector<std::string>& overrides = {});
Scenario parseScenario(const std::string& yaml_text, const std::string& source,
                       const std::vector<std::string>& overrides = {});

// The model the scenario names (URDF, base, tip) with its armature: the controller's. The
// plant's is the same with every body's mass and inertia × mass_scale. Both are shared by every
// scenario and thread that names the same (model/model_cache.h); each user makes its own
// model::RobotWorkspace.
std::shared_ptr<const model::RobotModel> controllerModel(const Scenario& scenario);
std::shared_ptr<const model::RobotModel> plantModel(const Scenario& scenario);

}  // namespace ecpd::simulation
