# ISO/TS 15066:2016 Annex A body regions, as publicly tabulated (the standard itself is not
# public). Per region: the permissible quasi-static contact force (N); whether transient
# contact is allowed (at twice that force); the effective spring constant k (N/mm); the
# effective body mass m_H (kg). ecpd derives from them L_max = F²/(2k) (J) and the permissible
# speed F/√(μ k) with μ = (1/m_R + 1/m_H)⁻¹.
# Replace this table with your own through `controller.body_model: path/to/table.yaml` (same
# fields; region names of a-z, 0-9 and _).
name: ISO/TS 15066 Annex A (public tabulation)
sources:
  - "KyleM73/human-robot-collision-RL (GitHub), its collision script, 'based on ISO/TS 15066'"
  - "the public power-and-force-limiting calculator at safety.stimba.sk"
  - "arXiv 2311.13814, Table 1"
caveat: >-
  The three sources agree on these values; they are not the standard's own text. Check them
  against your copy of ISO/TS 15066 before a safety review.
regions:
  skull_forehead:  {quasi_static_force_N: 130, transient_allowed: false, spring_constant_N_per_mm: 150, effective_mass_kg: 4.4}
  face:            {quasi_static_force_N: 65,  transient_allowed: false, spring_constant_N_per_mm: 75,  effective_mass_kg: 4.4}
  neck:            {quasi_static_force_N: 150, transient_allowed: true,  spring_constant_N_per_mm: 50,  effective_mass_kg: 1.2}
  back_shoulders:  {quasi_static_force_N: 210, transient_allowed: true,  spring_constant_N_per_mm: 35,  effective_mass_kg: 40}
  chest:           {quasi_static_force_N: 140, transient_allowed: true,  spring_constant_N_per_mm: 25,  effective_mass_kg: 40}
  abdomen:         {quasi_static_force_N: 110, transient_allowed: true,  spring_constant_N_per_mm: 10,  effective_mass_kg: 40}
  pelvis:          {quasi_static_force_N: 180, transient_allowed: true,  spring_constant_N_per_mm: 25,  effective_mass_kg: 40}
  upper_arm_elbow: {quasi_static_force_N: 150, transient_allowed: true,  spring_constant_N_per_mm: 30,  effective_mass_kg: 3}
  lower_arm_wrist: {quasi_static_force_N: 160, transient_allowed: true,  spring_constant_N_per_mm: 40,  effective_mass_kg: 2}
  hand_finger:     {quasi_static_force_N: 140, transient_allowed: true,  spring_constant_N_per_mm: 75,  effective_mass_kg: 0.6}
  thigh_knee:      {quasi_static_force_N: 220, transient_allowed: true,  spring_constant_N_per_mm: 50,  effective_mass_kg: 75}
  lower_leg:       {quasi_static_force_N: 130, transient_allowed: true,  spring_constant_N_per_mm: 60,  effective_mass_kg: 75}
