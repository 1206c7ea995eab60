#pragma once
// ISO/TS 15066 body regions for power and force limiting (its Annex A): per region the
// permissible quasi-static contact force, whether transient contact (at twice that force) is
// allowed, the effective spring constant and the effective body mass. The values live in a
// YAML table with their sources (model/iso_ts_15066_body_regions.yaml is bundled; a user's
// table replaces it); nothing here hard-codes them.
#include <map>
#include <string>
#include <vector>

namespace ecpd::model {

enum class ContactType { QuasiStatic, Transient };
const char* toString(ContactType type);  // "quasi_static" | "transient"

struct BodyRegion {
  std::string name;
  double quasi_static_force_N = 0.0;      // permissible quasi-static force F_qs
  bool transient_allowed = false;         // transient contact allowed, at 2 F_qs
  double spring_constant_N_per_mm = 0.0;  // effective spring constant k
  double effective_mass_kg = 0.0;         // effective body mass m_H

  // The permissible force for a contact type (N): F_qs, or 2 F_qs for transient contact.
  // Throws InputError when the table forbids transient contact for this region.
  double permissibleForce(ContactType type) const;
  // L_max = F² / (2 k), J (k in N/m).
  double energyLimit(ContactType type) const;
  // μ = (1/m_R + 1/m_H)⁻¹, kg (m_R may be infinite: μ = m_H).
  double reducedMass(double robot_mass_kg) const;
  // The permissible relative speed F / √(μ k), m/s: ½ μ v² = F²/(2k) solved for v.
  double permissibleSpeed(ContactType type, double robot_mass_kg) const;
};

struct BodyModel {
  std::string source;               // the table file
  std::vector<BodyRegion> regions;  // in the file's order
  const BodyRegion& region(const std::string& name,
                           const std::string& field) const;  // InputError naming field
};

// Reads and validates a table (InputError naming the file and the field: region names are
// [a-z0-9_], 1 to 64 characters; every number finite and > 0; transient_allowed a boolean).
BodyModel loadBodyModel(const std::string& path);
BodyModel parseBodyModel(const std::string& yaml_text, const std::string& source);
// The bundled table's path (bundledFile).
std::string bundledBodyModelPath();

// "quasi_static" | "transient" → ContactType; InputError naming `field` otherwise.
ContactType contactTypeFrom(const std::string& text, const std::string& field);

}  // namespace ecpd::model
