<?xml version="1.0"?>
<!-- TALOS right arm (PAL Robotics), for ecpd.
     Kinematic and inertial data: PAL Robotics, public TALOS robot description, re-expressed
     from model/talos/talos_right_arm.facts.json by scripts/make-talos-urdf.py (no meshes).
     torso_2_link is the fixed base; arm_right_1..7_joint are the controlled joints; the
     wrist force sensor, tool flange and gripper ride rigidly on arm_right_7_link
     (gripper_right_joint is held at 0). Two links are point masses and
     gripper_right_motor_single_link's inertia violates the triangle inequality, as published. -->
<robot name="talos_right_arm">
  <link name="torso_2_link"/>
  <link name="arm_right_1_link">
    <inertial>
      <origin xyz="-0.01346 -0.0913 0.04812" rpy="0.0 0.0 0.0"/>
      <mass value="1.42896"/>
      <inertia ixx="0.005551" ixy="-0.000731" ixz="8e-06" iyy="0.001673" iyz="-6e-05" izz="0.005822"/>
    </inertial>
  </link>
  <link name="arm_right_2_link">
    <inertial>
      <origin xyz="0.02607 0.00049 -0.05209" rpy="0.0 0.0 0.0"/>
      <mass value="1.67729"/>
      <inertia ixx="0.007087" ixy="-1.4e-05" ixz="0.002142" iyy="0.007936" iyz="3e-05" izz="0.003788"/>
    </inertial>
  </link>
  <link name="arm_right_3_link">
    <inertial>
      <origin xyz="0.00841 0.01428 -0.22291" rpy="0.0 0.0 0.0"/>
      <mass value="1.47029"/>
      <inertia ixx="0.004332" ixy="0.000153" ixz="-0.000496" iyy="0.00434" iyz="-0.000609" izz="0.002543"/>
    </inertial>
  </link>
  <link name="arm_right_4_link">
    <inertial>
      <origin xyz="-0.00655 -0.02107 -0.02612" rpy="0.0 0.0 0.0"/>
      <mass value="1.10216"/>
      <inertia ixx="0.002217" ixy="-0.000101" ixz="0.000288" iyy="0.002418" iyz="-0.000393" izz="0.001115"/>
    </inertial>
  </link>
  <link name="arm_right_5_link">
    <inertial>
      <origin xyz="-6e-05 0.00326 0.07963" rpy="0.0 0.0 0.0"/>
      <mass value="1.77792"/>
      <inertia ixx="0.003495" ixy="-1.3e-05" ixz="-1e-05" iyy="0.004368" iyz="9.7e-05" izz="0.002283"/>
    </inertial>
  </link>
  <link name="arm_right_6_link">
    <inertial>
      <origin xyz="2e-05 -0.00197 -0.00059" rpy="0.0 0.0 0.0"/>
      <mass value="0.30931"/>
      <inertia ixx="0.000107" ixy="0.0" ixz="0.0" iyy="0.000141" iyz="-0.0" izz="0.000154"/>
    </inertial>
  </link>
  <link name="arm_right_7_link">
    <inertial>
      <origin xyz="0.007525 0.001378 -0.02463" rpy="0.0 0.0 0.0"/>
      <mass value="0.308441"/>
      <inertia ixx="0.000309" ixy="2e-06" ixz="-2e-06" iyy="0.000219" iyz="1.2e-05" izz="0.000176"/>
    </inertial>
  </link>
  <link name="wrist_right_ft_link">
    <inertial>
      <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/>
      <mass value="0.1"/>
      <inertia ixx="0.0" ixy="0.0" ixz="0.0" iyy="0.0" iyz="0.0" izz="0.0"/>
    </inertial>
  </link>
  <link name="wrist_right_ft_tool_link">
    <inertial>
      <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/>
      <mass value="0.1"/>
      <inertia ixx="0.0" ixy="0.0" ixz="0.0" iyy="0.0" iyz="0.0" izz="0.0"/>
    </inertial>
  </link>
  <link name="gripper_right_base_link">
    <inertial>
      <origin xyz="-0.00534 0.00362 -0.02357" rpy="0.0 0.0 0.0"/>
      <mass value="0.61585"/>
      <inertia ixx="0.000472" ixy="-8e-06" ixz="3.5e-05" iyy="0.000521" iyz="0.0" izz="0.00069"/>
    </inertial>
  </link>
  <link name="gripper_right_motor_double_link">
    <inertial>
      <origin xyz="0.0227 0.01781 -0.00977" rpy="0.0 0.0 0.0"/>
      <mass value="0.16889"/>
      <inertia ixx="0.001159" ixy="-7e-05" ixz="3.8e-05" iyy="0.001221" iyz="-5.3e-05" izz="0.001268"/>
    </inertial>
  </link>
  <link name="gripper_right_inner_double_link">
    <inertial>
      <origin xyz="-0.00056 0.03358 -0.01741" rpy="0.0 0.0 0.0"/>
      <mass value="0.11922"/>
      <inertia ixx="9.1e-05" ixy="1e-06" ixz="-1e-06" iyy="0.000156" iyz="-3.2e-05" izz="0.000126"/>
    </inertial>
  </link>
  <link name="gripper_right_fingertip_1_link">
    <inertial>
      <origin xyz="0.0 0.0046 -0.00254" rpy="0.0 0.0 0.0"/>
      <mass value="0.0263"/>
      <inertia ixx="8e-06" ixy="0.0" ixz="0.0" iyy="9e-06" iyz="1e-06" izz="2e-06"/>
    </inertial>
  </link>
  <link name="gripper_right_fingertip_2_link">
    <inertial>
      <origin xyz="0.0 0.0046 -0.00254" rpy="0.0 0.0 0.0"/>
      <mass value="0.0263"/>
      <inertia ixx="8e-06" ixy="0.0" ixz="0.0" iyy="9e-06" iyz="1e-06" izz="2e-06"/>
    </inertial>
  </link>
  <link name="gripper_right_motor_single_link">
    <inertial>
      <origin xyz="0.02589 -0.01284 -0.0064" rpy="0.0 0.0 0.0"/>
      <mass value="0.14765"/>
      <inertia ixx="0.000115" ixy="5.2e-05" ixz="2.5e-05" iyy="0.000153" iyz="3.4e-05" izz="0.00019"/>
    </inertial>
  </link>
  <link name="gripper_right_inner_single_link">
    <inertial>
      <origin xyz="0.0 -0.03253 -0.01883" rpy="0.0 0.0 0.0"/>
      <mass value="0.05356"/>
      <inertia ixx="4.7e-05" ixy="-0.0" ixz="-0.0" iyy="3.5e-05" iyz="1.7e-05" izz="2.4e-05"/>
    </inertial>
  </link>
  <link name="gripper_right_fingertip_3_link">
    <inertial>
      <origin xyz="0.0 0.0046 -0.00254" rpy="0.0 0.0 0.0"/>
      <mass value="0.0263"/>
      <inertia ixx="8e-06" ixy="0.0" ixz="0.0" iyy="9e-06" iyz="1e-06" izz="2e-06"/>
    </inertial>
  </link>
  <joint name="arm_right_1_joint" type="revolute">
    <parent link="torso_2_link"/>
    <child link="arm_right_1_link"/>
    <origin xyz="0.0 -0.1575 0.232" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit lower="-0.523598775598" upper="1.57079632679" effort="44.64" velocity="2.7"/>
    <dynamics damping="1.0" friction="1.0"/>
  </joint>
  <joint name="arm_right_2_joint" type="revolute">
    <parent link="arm_right_1_link"/>
    <child link="arm_right_2_link"/>
    <origin xyz="0.00493 -0.1365 0.04673" rpy="0.0 0.0 0.0"/>
    <axis xyz="1.0 0.0 0.0"/>
    <limit lower="-2.87979326579" upper="0.0" effort="22.32" velocity="3.66"/>
    <dynamics damping="1.0" friction="1.0"/>
  </joint>
  <joint name="arm_right_3_joint" type="revolute">
    <parent link="arm_right_2_link"/>
    <child link="arm_right_3_link"/>
    <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit lower="-2.44346095279" upper="2.44346095279" effort="17.86" velocity="4.58"/>
    <dynamics damping="1.0" friction="1.0"/>
  </joint>
  <joint name="arm_right_4_joint" type="revolute">
    <parent link="arm_right_3_link"/>
    <child link="arm_right_4_link"/>
    <origin xyz="0.02 0.0 -0.273" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 1.0 0.0"/>
    <limit lower="-2.35619449019" upper="0.0" effort="17.86" velocity="4.58"/>
    <dynamics damping="1.0" friction="1.0"/>
  </joint>
  <joint name="arm_right_5_joint" type="revolute">
    <parent link="arm_right_4_link"/>
    <child link="arm_right_5_link"/>
    <origin xyz="-0.02 0.0 -0.2643" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit lower="-2.53072741539" upper="2.53072741539" effort="3.0" velocity="1.95"/>
    <dynamics damping="1.0" friction="1.0"/>
  </joint>
  <joint name="arm_right_6_joint" type="revolute">
    <parent link="arm_right_5_link"/>
    <child link="arm_right_6_link"/>
    <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="1.0 0.0 0.0"/>
    <limit lower="-1.3962634016" upper="1.3962634016" effort="6.6" velocity="1.76"/>
    <dynamics damping="1.0" friction="1.0"/>
  </joint>
  <joint name="arm_right_7_joint" type="revolute">
    <parent link="arm_right_6_link"/>
    <child link="arm_right_7_link"/>
    <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 1.0 0.0"/>
    <limit lower="-0.698131700798" upper="0.698131700798" effort="6.6" velocity="1.76"/>
    <dynamics damping="1.0" friction="1.0"/>
  </joint>
  <joint name="wrist_right_ft_joint" type="fixed">
    <parent link="arm_right_7_link"/>
    <child link="wrist_right_ft_link"/>
    <origin xyz="0.0 0.0 -0.051" rpy="0.0 0.0 -1.57079632679"/>
  </joint>
  <joint name="wrist_right_tool_joint" type="fixed">
    <parent link="wrist_right_ft_link"/>
    <child link="wrist_right_ft_tool_link"/>
    <origin xyz="0.0 0.0 -0.012725" rpy="0.0 0.0 -1.57079632679"/>
  </joint>
  <joint name="gripper_right_base_link_joint" type="fixed">
    <parent link="wrist_right_ft_tool_link"/>
    <child link="gripper_right_base_link"/>
    <origin xyz="0.0 0.0 -0.02875" rpy="0.0 0.0 0.0"/>
  </joint>
  <joint name="gripper_right_joint" type="revolute">
    <parent link="gripper_right_base_link"/>
    <child link="gripper_right_motor_double_link"/>
    <origin xyz="0.0 0.02025 -0.03" rpy="0.0 0.0 0.0"/>
    <axis xyz="1.0 0.0 0.0"/>
    <limit lower="-1.0471975512" upper="0.0" effort="1.0" velocity="1.0"/>
    <dynamics damping="1.0" friction="1.0"/>
  </joint>
  <joint name="gripper_right_inner_double_joint" type="fixed">
    <parent link="gripper_right_base_link"/>
    <child link="gripper_right_inner_double_link"/>
    <origin xyz="0.0 0.00525 -0.05598" rpy="0.0 0.0 0.0"/>
  </joint>
  <joint name="gripper_right_fingertip_1_joint" type="fixed">
    <parent link="gripper_right_inner_double_link"/>
    <child link="gripper_right_fingertip_1_link"/>
    <origin xyz="0.032 0.04589 -0.06553" rpy="0.0 0.0 0.0"/>
  </joint>
  <joint name="gripper_right_fingertip_2_joint" type="fixed">
    <parent link="gripper_right_inner_double_link"/>
    <child link="gripper_right_fingertip_2_link"/>
    <origin xyz="-0.032 0.04589 -0.06553" rpy="0.0 0.0 0.0"/>
  </joint>
  <joint name="gripper_right_motor_single_joint" type="fixed">
    <parent link="gripper_right_base_link"/>
    <child link="gripper_right_motor_single_link"/>
    <origin xyz="0.0 -0.02025 -0.03" rpy="0.0 0.0 0.0"/>
  </joint>
  <joint name="gripper_right_inner_single_joint" type="fixed">
    <parent link="gripper_right_base_link"/>
    <child link="gripper_right_inner_single_link"/>
    <origin xyz="0.0 -0.00525 -0.05598" rpy="0.0 0.0 0.0"/>
  </joint>
  <joint name="gripper_right_fingertip_3_joint" type="fixed">
    <parent link="gripper_right_inner_single_link"/>
    <child link="gripper_right_fingertip_3_link"/>
    <origin xyz="0.0 -0.04589 -0.06553" rpy="0.0 0.0 3.14159265359"/>
  </joint>
</robot>
