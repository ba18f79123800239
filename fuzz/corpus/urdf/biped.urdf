<?xml version="1.0"?>
<!-- A small biped for the import tests: a pelvis and two six-joint legs (hip yaw, roll, pitch,
     knee, ankle pitch, roll), 0.12 m thighs and shins, 0.10 x 0.06 m feet; 1.9 kg. -->
<robot name="test_biped">
  <link name="pelvis">
    <inertial><origin xyz="0 0 0.02"/><mass value="0.7"/><inertia ixx="0.002" iyy="0.001" izz="0.002" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0 0 0.02"/><geometry><box size="0.06 0.12 0.06"/></geometry></collision>
  </link>

  <!-- left leg -->
  <link name="l_hip1"><inertial><mass value="0.05"/><inertia ixx="1e-5" iyy="1e-5" izz="1e-5" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="l_hip2"><inertial><mass value="0.05"/><inertia ixx="1e-5" iyy="1e-5" izz="1e-5" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="l_thigh">
    <inertial><origin xyz="0 0 -0.06"/><mass value="0.2"/><inertia ixx="3e-4" iyy="3e-4" izz="5e-5" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0 0 -0.06"/><geometry><cylinder radius="0.02" length="0.08"/></geometry></collision>
  </link>
  <link name="l_shin">
    <inertial><origin xyz="0 0 -0.06"/><mass value="0.15"/><inertia ixx="2e-4" iyy="2e-4" izz="4e-5" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0 0 -0.06"/><geometry><cylinder radius="0.018" length="0.08"/></geometry></collision>
  </link>
  <link name="l_ankle"><inertial><mass value="0.05"/><inertia ixx="1e-5" iyy="1e-5" izz="1e-5" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="l_foot">
    <inertial><origin xyz="0.01 0 -0.02"/><mass value="0.1"/><inertia ixx="5e-5" iyy="1e-4" izz="1e-4" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0.01 0 -0.025"/><geometry><box size="0.10 0.06 0.01"/></geometry></collision>
  </link>
  <joint name="l_hip_yaw" type="revolute"><parent link="pelvis"/><child link="l_hip1"/><origin xyz="0 0.04 -0.01"/><axis xyz="0 0 1"/><limit lower="-0.8" upper="0.8" effort="4" velocity="6"/></joint>
  <joint name="l_hip_roll" type="revolute"><parent link="l_hip1"/><child link="l_hip2"/><axis xyz="1 0 0"/><limit lower="-0.4" upper="0.6" effort="6" velocity="6"/></joint>
  <joint name="l_hip_pitch" type="revolute"><parent link="l_hip2"/><child link="l_thigh"/><axis xyz="0 1 0"/><limit lower="-1.6" upper="0.5" effort="6" velocity="6"/></joint>
  <joint name="l_knee" type="revolute"><parent link="l_thigh"/><child link="l_shin"/><origin xyz="0 0 -0.12"/><axis xyz="0 1 0"/><limit lower="0" upper="2.2" effort="6" velocity="6"/></joint>
  <joint name="l_ankle_pitch" type="revolute"><parent link="l_shin"/><child link="l_ankle"/><origin xyz="0 0 -0.12"/><axis xyz="0 1 0"/><limit lower="-1.2" upper="0.9" effort="6" velocity="6"/></joint>
  <joint name="l_ankle_roll" type="revolute"><parent link="l_ankle"/><child link="l_foot"/><axis xyz="1 0 0"/><limit lower="-0.4" upper="0.6" effort="4" velocity="6"/></joint>

  <!-- right leg: the left one mirrored -->
  <link name="r_hip1"><inertial><mass value="0.05"/><inertia ixx="1e-5" iyy="1e-5" izz="1e-5" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="r_hip2"><inertial><mass value="0.05"/><inertia ixx="1e-5" iyy="1e-5" izz="1e-5" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="r_thigh">
    <inertial><origin xyz="0 0 -0.06"/><mass value="0.2"/><inertia ixx="3e-4" iyy="3e-4" izz="5e-5" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0 0 -0.06"/><geometry><cylinder radius="0.02" length="0.08"/></geometry></collision>
  </link>
  <link name="r_shin">
    <inertial><origin xyz="0 0 -0.06"/><mass value="0.15"/><inertia ixx="2e-4" iyy="2e-4" izz="4e-5" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0 0 -0.06"/><geometry><cylinder radius="0.018" length="0.08"/></geometry></collision>
  </link>
  <link name="r_ankle"><inertial><mass value="0.05"/><inertia ixx="1e-5" iyy="1e-5" izz="1e-5" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="r_foot">
    <inertial><origin xyz="0.01 0 -0.02"/><mass value="0.1"/><inertia ixx="5e-5" iyy="1e-4" izz="1e-4" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0.01 0 -0.025"/><geometry><box size="0.10 0.06 0.01"/></geometry></collision>
  </link>
  <joint name="r_hip_yaw" type="revolute"><parent link="pelvis"/><child link="r_hip1"/><origin xyz="0 -0.04 -0.01"/><axis xyz="0 0 1"/><limit lower="-0.8" upper="0.8" effort="4" velocity="6"/></joint>
  <joint name="r_hip_roll" type="revolute"><parent link="r_hip1"/><child link="r_hip2"/><axis xyz="1 0 0"/><limit lower="-0.6" upper="0.4" effort="6" velocity="6"/></joint>
  <joint name="r_hip_pitch" type="revolute"><parent link="r_hip2"/><child link="r_thigh"/><axis xyz="0 1 0"/><limit lower="-1.6" upper="0.5" effort="6" velocity="6"/></joint>
  <joint name="r_knee" type="revolute"><parent link="r_thigh"/><child link="r_shin"/><origin xyz="0 0 -0.12"/><axis xyz="0 1 0"/><limit lower="0" upper="2.2" effort="6" velocity="6"/></joint>
  <joint name="r_ankle_pitch" type="revolute"><parent link="r_shin"/><child link="r_ankle"/><origin xyz="0 0 -0.12"/><axis xyz="0 1 0"/><limit lower="-1.2" upper="0.9" effort="6" velocity="6"/></joint>
  <joint name="r_ankle_roll" type="revolute"><parent link="r_ankle"/><child link="r_foot"/><axis xyz="1 0 0"/><limit lower="-0.6" upper="0.4" effort="4" velocity="6"/></joint>
</robot>
