#!/usr/bin/env python3
"""Writes model/talos/talos_right_arm.urdf from model/talos/talos_right_arm.facts.json.

A maintenance tool, not part of the build: the URDF is committed. The facts are the TALOS
right arm's kinematic and inertial parameters as published by PAL Robotics in the public
TALOS robot description; this script only re-expresses them as a mesh-free URDF.
"""
import json
import pathlib

here = pathlib.Path(__file__).resolve().parent.parent / "model" / "talos"
facts = json.loads((here / "talos_right_arm.facts.json").read_text())


def vec(v):
    return " ".join(repr(float(x)) for x in v)


out = [
    '<?xml version="1.0"?>',
    "<!-- TALOS right arm (PAL Robotics), for ecpd.",
    "     Kinematic and inertial data: PAL Robotics, public TALOS robot description, re-expressed",
    "     from model/talos/talos_right_arm.facts.json by scripts/make-talos-urdf.py (no meshes).",
    "     torso_2_link is the fixed base; arm_right_1..7_joint are the controlled joints; the",
    "     wrist force sensor, tool flange and gripper ride rigidly on arm_right_7_link",
    "     (gripper_right_joint is held at 0). Two links are point masses and",
    "     gripper_right_motor_single_link's inertia violates the triangle inequality, as published. -->",
    f'<robot name="talos_right_arm">',
    f'  <link name="{facts["base_link"]}"/>',
]
for link in facts["links"]:
    i = link["inertia_about_com_kg_m2"]
    out += [
        f'  <link name="{link["name"]}">',
        "    <inertial>",
        f'      <origin xyz="{vec(link["com_xyz_m"])}" rpy="{vec(link["com_rpy_rad"])}"/>',
        f'      <mass value="{float(link["mass_kg"])!r}"/>',
        f'      <inertia ixx="{i["ixx"]!r}" ixy="{i["ixy"]!r}" ixz="{i["ixz"]!r}"'
        f' iyy="{i["iyy"]!r}" iyz="{i["iyz"]!r}" izz="{i["izz"]!r}"/>',
        "    </inertial>",
        "  </link>",
    ]
for j in facts["joints"]:
    out.append(f'  <joint name="{j["name"]}" type="{j["type"]}">')
    out.append(f'    <parent link="{j["parent"]}"/>')
    out.append(f'    <child link="{j["child"]}"/>')
    out.append(f'    <origin xyz="{vec(j["origin_xyz_m"])}" rpy="{vec(j["origin_rpy_rad"])}"/>')
    if j["type"] != "fixed":
        out.append(f'    <axis xyz="{vec(j["axis"])}"/>')
        lim = j["limits"]
        out.append(
            f'    <limit lower="{lim["lower_rad"]!r}" upper="{lim["upper_rad"]!r}"'
            f' effort="{lim["effort_Nm"]!r}" velocity="{lim["velocity_rad_s"]!r}"/>'
        )
        d = j["dynamics"]
        out.append(
            f'    <dynamics damping="{d["damping_Nms_per_rad"]!r}"'
            f' friction="{d["coulomb_friction_Nm"]!r}"/>'
        )
    out.append("  </joint>")
out.append("</robot>")
(here / "talos_right_arm.urdf").write_text("\n".join(out) + "\n")
print(f"wrote {here / 'talos_right_arm.urdf'}")
