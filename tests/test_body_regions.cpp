// ISO/TS 15066 body regions: the bundled table, L_max = F²/(2k) and its refusals; contact
// points and the contact_energy property against a hand computation on a one-link arm; and
// `ecpd model --contact` against the same hand computation.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "common/errors.h"
#include "model/body_regions.h"
#include "simulation/scenario.h"
#include "tests/cli_fixture.h"
#include "tests/urdf_writer.h"
#include "verification/properties.h"

namespace ecpd {
namespace {

namespace fs = std::filesystem;
using testing::TestJoint;
using testing::UrdfWriter;

// One link turning about z: mass 2 kg, COM 0.5 m out along x, 0.1 kg·m² about its COM, so
// 0.6 kg·m² about the joint; with an armature of 0.2 kg·m², 0.8. Gravity (−z) is along the axis.
constexpr double kJointInertia = 0.1 + 2.0 * 0.5 * 0.5, kArmature = 0.2, kReach = 0.8;

class BodyRegions : public testing::TestFolder {
 protected:
  BodyRegions() : TestFolder("ecpd_body_regions_") {}
  void SetUp() override {
    TestFolder::SetUp();
    TestJoint j{"joint1", "revolute", "world", "link1"};
    write("one_link.urdf",
          UrdfWriter()
              .link({"world"})
              .link({"link1", 2.0, Eigen::Vector3d(0.5, 0, 0), Eigen::Vector3d::Zero(),
                     Eigen::Vector3d(0.1, 0.1, 0.1).asDiagonal()})
              .joint(j)
              .str());
  }
  std::string scenario(const std::string& extra) {
    return "name: one-link\nmodel: {urdf: one_link.urdf, base: world, tip: link1, armature: 0.2}\n"
           "controller: {type: pd, kp0: 10, kd0: 1, energy_limit: 0.8}\nduration: 0.01\n" +
           extra;
  }
  simulation::Scenario parse(const std::string& extra,
                             const std::vector<std::string>& overrides = {}) {
    return simulation::parseScenario(scenario(extra), (dir_ / "s.yaml").string(), overrides);
  }
  std::string rejection(const std::string& extra, const std::vector<std::string>& overrides = {}) {
    try {
      parse(extra, overrides);
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  }
};

double handMu(double m_R, double m_H) { return 1.0 / (1.0 / m_R + 1.0 / m_H); }

TEST_F(BodyRegions, TheBundledTableAndItsEnergyLimits) {
  const model::BodyModel t = model::loadBodyModel(model::bundledBodyModelPath());
  ASSERT_EQ(t.regions.size(), 12u);
  const model::BodyRegion& hand = t.region("hand_finger", "f");
  EXPECT_EQ(hand.quasi_static_force_N, 140);
  EXPECT_EQ(hand.spring_constant_N_per_mm, 75);
  EXPECT_EQ(hand.effective_mass_kg, 0.6);
  // L_max = F²/(2k): 140² / (2 · 75 000 N/m) quasi-static, 280² / (2 · 75 000) transient.
  EXPECT_NEAR(hand.energyLimit(model::ContactType::QuasiStatic), 19600.0 / 150000.0, 1e-15);
  EXPECT_NEAR(hand.energyLimit(model::ContactType::Transient), 78400.0 / 150000.0, 1e-15);
  EXPECT_THROW(t.region("face", "f").energyLimit(model::ContactType::Transient), InputError);
  EXPECT_THROW(t.region("../etc", "f"), InputError);
}

TEST_F(BodyRegions, EnergyLimitFromABodyRegionAndItsSource) {
  const simulation::Scenario sc =
      parse("", {"controller.energy_limit={body_region: hand_finger, contact: transient}"});
  EXPECT_NEAR(sc.controller.law.energy_limit, 78400.0 / 150000.0, 1e-15);
  EXPECT_EQ(sc.energy_limit_source, "body_region:hand_finger:transient");
  const simulation::Scenario face =
      parse("", {"controller.energy_limit={body_region: face, contact: quasi_static}"});
  EXPECT_NEAR(face.controller.law.energy_limit, 65.0 * 65.0 / 150000.0, 1e-15);
  EXPECT_EQ(parse("").energy_limit_source, "value");
}

// A one-line message that says `part`.
void has(const std::string& message, const std::string& part) {
  EXPECT_NE(message.find(part), std::string::npos) << "expected '" << part << "' in: " << message;
  EXPECT_EQ(message.find('\n'), std::string::npos) << message;
}

TEST_F(BodyRegions, RefusesBadRegionsContactsAndTables) {
  has(rejection("", {"controller.energy_limit={body_region: face, contact: transient}"}),
      "controller.energy_limit.contact: body region 'face': the table does not allow transient "
      "contact");
  has(rejection("", {"controller.energy_limit={body_region: elbow, contact: transient}"}),
      "controller.energy_limit.body_region: unknown body region 'elbow'");
  has(rejection("",
                {"controller.energy_limit={body_region: ../../etc/passwd, contact: transient}"}),
      "unknown body region '../../etc/passwd'");
  has(rejection("", {"controller.energy_limit={body_region: neck, contact: sideways}"}),
      "controller.energy_limit.contact: 'sideways', expected quasi_static | transient");
  has(rejection("", {"controller.energy_limit={body_region: neck}"}),
      "controller.energy_limit.contact: missing");
  has(rejection("", {"controller.energy_limit={body_region: neck, contact: transient, force: 3}"}),
      "controller.energy_limit.force: unknown key");
  // A user's table replaces the bundled one; every broken entry is named.
  write("mine.yaml",
        "regions:\n  palm: {quasi_static_force_N: 100, transient_allowed: true, "
        "spring_constant_N_per_mm: 50, effective_mass_kg: 0.5}\n");
  const simulation::Scenario mine =
      parse("", {"controller.body_model=mine.yaml",
                 "controller.energy_limit={body_region: palm, contact: transient}"});
  EXPECT_NEAR(mine.controller.law.energy_limit, 200.0 * 200.0 / 100000.0, 1e-15);
  has(rejection("", {"controller.body_model=mine.yaml",
                     "controller.energy_limit={body_region: hand_finger, contact: transient}"}),
      "unknown body region 'hand_finger'");
  const std::vector<std::pair<std::string, std::string>> tables = {
      {"regions:\n  palm: {quasi_static_force_N: .nan, transient_allowed: true, "
       "spring_constant_N_per_mm: 50, "
       "effective_mass_kg: 0.5}\n",
       "regions.palm.quasi_static_force_N: expected a finite number"},
      {"regions:\n  palm: {quasi_static_force_N: 100, transient_allowed: true, "
       "spring_constant_N_per_mm: -5, "
       "effective_mass_kg: 0.5}\n",
       "regions.palm.spring_constant_N_per_mm: -5, expected a number > 0"},
      {"regions:\n  palm: {quasi_static_force_N: 100, transient_allowed: maybe, "
       "spring_constant_N_per_mm: 5, "
       "effective_mass_kg: 0.5}\n",
       "regions.palm.transient_allowed: expected true or false"},
      {"regions:\n  palm: {quasi_static_force_N: 100, transient_allowed: true, "
       "spring_constant_N_per_mm: 5}\n",
       "regions.palm.effective_mass_kg: missing"},
      {"regions:\n  \"../x\": {quasi_static_force_N: 100, transient_allowed: true, "
       "spring_constant_N_per_mm: 5, "
       "effective_mass_kg: 1}\n",
       "region name '../x' is not 1 to 64 of a-z, 0-9, _"},
      {"regions: [1, 2]\n", "regions: expected a mapping"},
      {"regions: {palm: [\n", "not valid YAML"},
  };
  for (const auto& [text, expected] : tables) {
    write("broken.yaml", text);
    const std::string m = rejection("", {"controller.body_model=broken.yaml"});
    has(m, "controller.body_model:");
    has(m, "broken.yaml");
    has(m, expected);
  }
  has(rejection("", {"controller.body_model=absent.yaml"}), "cannot open the body-region table");
}

TEST_F(BodyRegions, ContactsAreReadAndChecked) {
  const simulation::Scenario sc = parse(
      "contacts:\n  - {link: link1, point: [0.8, 0, 0], body_region: hand_finger, contact: "
      "transient}\n");
  ASSERT_EQ(sc.contacts.size(), 1u);
  EXPECT_EQ(sc.contacts[0].region.name, "hand_finger");
  EXPECT_NEAR(sc.contacts[0].energy_limit_J, 78400.0 / 150000.0, 1e-15);
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"contacts:\n  - {link: world, body_region: chest, contact: transient}\n",
       "contacts[0].link: 'world' is not a moving link"},
      {"contacts:\n  - {link: link1, point: [0, .nan, 0], body_region: chest, contact: "
       "transient}\n",
       "contacts[0].point[1]: expected a finite number"},
      {"contacts:\n  - {link: link1, body_region: skull_forehead, contact: transient}\n",
       "contacts[0].contact: body region 'skull_forehead'"},
      {"contacts:\n  - {link: link1, body_region: \"../neck\", contact: transient}\n",
       "contacts[0].body_region: unknown body region '../neck'"},
      {"contacts: {link: link1}\n", "contacts: expected a list"},
  };
  for (const auto& [contacts, expected] : bad) has(rejection(contacts), expected);
}

// ½ μ v² at the tip of the one-link arm, by hand: v = r ω along the tangent, m_R = I/r² with
// I = I_joint + armature, μ = (1/m_R + 1/m_H)⁻¹.
TEST_F(BodyRegions, ContactEnergyMatchesTheHandComputationAndItsTwinFails) {
  const simulation::Scenario sc = parse(
      "contacts:\n  - {link: link1, point: [0.8, 0, 0], body_region: hand_finger, contact: "
      "transient}\n");
  const double m_R = (kJointInertia + kArmature) / (kReach * kReach), mu = handMu(m_R, 0.6);
  const double L_max = 78400.0 / 150000.0;
  simulation::RunResult run;
  for (double w : {0.0, 0.5, 1.0, -0.7}) {
    simulation::TraceRow row;
    row.t = 0.001 * run.trace.size();
    row.q = Eigen::VectorXd::Constant(1, 0.3);
    row.qd = Eigen::VectorXd::Constant(1, w);
    run.trace.push_back(row);
  }
  const verification::PropertyResult ok = verification::contactEnergy(sc, run);
  const double expected = 0.5 * mu * std::pow(kReach * 1.0, 2) / L_max;  // the fastest tick, ω = 1
  EXPECT_NEAR(ok.value, expected, 1e-12 * expected);
  EXPECT_TRUE(ok.pass) << ok.detail;
  EXPECT_NE(ok.detail.find("t = 0.002 s"), std::string::npos) << ok.detail;
  // Negative twin: three times as fast transfers nine times the energy, over the limit.
  run.trace[2].qd[0] = 3.0;
  const verification::PropertyResult fast = verification::contactEnergy(sc, run);
  EXPECT_NEAR(fast.value, 9 * expected, 1e-12 * 9 * expected);
  EXPECT_FALSE(fast.pass) << fast.detail;
  // Without contacts: nothing to check.
  EXPECT_TRUE(verification::contactEnergy(parse(""), run).pass);
}

TEST_F(BodyRegions, ModelContactPrintsTheHandComputedMassAndSpeeds) {
  const std::string urdf = (dir_ / "one_link.urdf").string();
  const std::string bare = " model --urdf " + urdf + " --base world --tip link1 --q 0.3 ";
  const std::string base = bare + "--armature 0.2 ";
  // Along the tangent at q: u = (−sin q, cos q, 0) in the base (world) frame.
  const double q = 0.3;
  const auto tangent =
      ecpd(base + "--contact link1:0.8,0,0 --direction " + std::to_string(-std::sin(q)) + "," +
           std::to_string(std::cos(q)) + ",0 --json");
  ASSERT_EQ(tangent.exit_code, 0) << tangent.err;
  const auto j = nlohmann::json::parse(tangent.out);
  const double m_R = (kJointInertia + kArmature) / (kReach * kReach);
  EXPECT_NEAR(j["effective_mass_kg"].get<double>(), m_R, 1e-5 * m_R);
  const double v_hand = 280.0 / std::sqrt(handMu(m_R, 0.6) * 75000.0);
  EXPECT_NEAR(j["permissible_speed_m_s"]["hand_finger"].get<double>(), v_hand, 1e-5 * v_hand);
  const double v_face =
      65.0 / std::sqrt(handMu(m_R, 4.4) * 75000.0);  // no transient contact: F = 65 N
  EXPECT_NEAR(j["permissible_speed_m_s"]["face"].get<double>(), v_face, 1e-5 * v_face);
  EXPECT_EQ(j["permissible_speed_m_s"].size(), 12u);
  // At 45° to the tangent the point moves by r ω cos 45° along u: twice the effective mass.
  const auto oblique = ecpd(base + "--contact link1:0.8,0,0 --direction " +
                            std::to_string(-std::sin(q) + std::cos(q)) + "," +
                            std::to_string(std::cos(q) + std::sin(q)) + ",0 --json");
  ASSERT_EQ(oblique.exit_code, 0) << oblique.err;
  EXPECT_NEAR(nlohmann::json::parse(oblique.out)["effective_mass_kg"].get<double>(), 2 * m_R,
              1e-5 * m_R);
  // Default direction: the point's velocity at --qd (the tangent again).
  const auto moving = ecpd(base + "--qd 1.5 --contact link1:0.8,0,0");
  ASSERT_EQ(moving.exit_code, 0) << moving.err;
  EXPECT_NE(moving.out.find("effective mass m_R"), std::string::npos) << moving.out;
  EXPECT_NE(moving.out.find("hand_finger"), std::string::npos) << moving.out;
  // Refusals: one line, exit 2.
  for (const auto& [args, expected] : std::vector<std::pair<std::string, std::string>>{
           {"--contact link1", "does not move at --qd; give --direction"},
           {"--contact nowhere --direction 0,1,0", "unknown link 'nowhere'"},
           {"--contact link1:1,2 --direction 0,1,0", "the point has 2 values"},
           {"--contact link1 --direction 0,0,0", "zero vector"},
           {"--contact link1 --direction nan,1,0", "--direction: entry 0 ('nan')"},
           {"--armature=-1 --contact link1 --direction 0,1,0",
            "--armature: -1 kg·m² for joint 'joint1'"},
           {"--contact link1 --direction 0,1,0 --body-model " + urdf, "one_link.urdf: "},
       }) {
    const auto r = ecpd((args.rfind("--armature", 0) == 0 ? bare : base) + args);
    EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.err;
    EXPECT_EQ(r.out, "") << args;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find(expected), std::string::npos) << args << ": " << r.err;
  }
}

// The property in a campaign on the TALOS arm, through `ecpd verify` and `ecpd report`: a
// slow contact on the hand passes; the same push felt by the face (quasi-static, L_max 0.028 J)
// fails, as its expectation says; the report draws the contact panel from the files alone.
TEST_F(BodyRegions, ContactEnergyInACampaignAndItsReportPanel) {
  const std::string common = R"(
    model: {srdf: model/talos/talos_right_arm.srdf}
    controller: {type: adaptive, rate_hz: 0, torque_limits: none, energy_limit: {body_region: hand_finger, contact: transient}}
    initial: {q: [0.2, -0.8, 0.3, -1.0, 0.2, 0.1, 0.0]}
    disturbances:
      - {type: force, link: arm_right_4_link, direction: {tangent_of: arm_right_2_joint}, magnitude: 25, start: 0.1, end: 0.4}
    duration: 0.6
    integrator: {method: cvode-adams}
)";
  write("campaign.yaml",
        "name: contacts\nscenarios:\n"
        "  - name: hand\n    contacts: [{link: arm_right_7_link, point: [0, 0, -0.1], body_region: "
        "hand_finger, contact: transient}]" +
            common +
            "  - name: face\n    expect: {contact_energy: {status: fail, why: \"a quasi-static "
            "face contact at this speed is over its limit\"}}\n"
            "    contacts: [{link: arm_right_7_link, point: [0, 0, -0.1], body_region: face, "
            "contact: quasi_static}]" +
            common);
  const std::string out = (dir_ / "verify").string();
  const auto run = ecpd("verify " + (dir_ / "campaign.yaml").string() + " --out " + out);
  ASSERT_TRUE(run.exit_code == 0 || run.exit_code == 1)
      << run.out << run.err;  // the verdict is not what is tested here
  std::ifstream in(out + "/verification.json");
  const auto v = nlohmann::json::parse(in);
  std::map<std::string, nlohmann::json> found;
  for (const auto& p : v["properties"])
    if (p["id"] == "contact_energy") found[p["scenario"].get<std::string>()] = p;
  ASSERT_EQ(found.size(), 2u) << v.dump();
  EXPECT_EQ(found["hand"]["status"], "pass") << found["hand"].dump();
  EXPECT_GT(found["hand"]["value"].get<double>(), 0.0);
  EXPECT_EQ(found["face"]["status"], "fail") << found["face"].dump();
  // Same motion, same m_R: the ratio scales with μ / L_max between the two regions.
  const double mu_hand_over_face_bound = 0.6 / 4.4;  // μ_hand/μ_face ≥ this (m_H ratio, m_R alike)
  const double L_ratio = (78400.0 / 150000.0) / (65.0 * 65.0 / 150000.0);
  EXPECT_GT(found["face"]["value"].get<double>(),
            found["hand"]["value"].get<double>() * L_ratio * mu_hand_over_face_bound);
  std::ifstream summary_in(out + "/hand/summary.json");
  const auto summary = nlohmann::json::parse(summary_in);
  EXPECT_EQ(summary["energy_limit_source"], "body_region:hand_finger:transient");
  EXPECT_NEAR(summary["energy_limit_J"].get<double>(), 78400.0 / 150000.0, 1e-12);
  EXPECT_EQ(summary["armature_kg_m2"].size(), 7u);
  EXPECT_TRUE(fs::exists(out + "/hand/contact_energy.csv"));
  std::ifstream report_in(out + "/report.html");
  std::stringstream report;
  report << report_in.rdbuf();
  EXPECT_NE(report.str().find("Contact energy"), std::string::npos);
  const auto rebuilt = ecpd("report " + out);
  EXPECT_EQ(rebuilt.exit_code, 0) << rebuilt.err;
}

}  // namespace
}  // namespace ecpd
