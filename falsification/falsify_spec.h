#pragma once
// A falsification spec (CONTRACT.md, "Falsification spec (YAML) and `ecpd falsify`"): a base
// scenario, the class of pushes, start poses and scenario fields drawn around it, the
// requirements (robustness values, positive when met), the sampling design and the search.
// Validated completely when read; each member of the class is built as a scenario YAML tree and
// parsed by simulation::parseScenario, the one validation path of scenarios.
#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "simulation/scenario.h"

namespace ecpd::falsification {

// One coordinate of the class. A drawn dimension takes u ∈ [0, 1) of the design; a fixed one
// (lo == hi, or a single choice) takes no coordinate.
struct Dimension {
  enum class Map { Linear, CosPolar };  // CosPolar: uniform on a spherical cap (polar angle, deg)
  std::string name;                     // its column in runs.sqlite and key in falsification.json
  std::string unit;                     // "N", "s", "m", "rad", "deg", "" (names, scenario fields)
  double lo = 0.0, hi = 0.0;            // continuous dimensions
  std::vector<std::string> choices;     // categorical dimensions (links, joints, profiles)
  Map map = Map::Linear;
  bool categorical() const { return !choices.empty(); }
  bool drawn() const { return categorical() ? choices.size() > 1 : hi > lo; }
  // The value at u (for a categorical dimension, the index of the choice, as a double).
  double value(double u) const;
  static Dimension continuous(std::string name, std::string unit, double lo, double hi) {
    Dimension d;
    d.name = std::move(name);
    d.unit = std::move(unit);
    d.lo = lo;
    d.hi = hi;
    return d;
  }
  static Dimension named(std::string name, std::vector<std::string> choices) {
    Dimension d;
    d.name = std::move(name);
    d.choices = std::move(choices);
    return d;
  }
};

enum class DirectionMode { Tangent, Cone };

struct FalsifySpec {
  std::string source;  // the spec file
  std::string name;
  YAML::Node base;  // the base scenario's tree (model.urdf made absolute, expect removed)
  std::string base_source;
  simulation::Scenario base_scenario;  // the base as parsed (its chain's names, its limits)
  std::vector<std::string> joint_names;
  // Every dimension in a fixed order: magnitude, onset, duration, rise, profile, link, point_x,
  // point_y, point_z, then tangent_of (Tangent) or direction_polar_deg, direction_azimuth_deg
  // (Cone), then one q0.<joint> per joint, then each parameter by its dotted path.
  std::vector<Dimension> dims;
  DirectionMode direction = DirectionMode::Tangent;
  Eigen::Vector3d cone_axis = Eigen::Vector3d::UnitZ();  // world frame, unit
  bool draw_initial_q = false;  // initial_q given: the q0.<joint> dimensions replace the base pose
  std::size_t first_parameter = 0;        // index in dims of the first `parameters` entry
  std::vector<std::string> requirements;  // "energy"
  std::string design = "sobol";           // sobol | lhs | uniform
  std::size_t runs = 256;
  std::uint64_t seed = 1;
  std::size_t evaluations = 200;     // search budget (0 = no search)
  std::size_t starts = 4;            // local searches from the best samples
  std::string algorithm = "cobyla";  // cobyla | bobyqa | neldermead (NLopt LN_*)
  double confidence = 0.95;

  // The indices in dims of the drawn dimensions, in order: coordinate k of u is dims[drawn()[k]].
  std::vector<std::size_t> drawnDims() const;
};

// The known requirements (CONTRACT.md names contact_energy too: it is refused as unknown until
// the contact model exists in this build).
const std::vector<std::string>& knownRequirements();

// Reads and validates the spec; `runs` / `seed` (when set) override sampling.runs / .seed as
// the command line's --runs / --seed do. Throws InputError naming the file and the field.
FalsifySpec loadFalsifySpec(const std::string& path, std::optional<std::size_t> runs = {},
                            std::optional<std::uint64_t> seed = {});
FalsifySpec parseFalsifySpec(const std::string& yaml_text, const std::string& source,
                             std::optional<std::size_t> runs = {},
                             std::optional<std::uint64_t> seed = {});

// One member of the class: the value of every dimension (categorical: the choice's index).
struct Member {
  std::vector<double> values;  // one per spec.dims
};
// u: one coordinate in [0, 1) per drawn dimension.
Member memberAt(const FalsifySpec& spec, const std::vector<double>& u);

// The member as a standalone scenario file (YAML text, numbers with 17 significant digits) and
// that text parsed: `ecpd simulate` on the text gives the same run bit for bit. `name` becomes
// the scenario's name.
struct DrawnScenario {
  std::string yaml;
  simulation::Scenario scenario;
};
DrawnScenario buildScenario(const FalsifySpec& spec, const Member& member, const std::string& name);

// A dimension's value as text for a report (a name for a categorical one, %.17g otherwise).
std::string valueText(const Dimension& dim, double value);

}  // namespace ecpd::falsification
