<?xml version="1.0"?>
<!--
  densegrasp's own description of the Toyota HSR-B, written from the robot's published
  kinematic facts (joint names, origins, axes, limits). Only the links that matter for
  grasping: a planar holonomic base (x, y, yaw), torso and arm lift, the 5-joint arm, the
  two-finger hand and the pan-tilt head with the Xtion's optical frame (head_rgbd_sensor_link,
  z forward, x right, y down). Collision geometry is primitive boxes, cylinders and capsules
  sized to the links. Metres and radians.
  The official file's force-sensor detour (wrist_ft_sensor_mount_link, +0.0735 m, rotate pi,
  then back) composes to the identity, so wrist_roll_link hangs directly off wrist_roll_joint.
-->
<robot name="hsrb">
  <link name="world"/>

  <!-- holonomic base as planar joints, for whole-body IK -->
  <joint name="base_x_joint" type="prismatic">
    <parent link="world"/>
    <child link="base_x_link"/>
    <axis xyz="1 0 0"/>
    <limit lower="-10.0" upper="10.0" effort="100.0" velocity="0.22"/>
  </joint>
  <link name="base_x_link"/>
  <joint name="base_y_joint" type="prismatic">
    <parent link="base_x_link"/>
    <child link="base_y_link"/>
    <axis xyz="0 1 0"/>
    <limit lower="-10.0" upper="10.0" effort="100.0" velocity="0.22"/>
  </joint>
  <link name="base_y_link"/>
  <joint name="base_yaw_joint" type="continuous">
    <parent link="base_y_link"/>
    <child link="base_footprint"/>
    <axis xyz="0 0 1"/>
    <limit effort="100.0" velocity="1.8"/>
  </joint>
  <link name="base_footprint"/>
  <joint name="base_footprint_joint" type="fixed">
    <parent link="base_footprint"/>
    <child link="base_link"/>
  </joint>
  <link name="base_link">
    <!-- round mobile base -->
    <collision>
      <origin xyz="0 0 0.08"/>
      <geometry><cylinder radius="0.22" length="0.14"/></geometry>
    </collision>
    <!-- front housing of the laser range finder -->
    <collision>
      <origin xyz="0.135 0 0.20"/>
      <geometry><box size="0.15 0.10 0.10"/></geometry>
    </collision>
  </link>

  <!-- torso: lifts at half the arm lift -->
  <joint name="torso_lift_joint" type="prismatic">
    <parent link="base_link"/>
    <child link="torso_lift_link"/>
    <origin xyz="0 0 0.752"/>
    <axis xyz="0 0 1"/>
    <limit lower="0.0" upper="0.345" effort="300.0" velocity="0.1"/>
    <mimic joint="arm_lift_joint" multiplier="0.5"/>
  </joint>
  <link name="torso_lift_link">
    <collision>
      <origin xyz="-0.0385 0 -0.3165"/>
      <geometry><box size="0.153 0.138 0.555"/></geometry>
    </collision>
  </link>

  <!-- head -->
  <joint name="head_pan_joint" type="revolute">
    <parent link="torso_lift_link"/>
    <child link="head_pan_link"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.84" upper="1.75" effort="100.0" velocity="1.0"/>
  </joint>
  <link name="head_pan_link">
    <collision>
      <origin xyz="-0.007 0 -0.0125"/>
      <geometry><box size="0.104 0.122 0.075"/></geometry>
    </collision>
  </link>
  <joint name="head_tilt_joint" type="revolute">
    <parent link="head_pan_link"/>
    <child link="head_tilt_link"/>
    <origin xyz="0.02 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-1.57" upper="0.52" effort="100.0" velocity="1.0"/>
  </joint>
  <link name="head_tilt_link">
    <!-- head, tablet and cameras in one box -->
    <collision>
      <origin xyz="-0.053 0 0.112"/>
      <geometry><box size="0.194 0.216 0.276"/></geometry>
    </collision>
  </link>
  <!-- the Asus Xtion; this link is its optical frame (z forward, x right, y down) -->
  <joint name="head_rgbd_sensor_joint" type="fixed">
    <parent link="head_tilt_link"/>
    <child link="head_rgbd_sensor_link"/>
    <origin xyz="-0.079796 0.022 0.215172" rpy="-1.57079632679 0 -1.57079632679"/>
  </joint>
  <link name="head_rgbd_sensor_link"/>

  <!-- arm -->
  <joint name="arm_lift_joint" type="prismatic">
    <parent link="base_link"/>
    <child link="arm_lift_link"/>
    <origin xyz="0 0 0.340"/>
    <axis xyz="0 0 1"/>
    <limit lower="0.0" upper="0.69" effort="300.0" velocity="0.2"/>
  </joint>
  <link name="arm_lift_link">
    <!-- shoulder -->
    <collision>
      <origin xyz="0.112 0.034 -0.0515"/>
      <geometry><box size="0.13 0.218 0.177"/></geometry>
    </collision>
  </link>
  <joint name="arm_flex_joint" type="revolute">
    <parent link="arm_lift_link"/>
    <child link="arm_flex_link"/>
    <origin xyz="0.141 0.078 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-2.62" upper="0.0" effort="100.0" velocity="1.2"/>
  </joint>
  <link name="arm_flex_link">
    <collision>
      <origin xyz="-0.001 0.0085 0.0995"/>
      <geometry><box size="0.076 0.115 0.273"/></geometry>
    </collision>
  </link>
  <joint name="arm_roll_joint" type="revolute">
    <parent link="arm_flex_link"/>
    <child link="arm_roll_link"/>
    <origin xyz="0.005 0 0.345"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.09" upper="3.84" effort="100.0" velocity="2.0"/>
  </joint>
  <link name="arm_roll_link">
    <collision>
      <origin xyz="-0.006 0.0055 -0.04"/>
      <geometry><box size="0.076 0.109 0.136"/></geometry>
    </collision>
  </link>
  <joint name="wrist_flex_joint" type="revolute">
    <parent link="arm_roll_link"/>
    <child link="wrist_flex_link"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-1.92" upper="1.22" effort="100.0" velocity="1.5"/>
  </joint>
  <link name="wrist_flex_link">
    <collision>
      <origin xyz="0 0 0.03"/>
      <geometry><capsule radius="0.03" length="0.03"/></geometry>
    </collision>
  </link>
  <joint name="wrist_roll_joint" type="revolute">
    <parent link="wrist_flex_link"/>
    <child link="wrist_roll_link"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.92" upper="3.67" effort="100.0" velocity="1.5"/>
  </joint>
  <link name="wrist_roll_link">
    <collision>
      <origin xyz="-0.008 0 0.094"/>
      <geometry><box size="0.078 0.102 0.092"/></geometry>
    </collision>
  </link>

  <!-- hand: approach axis is +z of hand_palm_link, fingers close along its y axis -->
  <joint name="hand_palm_joint" type="fixed">
    <parent link="wrist_roll_link"/>
    <child link="hand_palm_link"/>
    <origin xyz="0.012 0 0.1405" rpy="0 0 3.14159265359"/>
  </joint>
  <link name="hand_palm_link">
    <collision>
      <origin xyz="0 0 -0.024"/>
      <geometry><box size="0.036 0.06 0.048"/></geometry>
    </collision>
  </link>
  <joint name="hand_motor_joint" type="revolute">
    <parent link="hand_palm_link"/>
    <child link="hand_motor_dummy_link"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.798" upper="1.24" effort="100.0" velocity="1.0"/>
  </joint>
  <link name="hand_motor_dummy_link"/>

  <joint name="hand_l_proximal_joint" type="revolute">
    <parent link="hand_palm_link"/>
    <child link="hand_l_proximal_link"/>
    <origin xyz="-0.01675 -0.0245 -0.0175"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.798" upper="1.24" effort="100.0" velocity="1.0"/>
    <mimic joint="hand_motor_joint"/>
  </joint>
  <link name="hand_l_proximal_link">
    <collision>
      <origin xyz="0.01675 -0.002 0.045"/>
      <geometry><box size="0.03 0.02 0.05"/></geometry>
    </collision>
  </link>
  <!-- the distal link counter-rotates, keeping the finger pads nearly parallel -->
  <joint name="hand_l_distal_joint" type="revolute">
    <parent link="hand_l_proximal_link"/>
    <child link="hand_l_distal_link"/>
    <origin xyz="0 0 0.07"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.327" upper="0.711" effort="100.0" velocity="1.0"/>
    <mimic joint="hand_motor_joint" multiplier="-1.0" offset="-0.087"/>
  </joint>
  <link name="hand_l_distal_link">
    <collision>
      <origin xyz="0.0165 0.001 0.0175"/>
      <geometry><box size="0.039 0.034 0.043"/></geometry>
    </collision>
  </link>
  <!-- on the inner face of the finger pad -->
  <joint name="hand_l_finger_tip_frame_joint" type="fixed">
    <parent link="hand_l_distal_link"/>
    <child link="hand_l_finger_tip_frame"/>
    <origin xyz="0.01675 0.01865 0.04289" rpy="-1.57079632679 0 0"/>
  </joint>
  <link name="hand_l_finger_tip_frame"/>

  <joint name="hand_r_proximal_joint" type="revolute">
    <parent link="hand_palm_link"/>
    <child link="hand_r_proximal_link"/>
    <origin xyz="-0.01675 0.0245 -0.0175"/>
    <axis xyz="-1 0 0"/>
    <limit lower="-0.798" upper="1.24" effort="100.0" velocity="1.0"/>
    <mimic joint="hand_motor_joint"/>
  </joint>
  <link name="hand_r_proximal_link">
    <collision>
      <origin xyz="0.01675 0.002 0.045"/>
      <geometry><box size="0.03 0.02 0.05"/></geometry>
    </collision>
  </link>
  <joint name="hand_r_distal_joint" type="revolute">
    <parent link="hand_r_proximal_link"/>
    <child link="hand_r_distal_link"/>
    <origin xyz="0 0 0.07"/>
    <axis xyz="-1 0 0"/>
    <limit lower="-1.327" upper="0.711" effort="100.0" velocity="1.0"/>
    <mimic joint="hand_motor_joint" multiplier="-1.0" offset="-0.087"/>
  </joint>
  <link name="hand_r_distal_link">
    <collision>
      <origin xyz="0.0165 -0.001 0.0175"/>
      <geometry><box size="0.039 0.034 0.043"/></geometry>
    </collision>
  </link>
  <joint name="hand_r_finger_tip_frame_joint" type="fixed">
    <parent link="hand_r_distal_link"/>
    <child link="hand_r_finger_tip_frame"/>
    <origin xyz="0.01675 -0.01865 0.04289" rpy="1.57079632679 0 0"/>
  </joint>
  <link name="hand_r_finger_tip_frame"/>
</robot>
