<!--
  op3.xml - MJCF model of the ROBOTIS OP3 for the KME simulator (3D view, the body checks of
  `kme check`, its simulated run and `kme robust`). Written for MuJoCo 2.2.2 (Debian
  libmujoco-dev). Written by hand from ROBOTIS's published numbers; it is not a conversion of a
  vendor file and uses no vendor mesh.

  VENDOR DATA: ROBOTIS-GIT/ROBOTIS-OP3-Common (Apache-2.0), commit
  0780e54c2064a42089b0cf970d716ae44fec9233 (2018-06-26), op3_description/urdf/:
  * Joint origins and axes: robotis_op3.structure.{head,larm,rarm,lleg,rleg}.xacro (every rpy there
    is 0, so every body frame here is parallel to body_link: x forward, y left, z up). Body and
    joint names are the URDF's; the joints' names are op3.robot.xml's, so the description maps onto
    the model with sign +1 and offset 0.
  * Masses, centres of mass and full inertia tensors of all 21 links: robotis_op3.inertia.xacro
    (total 3.14747 kg; the op3_kinematics_dynamics.cpp link table of ROBOTIS-GIT/ROBOTIS-OP3
    @3bc2bd5 has the same masses and COMs). NOTE: the assembled OP3 is usually quoted at about
    3.5 kg (not checked against a source here); the URDF's sum is used as it is, not scaled.
  * Sole: 0.0305 m below the ankle-roll axis, centred 0.024 m ahead of it
    (op3_kinematics_dynamics.cpp r_leg_end / l_leg_end); its outline x -0.0395 ... 0.0875,
    y -0.0525 ... 0.0275 (right foot, ankle-roll frame; the left mirrors) is the bounding box of
    the foot mesh meshes/rl6.stl.
  * IMU: at the body_link origin, where ROBOTIS's Gazebo description puts it
    (robotis_op3.gazebo.xacro, imu_sensor pose 0 0 0 in body_link); the real OpenCR board sits
    elsewhere in the trunk (not modelled). The camera site is the URDF's cam joint origin.
  Why the angles are ROBOTIS's servo angles (op3.robot.xml: 2048 = 0, servo direction): the ROBOTIS
  framework and its Gazebo model drive these URDF joints with the servo angle itself, no per-joint
  sign. Checked against op3_base_module/data/ini_pose.yaml (ROBOTIS-OP3 @3bc2bd5): its sitting pose
  r_hip_pitch +70 deg, r_knee -142 deg, r_ank_pitch -70 deg (left: signs flipped) is a crouch with
  the soles parallel to the trunk with these axes (positive r_hip_pitch swings the right thigh
  forward, negative r_knee bends the knee), and r_sho_roll -45 / l_sho_roll +45 lower both arms
  from the zero pose (arms stretched sideways, horizontal). The description's limits agree:
  r_hip_pitch -0.49 ... 2.36 (flexion positive), l_hip_pitch -2.36 ... 0.49. So do ROBOTIS's
  get-up pages (motion_4095.bin): f_get_up (face down) swings the arms forward with r_sho_pitch
  +93 deg / l_sho_pitch -93, b_get_up (face up) back with r_sho_pitch -105 / l_sho_pitch +105, and
  both stand this model up (docs/standups.md "OP3").
  * Joint ranges (and ctrlrange): the description's limits (op3.robot.xml, ROBOTIS Japan's joint
    table); the URDF's +-0.9 pi are placeholders.
  * Servo: XM430-W350 at 12 V: stall torque 4.1 N m, no-load speed 46 rpm = 4.817 rad/s (ROBOTIS
    e-Manual, as docs/robot-torques.md and op3.robot.xml give them); forcerange = +-4.1 N m.

  ESTIMATED (not vendor data):
  * Collision shapes: boxes sized to the bounding boxes of ROBOTIS's link meshes (h2, ra1..ra3,
    rl3, rl4, rl6 and their mirrors). The meshes of body_link, hip-roll and ankle-pitch links are
    not in the snapshot (Git LFS): the trunk box (x -0.06 ... 0.03, y +-0.05, z -0.005 ... 0.125)
    and the two-servo hip/ankle blocks (0.064 x 0.04 x 0.04 m around the XM430 pairs) are
    estimates. head_pan_link and the hip-yaw brackets (12 g each) have no collision shape.
  * Servo model, as in nao.xml: one <position> actuator per joint, ids 1..20 in order.
      - joint damping 0.851 N m s/rad = 4.1 N m / 4.817 rad/s: the slope of the DC motor's
        torque-speed line (powered joint), so at the stall torque the joint cannot exceed the
        no-load speed;
      - armature 0.010 kg m2 ~ rotor inertia x gear ratio^2: 353.5:1 (the XM430-W350 e-Manual's
        ratio; not checked against the page here) and a rotor inertia of about 0.8e-7 kg m2 for a
        motor of this size (a guess; no published value);
      - user[0] = 0.2 N m s/rad, the damping of the LIMP joint (torque off: gear and bearing losses
        only), the same order as nao.xml's geared joints; a guess;
      - kp 80 N m/rad saturates the servo at 4.1 N m after about 3 deg of error, like the real
        high-gain position loop (ROBOTIS's P gain cannot be converted without the firmware's
        units); MuJoCo 2.2.2's <position> has no kv, the velocity feedback is the joint damping.
    Stiffness 0..1 is applied by kme::sim::MujocoSim at run time (gain, bias and forcerange scaled,
    damping = user[0] + stiffness * (damping - user[0])), as for the Nao.
  * Contact: friction 1.0, condim 3, timestep 2 ms Euler, pyramidal cone (nao.xml's settings).
  * Self-collision is off in the physics (robot geoms touch the floor only); `kme check` tests it
    geometrically and leaves out pairs that touch in the rest pose.
  No foot pressure sensors (op3.robot.xml names none); sensors: accelerometer imu_acc, gyro
  imu_gyro, trunk orientation torso_quat.
-->
<mujoco model="robotis_op3">
  <compiler angle="radian" inertiafromgeom="false" autolimits="false"/>
  <!-- nuser_jnt: user[0] = limp damping -->
  <size nuser_jnt="1"/>
  <option timestep="0.002" integrator="Euler" gravity="0 0 -9.81" cone="pyramidal"/>

  <visual>
    <headlight ambient="0.4 0.4 0.4" diffuse="0.6 0.6 0.6"/>
  </visual>

  <asset>
    <texture name="grid" type="2d" builtin="checker" rgb1="0.2 0.3 0.2" rgb2="0.25 0.35 0.25"
             width="256" height="256"/>
    <material name="grid" texture="grid" texrepeat="8 8" reflectance="0.1"/>
    <material name="shell" rgba="0.85 0.85 0.88 1"/>
    <material name="joint" rgba="0.25 0.25 0.28 1"/>
    <material name="sole" rgba="0.15 0.15 0.15 1"/>
  </asset>

  <default>
    <!-- robot geoms: contype 2 / conaffinity 1 -> touch the floor (1/2), never each other -->
    <geom contype="2" conaffinity="1" condim="3" friction="1.0 0.005 0.0001" material="shell"/>
    <!-- every joint is an XM430-W350 (see the header for the numbers) -->
    <joint type="hinge" limited="true" armature="0.010" damping="0.851" user="0.2"/>
    <position ctrllimited="true" forcelimited="true" kp="80" forcerange="-4.1 4.1"/>
    <site group="3" rgba="1 0.2 0.2 0.4"/>
  </default>

  <worldbody>
    <light name="sun" pos="0 0 3" dir="0 0 -1" directional="true" diffuse="0.7 0.7 0.7"/>
    <geom name="floor" type="plane" size="5 5 0.1" material="grid" contype="1" conaffinity="2"/>

    <!-- trunk: free floating; its origin is the URDF's body_link origin, level with the hip-yaw
         axes. At qpos0 (all joints 0: straight legs, arms sideways) the soles are 0.27915 m below
         it (0.0285 + 0.11015 + 0.110 + 0.0305); the C++ reset() computes the height itself. -->
    <body name="body_link" pos="0 0 0.27915">
      <freejoint name="root"/>
      <inertial pos="-0.01501 0.00013 0.06582" mass="1.34928" fullinertia="0.00340499 0.00296939 0.00317331 5.72e-06 -4.256e-05 -5.9e-07"/>
      <geom name="trunk" type="box" pos="-0.015 0 0.06" size="0.045 0.05 0.065"/>
      <site name="imu" pos="0 0 0" size="0.005" type="sphere"/>

      <!-- head -->
      <body name="head_pan_link" pos="-0.001 0 0.1365">
        <joint name="head_pan" axis="0 0 1" range="-2.35619 2.35619"/>
        <inertial pos="0.00233 0 0.00823" mass="0.01176" fullinertia="3.97e-06 1.65e-06 3.87e-06 0 -3.1e-07 0"/>
        <body name="head_tilt_link" pos="0.01 0.019 0.0285">
          <joint name="head_tilt" axis="0 -1 0" range="-2.35619 1.5708"/>
          <inertial pos="0.0023 -0.01863 0.0277" mass="0.13631" fullinertia="0.00010612 8.721e-05 4.529e-05 1.1e-07 -9.1e-06 8.4e-07"/>
          <geom name="head" type="box" pos="0.006 -0.019 0.028" size="0.0223 0.047 0.039"/>
          <site name="camera" pos="0.01425 -0.019 0.04975" size="0.004"/>
        </body>
      </body>

      <!-- left arm -->
      <body name="l_sho_pitch_link" pos="-0.001 0.06 0.111">
        <joint name="l_sho_pitch" axis="0 1 0" range="-3.12414 3.12414"/>
        <inertial pos="0 0.00823 -0.00233" mass="0.01176" fullinertia="1.65e-06 3.87e-06 3.97e-06 0 0 3.1e-07"/>
        <geom name="l_shoulder" type="box" pos="0 0.0155 -0.00375" size="0.021 0.0155 0.01625" material="joint"/>
        <body name="l_sho_roll_link" pos="0.019 0.0285 -0.01">
          <joint name="l_sho_roll" axis="-1 0 0" range="-1.74533 2.0944"/>
          <inertial pos="-0.01844 0.04514 0.00028" mass="0.17758" fullinertia="0.00022804 3.042e-05 0.00023474 -1e-08 3e-08 5.9e-07"/>
          <geom name="l_upper_arm" type="box" pos="-0.0168 0.0453 0.0007" size="0.0212 0.0565 0.0151"/>
          <body name="l_el_link" pos="0 0.0904 -0.0001">
            <joint name="l_el" axis="1 0 0" range="-2.35619 2.35619"/>
            <inertial pos="-0.019 0.07033 0.0038" mass="0.04127" fullinertia="6.196e-05 1.231e-05 6.854e-05 0 0 -3.72e-06"/>
            <geom name="l_forearm" type="box" pos="-0.019 0.072 0" size="0.021 0.0745 0.015"/>
            <site name="l_hand_tip" pos="-0.019 0.1465 0" size="0.005"/>
          </body>
        </body>
      </body>

      <!-- right arm -->
      <body name="r_sho_pitch_link" pos="-0.001 -0.06 0.111">
        <joint name="r_sho_pitch" axis="0 -1 0" range="-3.12414 3.12414"/>
        <inertial pos="0 -0.00823 -0.00233" mass="0.01176" fullinertia="1.65e-06 3.87e-06 3.97e-06 0 0 -3.1e-07"/>
        <geom name="r_shoulder" type="box" pos="0 -0.0155 -0.00375" size="0.021 0.0155 0.01625" material="joint"/>
        <body name="r_sho_roll_link" pos="0.019 -0.0285 -0.01">
          <joint name="r_sho_roll" axis="-1 0 0" range="-2.0944 1.74533"/>
          <inertial pos="-0.01844 -0.04514 0.00028" mass="0.17758" fullinertia="0.00022804 3.042e-05 0.00023474 1e-08 3e-08 -5.9e-07"/>
          <geom name="r_upper_arm" type="box" pos="-0.0168 -0.0453 0.0007" size="0.0212 0.0565 0.0151"/>
          <body name="r_el_link" pos="0 -0.0904 -0.0001">
            <joint name="r_el" axis="1 0 0" range="-2.35619 2.35619"/>
            <inertial pos="-0.019 -0.07033 0.0038" mass="0.04127" fullinertia="6.196e-05 1.231e-05 6.854e-05 0 0 3.72e-06"/>
            <geom name="r_forearm" type="box" pos="-0.019 -0.072 0" size="0.021 0.0745 0.015"/>
            <site name="r_hand_tip" pos="-0.019 -0.1465 0" size="0.005"/>
          </body>
        </body>
      </body>

      <!-- left leg -->
      <body name="l_hip_yaw_link" pos="0 0.035 0">
        <joint name="l_hip_yaw" axis="0 0 -1" range="-1.5708 0.785398"/>
        <inertial pos="-0.00157 0 -0.00774" mass="0.01181" fullinertia="1.51e-06 4.3e-06 4.12e-06 0 1e-08 0"/>
        <body name="l_hip_roll_link" pos="-0.024 0 -0.0285">
          <joint name="l_hip_roll" axis="-1 0 0" range="-1.5708 0.785398"/>
          <inertial pos="0.00388 0.00028 -0.01214" mass="0.17886" fullinertia="4.661e-05 0.00012523 0.00010857 -1.01e-06 -1.31e-06 -6e-08"/>
          <geom name="l_hip" type="box" pos="0.012 0 -0.012" size="0.032 0.02 0.02" material="joint"/>
          <body name="l_hip_pitch_link" pos="0.0241 0.019 0">
            <joint name="l_hip_pitch" axis="0 1 0" range="-2.35619 0.488692"/>
            <inertial pos="0.00059 -0.01901 -0.08408" mass="0.11543" fullinertia="0.00010499 9.613e-05 2.493e-05 -1e-08 -7.1e-07 3.53e-06"/>
            <geom name="l_thigh" type="box" pos="0.0005 -0.0188 -0.0595" size="0.0155 0.0232 0.062"/>
            <body name="l_knee_link" pos="0 0 -0.11015">
              <joint name="l_knee" axis="0 1 0" range="-2.35619 2.58309"/>
              <inertial pos="0 -0.02151 -0.055" mass="0.04015" fullinertia="3.715e-05 2.751e-05 1.511e-05 0 0 0"/>
              <geom name="l_shank" type="box" pos="0 -0.02 -0.055" size="0.015 0.022 0.0575"/>
              <body name="l_ank_pitch_link" pos="0 0 -0.11">
                <joint name="l_ank_pitch" axis="0 -1 0" range="-0.488692 1.91986"/>
                <inertial pos="-0.02022 -0.01872 0.01214" mass="0.17886" fullinertia="4.661e-05 0.00012523 0.00010857 -1.01e-06 1.31e-06 6e-08"/>
                <geom name="l_ankle" type="box" pos="-0.012 -0.019 0.012" size="0.032 0.02 0.02" material="joint"/>
                <body name="l_ank_roll_link" pos="-0.0241 -0.019 0">
                  <joint name="l_ank_roll" axis="1 0 0" range="-1.39626 1.5708"/>
                  <inertial pos="0.02373 0.01037 -0.0276" mass="0.06934" fullinertia="4.034e-05 7.874e-05 0.00011579 -1.9e-07 1.2e-07 1.01e-06"/>
                  <geom name="l_sole" type="box" pos="0.024 0.0125 -0.023" size="0.0635 0.04 0.0075" material="sole"/>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>

      <!-- right leg -->
      <body name="r_hip_yaw_link" pos="0 -0.035 0">
        <joint name="r_hip_yaw" axis="0 0 -1" range="-0.785398 1.5708"/>
        <inertial pos="-0.00157 0 -0.00774" mass="0.01181" fullinertia="1.51e-06 4.3e-06 4.12e-06 0 1e-08 0"/>
        <body name="r_hip_roll_link" pos="-0.024 0 -0.0285">
          <joint name="r_hip_roll" axis="-1 0 0" range="-0.785398 1.5708"/>
          <inertial pos="0.00388 -0.00028 -0.01214" mass="0.17886" fullinertia="4.661e-05 0.00012523 0.00010857 1.01e-06 -1.31e-06 6e-08"/>
          <geom name="r_hip" type="box" pos="0.012 0 -0.012" size="0.032 0.02 0.02" material="joint"/>
          <body name="r_hip_pitch_link" pos="0.0241 -0.019 0">
            <joint name="r_hip_pitch" axis="0 -1 0" range="-0.488692 2.35619"/>
            <inertial pos="0.00059 0.01901 -0.08408" mass="0.11543" fullinertia="0.00010499 9.613e-05 2.493e-05 1e-08 -7.1e-07 -3.53e-06"/>
            <geom name="r_thigh" type="box" pos="0.0005 0.0188 -0.0595" size="0.0155 0.0232 0.062"/>
            <body name="r_knee_link" pos="0 0 -0.11015">
              <joint name="r_knee" axis="0 -1 0" range="-2.58309 2.35619"/>
              <inertial pos="0 0.02151 -0.055" mass="0.04015" fullinertia="3.715e-05 2.751e-05 1.511e-05 0 0 0"/>
              <geom name="r_shank" type="box" pos="0 0.02 -0.055" size="0.015 0.022 0.0575"/>
              <body name="r_ank_pitch_link" pos="0 0 -0.11">
                <joint name="r_ank_pitch" axis="0 1 0" range="-1.91986 0.488692"/>
                <inertial pos="-0.02022 0.01872 0.01214" mass="0.17886" fullinertia="4.661e-05 0.00012523 0.00010857 1.01e-06 1.31e-06 -6e-08"/>
                <geom name="r_ankle" type="box" pos="-0.012 0.019 0.012" size="0.032 0.02 0.02" material="joint"/>
                <body name="r_ank_roll_link" pos="-0.0241 0.019 0">
                  <joint name="r_ank_roll" axis="1 0 0" range="-1.5708 1.39626"/>
                  <inertial pos="0.02373 -0.01037 -0.0276" mass="0.06934" fullinertia="4.034e-05 7.874e-05 0.00011579 1.9e-07 1.2e-07 -1.01e-06"/>
                  <geom name="r_sole" type="box" pos="0.024 -0.0125 -0.023" size="0.0635 0.04 0.0075" material="sole"/>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <!-- viewers' rest pose (mujoco-simulate "Load key"): all joints 0 standing on the soles;
       kme::sim::MujocoSim::reset() computes the description's rest state itself -->
  <keyframe>
    <key name="rest" qpos="0 0 0.27915 1 0 0 0  0 0  0 0 0  0 0 0  0 0 0 0 0 0  0 0 0 0 0 0"/>
  </keyframe>

  <!-- actuators in servo id order; ctrlrange = joint range, forcerange +-4.1 N m (default) -->
  <actuator>
    <position name="r_sho_pitch" joint="r_sho_pitch" ctrlrange="-3.12414 3.12414"/>  <!-- id 1 -->
    <position name="l_sho_pitch" joint="l_sho_pitch" ctrlrange="-3.12414 3.12414"/>  <!-- id 2 -->
    <position name="r_sho_roll"  joint="r_sho_roll"  ctrlrange="-2.0944 1.74533"/>  <!-- id 3 -->
    <position name="l_sho_roll"  joint="l_sho_roll"  ctrlrange="-1.74533 2.0944"/>  <!-- id 4 -->
    <position name="r_el"        joint="r_el"        ctrlrange="-2.35619 2.35619"/>  <!-- id 5 -->
    <position name="l_el"        joint="l_el"        ctrlrange="-2.35619 2.35619"/>  <!-- id 6 -->
    <position name="r_hip_yaw"   joint="r_hip_yaw"   ctrlrange="-0.785398 1.5708"/>  <!-- id 7 -->
    <position name="l_hip_yaw"   joint="l_hip_yaw"   ctrlrange="-1.5708 0.785398"/>  <!-- id 8 -->
    <position name="r_hip_roll"  joint="r_hip_roll"  ctrlrange="-0.785398 1.5708"/>  <!-- id 9 -->
    <position name="l_hip_roll"  joint="l_hip_roll"  ctrlrange="-1.5708 0.785398"/>  <!-- id 10 -->
    <position name="r_hip_pitch" joint="r_hip_pitch" ctrlrange="-0.488692 2.35619"/>  <!-- id 11 -->
    <position name="l_hip_pitch" joint="l_hip_pitch" ctrlrange="-2.35619 0.488692"/>  <!-- id 12 -->
    <position name="r_knee"      joint="r_knee"      ctrlrange="-2.58309 2.35619"/>  <!-- id 13 -->
    <position name="l_knee"      joint="l_knee"      ctrlrange="-2.35619 2.58309"/>  <!-- id 14 -->
    <position name="r_ank_pitch" joint="r_ank_pitch" ctrlrange="-1.91986 0.488692"/>  <!-- id 15 -->
    <position name="l_ank_pitch" joint="l_ank_pitch" ctrlrange="-0.488692 1.91986"/>  <!-- id 16 -->
    <position name="r_ank_roll"  joint="r_ank_roll"  ctrlrange="-1.5708 1.39626"/>  <!-- id 17 -->
    <position name="l_ank_roll"  joint="l_ank_roll"  ctrlrange="-1.39626 1.5708"/>  <!-- id 18 -->
    <position name="head_pan"    joint="head_pan"    ctrlrange="-2.35619 2.35619"/>  <!-- id 19 -->
    <position name="head_tilt"   joint="head_tilt"   ctrlrange="-2.35619 1.5708"/>  <!-- id 20 -->
  </actuator>

  <sensor>
    <accelerometer name="imu_acc"  site="imu"/>
    <gyro          name="imu_gyro" site="imu"/>
    <framequat     name="torso_quat" objtype="body" objname="body_link"/>
  </sensor>
</mujoco>
