<!--
  nao.xml - MJCF model of the Aldebaran/SoftBank Nao H25 (V5/V6 kinematics) for the KME simulator.
  Written for MuJoCo 2.2.2 (Debian libmujoco-dev). Written by hand from public numbers; it is not
  a conversion of any vendor file.

  Where the numbers come from (public sources: the ros-naoqi nao_robot repository,
  nao_description/urdf/naoV50_generated_urdf/nao.urdf; the B-Human code release,
  Config/Robots/Default/{jointLimits,robotDimensions,massCalibration}.cfg; the Aldebaran
  documentation pages "links", "motors", "masses", "bodyparts" and "FSRs" at doc.aldebaran.com;
  "the facts sheet" below is KME's digest of these):
  * Joint names, axes, limits and efforts: ros-naoqi nao_description URDF (V5) as quoted in the
    facts sheet, table "Limits, speeds, torques". Enforced limits are the documented V5 limits, not
    the legacy KME naoRC.xml ones. The HeadPitch/HeadYaw shell-collision limit table is NOT modelled.
  * Link offsets: Aldebaran "links" table (H25 V3.3, the URDF agrees): NeckOffsetZ 0.1265,
    ShoulderOffsetY 0.098, ShoulderOffsetZ 0.100, UpperArmLength 0.105, ElbowOffsetY 0.015,
    LowerArmLength 0.05595, HandOffsetX 0.05775, HandOffsetZ 0.01231, HipOffsetY 0.050,
    HipOffsetZ 0.085, ThighLength 0.100, TibiaLength 0.1029, FootHeight 0.04519.
  * Masses and centres of mass: URDF (V5 H25) as quoted in the facts sheet (total 5.3054 kg).
    The LHand/RHand mass is split into a wrist body (0.17533 kg) and a 0.010 kg "finger" body that
    the LHand/RHand hinge moves; the wrist keeps the sheet's COM (error < 1 mm).
  * Inertia: torso diagonal from the URDF (0.00308361 0.0028835 0.0015924). ALL OTHER INERTIAS ARE
    APPROXIMATE: diagonals estimated from mass and link size (rod/box/sphere formulas), not measured.
  * Foot sole: a 0.16 x 0.09 m box whose lower face is FootHeight below the ankle. Its placement
    (x -0.06 ... 0.10, y -0.04 ... 0.05 for the left foot in the ankle frame) is chosen to contain
    the FSR positions of the Aldebaran "FSRs" page (e.g. LFsrFL 0.07025/0.0299,
    LFsrRR -0.02965/-0.0191). Collision shapes of the other links are rough capsules/boxes; the
    chest front (chest), the lower pelvis (pelvis) and the upper arms are sized to the V6 shell
    (issue 18) from B-Human's SimRobot Nao V6 (BH at the geoms: bhuman/BHumanCodeRelease@d89d603,
    Config/Scenes/Includes/NaoV6H25.rsi3: its collision primitives and the bounding boxes of its V6
    shell meshes) and Webots' Nao (WB: cyberbotics/webots@953c154, projects/robots/softbank/nao/protos/
    Nao.proto: boundingObject shapes); numbers at each geom. Not yet: the hands and the rear of the
    hip shells (the sources disagree on the hands' section, and the stand-ups from the back turn on
    both; docs/standups.md "Colliders").
  * Actuators: one <position> servo per joint, forcerange = +-effort of the facts sheet. kp (servo
    gain), damping and armature are TUNED ESTIMATES, not vendor data:
      - armature ~ rotor inertia x gear ratio^2 (order of magnitude; ratios from the sheet's motor
        list, matched by no-load speed: 4.16 rad/s = 201.3:1, 6.40 = 130.85:1, 8.27 = 150.27:1,
        7.19 = 173.22:1),
      - joint damping (the "damping" attribute) is the damping of the POWERED joint:
        effort / vmax of the facts sheet, the slope of a DC motor's torque-speed line, so that at
        the effort limit the joint cannot exceed the documented no-load speed,
      - the joint's user[0] is the damping of the LIMP joint (gear and bearing losses only),
      - kp saturates the servo at the effort limit after a few degrees of error, as the real
        high-gain position loop does. MuJoCo 2.2.2 <position> has no kv, so the velocity feedback
        of the servo is the joint damping.
    Stiffness 0..1 is implemented by the C++ side (kme::sim::MujocoSim) at run time by scaling
    each actuator's gainprm[0], biasprm[1] and forcerange by the stiffness, and setting the joint
    damping to user[0] + stiffness * (damping - user[0]). Stiffness 0 = limp: no servo force,
    only the limp damping. A plain viewer (mujoco-simulate) shows the model at stiffness 1.
  * HipYawPitch: the real robot has ONE motor for LHipYawPitch and RHipYawPitch. Here the two
    joints are tied by an <equality><joint> constraint (mechanical coupling, also when limp), and
    both keep their own actuator (26 actuators named like the joints). The C++ side always sends
    RHipYawPitch the LHipYawPitch command and stiffness (LHipYawPitch takes priority, as on NAOqi),
    so the two servos never fight. Approximation: the coupled pair can deliver up to 2 x 3.348 N m.
  * LHand/RHand: modelled as a small hinge (range 0..1, taken as radians) that moves a 10 g finger.
  * IMU site position (-0.008, 0.006, 0.027) in the torso is approximate.
  * Self-collision is off (robot geoms collide with the floor only).
  Frames: x forward, y left, z up; the torso body origin is the Nao "torso" reference point
  (0.1265 m below HeadYaw).

  Sensors: accelerometer (imu_acc, specific force in the IMU frame: +9.81 on z when upright and
  still), gyro (imu_gyro), torso orientation (torso_quat), and 8 touch sensors, one per sole
  quadrant, in LoLA FSR order: left FL, FR, RL, RR, then right FL, FR, RL, RR (newtons).
-->
<mujoco model="nao_h25">
  <compiler angle="radian" inertiafromgeom="false" autolimits="false"/>
  <!-- Euler integrator: joint damping is integrated implicitly. Stable (tested) from 2 to 5 ms;
       2 ms is the default for accurate contacts. nuser_jnt: user[0] = limp damping. -->
  <size nuser_jnt="1"/>
  <option timestep="0.002" integrator="Euler" gravity="0 0 -9.81" cone="pyramidal"/>

  <visual>
    <headlight ambient="0.4 0.4 0.4" diffuse="0.6 0.6 0.6"/>
  </visual>

  <asset>
    <texture name="grid" type="2d" builtin="checker" rgb1="0.2 0.3 0.2" rgb2="0.25 0.35 0.25"
             width="256" height="256"/>
    <material name="grid" texture="grid" texrepeat="8 8" reflectance="0.1"/>
    <material name="shell" rgba="0.92 0.92 0.92 1"/>
    <material name="joint" rgba="0.45 0.45 0.5 1"/>
    <material name="sole" rgba="0.2 0.2 0.2 1"/>
  </asset>

  <default>
    <!-- robot geoms: contype 2 / conaffinity 1 -> touch the floor (1/2), never each other -->
    <geom contype="2" conaffinity="1" condim="3" friction="1.0 0.005 0.0001" material="shell"/>
    <joint type="hinge" limited="true" armature="0.0006" damping="0.05" user="0.05"/>
    <position ctrllimited="true" forcelimited="true"/>
    <site group="3" rgba="1 0.2 0.2 0.4"/>

    <!-- leg motors with the 201.3:1 gear (HipYawPitch, HipRoll, AnkleRoll; 4.16 rad/s) -->
    <default class="leg201">
      <joint armature="0.004" user="0.2"/>
      <position kp="60"/>
    </default>
    <!-- leg motors with the 130.85:1 gear (HipPitch, KneePitch, AnklePitch; 6.40 rad/s) -->
    <default class="leg130">
      <joint armature="0.0017" user="0.12"/>
      <position kp="60"/>
    </default>
    <!-- RE-max 17, 150.27:1 (HeadYaw, ShoulderPitch, ElbowYaw; 8.27 rad/s) -->
    <default class="arm150">
      <joint armature="0.0006" user="0.04"/>
      <position kp="25"/>
    </default>
    <!-- RE-max 17, 173.22:1 (HeadPitch, ShoulderRoll, ElbowRoll; 7.19 rad/s) -->
    <default class="arm173">
      <joint armature="0.0008" user="0.05"/>
      <position kp="25"/>
    </default>
    <default class="wrist">
      <joint armature="0.0001" user="0.004"/>
      <position kp="4"/>
    </default>
    <default class="hand">
      <joint armature="0.0001" user="0.01"/>
      <position kp="2"/>
    </default>
    <default class="fsr">
      <site type="box" size="0.0425 0.025 0.01" group="4" rgba="0.1 0.4 1 0.3"/>
    </default>
  </default>

  <worldbody>
    <light name="sun" pos="0 0 3" dir="0 0 -1" directional="true" diffuse="0.7 0.7 0.7"/>
    <geom name="floor" type="plane" size="5 5 0.1" material="grid" contype="1" conaffinity="2"/>

    <!-- torso: free floating. At qpos0 (all joints 0, straight legs) the soles are 0.4 mm above the
         floor; the C++ reset() computes the height for its rest pose itself. -->
    <body name="torso" pos="0 0 0.3335">
      <freejoint name="root"/>
      <inertial pos="-0.00413 0 0.04342" mass="1.04956" diaginertia="0.00308361 0.0028835 0.0015924"/>
      <geom name="torso" type="box" pos="-0.008 0 0.04" size="0.045 0.07 0.075"/>
      <!-- shell (issue 18): the chest, in front of the torso box (x 0.037..0.056, y +-0.044,
           z 0.015..0.090); the waist below it (front +0.037..0.041 at z -0.03..0.01) stays the torso box.
           Sources: V6 shell mesh (naoTorsoV6_0/_jersey in BH): front +0.054..+0.057 over z 0.030..0.080
           at |y| < 0.032, beyond +0.050 over z 0.020..0.090 at |y| < 0.044; Webots Nao torso
           boundingObject, a capsule of radius 0.055 about the torso z axis, cylinder z 0.040..0.070
           (front +0.055 there, +0.049 at z 0.015) (WB); B-Human SimRobot torso box, depth 100 mm
           (front +0.050) (BH). -->
      <geom name="chest" type="box" pos="0.0465 0 0.0525" size="0.0095 0.044 0.0375"/>
      <!-- shell (issue 18): the lower torso shell below the torso box, fixed to the torso,
           x -0.040..0.049, y +-0.036, z -0.066..-0.035. Source: V6 mesh naoTorsoV6_0 in BH:
           x -0.041..+0.050 over z -0.06..-0.03, y +-0.036 at z -0.05..-0.04 (+-0.027 at -0.055,
           +-0.024 at -0.065; the crotch narrows down to z -0.096); B-Human's SimRobot torso box reaches
           down to z -0.075 with its front at +0.050 (BH). The rear of the HipYawPitch shells, lower
           still when the robot lies on its back, is not modelled yet (docs/standups.md "Colliders"). -->
      <geom name="pelvis" type="box" pos="0.0045 0 -0.0505" size="0.0445 0.036 0.0155"/>
      <site name="imu" pos="-0.008 0.006 0.027" size="0.005" type="sphere"/>

      <!-- head -->
      <body name="Neck" pos="0 0 0.1265">
        <joint name="HeadYaw" class="arm150" damping="0.187" axis="0 0 1" range="-2.08567 2.08567"/>
        <inertial pos="-0.00001 0 -0.02742" mass="0.07842" diaginertia="2.5e-5 2.5e-5 6e-6"/>
        <geom name="neck" type="capsule" fromto="0 0 -0.03 0 0 0" size="0.015" material="joint"/>
        <body name="Head" pos="0 0 0">
          <joint name="HeadPitch" class="arm173" damping="0.213" axis="0 1 0" range="-0.671952 0.514872"/>
          <inertial pos="-0.00112 0 0.05258" mass="0.60533" diaginertia="0.0011 0.0011 0.0006"/>
          <geom name="head" type="sphere" pos="-0.005 0 0.062" size="0.058"/>
        </body>
      </body>

      <!-- left arm -->
      <body name="LShoulder" pos="0 0.098 0.100">
        <joint name="LShoulderPitch" class="arm150" damping="0.161" axis="0 1 0" range="-2.08567 2.08567"/>
        <inertial pos="-0.00165 -0.02663 0.00014" mass="0.09304" diaginertia="3e-5 1.5e-5 3e-5"/>
        <body name="LBicep" pos="0 0 0">
          <joint name="LShoulderRoll" class="arm173" damping="0.248" axis="0 0 1" range="-0.314159 1.32645"/>
          <inertial pos="0.02455 0.00563 0.0033" mass="0.15777" diaginertia="5e-5 1.7e-4 1.7e-4"/>
          <!-- shell (issue 18): upper arm from x -0.043 (behind the shoulder axis) to +0.095, tilted 7 deg outward,
               radius 0.025 (was x -0.015..0.110). Sources: Webots LShoulder boundingObject capsule r 0.024,
               height 0.09, centre (0.027, 0.005, 0), axis (0.993, 0.121, 0) = x -0.042..0.096 (WB);
               B-Human LUpperArm box 140 x 50 x 50 mm at x 0.025, turned 10 deg about z = x -0.044..0.094
               (BH). V6 mesh naoLShoulderRollV6: x -0.047..0.122, tube z +-0.025..0.029. -->
          <geom name="l_bicep" type="capsule" fromto="-0.018 0 0 0.070 0.011 0" size="0.025"/>
          <body name="LElbow" pos="0.105 0.015 0">
            <joint name="LElbowYaw" class="arm150" damping="0.187" axis="1 0 0" range="-2.08567 2.08567"/>
            <inertial pos="-0.02744 0 -0.00014" mass="0.06483" diaginertia="1e-5 2e-5 2e-5"/>
            <body name="LForeArm" pos="0 0 0">
              <joint name="LElbowRoll" class="arm173" damping="0.213" axis="0 0 1" range="-1.54462 -0.0349066"/>
              <inertial pos="0.02556 0.00281 0.00076" mass="0.07761" diaginertia="1.6e-5 2.8e-5 2.8e-5"/>
              <geom name="l_forearm" type="capsule" fromto="0 0 0 0.05 0 0" size="0.022"/>
              <body name="LWrist" pos="0.05595 0 0">
                <joint name="LWristYaw" class="wrist" damping="0.0166" axis="1 0 0" range="-1.82387 1.82387"/>
                <inertial pos="0.03434 -0.00088 0.00308" mass="0.17533" diaginertia="3.5e-5 9e-5 9e-5"/>
                <geom name="l_hand" type="capsule" fromto="0.01 0 0 0.045 0 -0.006" size="0.02"/>
                <site name="l_hand_tip" pos="0.05775 0 -0.01231" size="0.005"/>
                <body name="LFinger" pos="0.045 0 -0.006">
                  <joint name="LHand" class="hand" damping="0.035" axis="0 1 0" range="0 1"/>
                  <inertial pos="0.012 0 0" mass="0.010" diaginertia="1e-6 2e-6 2e-6"/>
                  <geom name="l_finger" type="capsule" fromto="0 0 0 0.025 0 0" size="0.008" material="joint"/>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>

      <!-- right arm: left mirrored in y (COM y negated, roll limits mirrored) -->
      <body name="RShoulder" pos="0 -0.098 0.100">
        <joint name="RShoulderPitch" class="arm150" damping="0.161" axis="0 1 0" range="-2.08567 2.08567"/>
        <inertial pos="-0.00165 0.02663 0.00014" mass="0.09304" diaginertia="3e-5 1.5e-5 3e-5"/>
        <body name="RBicep" pos="0 0 0">
          <joint name="RShoulderRoll" class="arm173" damping="0.248" axis="0 0 1" range="-1.32645 0.314159"/>
          <inertial pos="0.02455 -0.00563 0.0033" mass="0.15777" diaginertia="5e-5 1.7e-4 1.7e-4"/>
          <!-- shell (issue 18): the left upper arm mirrored in y (sources there) -->
          <geom name="r_bicep" type="capsule" fromto="-0.018 0 0 0.070 -0.011 0" size="0.025"/>
          <body name="RElbow" pos="0.105 -0.015 0">
            <joint name="RElbowYaw" class="arm150" damping="0.187" axis="1 0 0" range="-2.08567 2.08567"/>
            <inertial pos="-0.02744 0 -0.00014" mass="0.06483" diaginertia="1e-5 2e-5 2e-5"/>
            <body name="RForeArm" pos="0 0 0">
              <joint name="RElbowRoll" class="arm173" damping="0.213" axis="0 0 1" range="0.0349066 1.54462"/>
              <inertial pos="0.02556 -0.00281 0.00076" mass="0.07761" diaginertia="1.6e-5 2.8e-5 2.8e-5"/>
              <geom name="r_forearm" type="capsule" fromto="0 0 0 0.05 0 0" size="0.022"/>
              <body name="RWrist" pos="0.05595 0 0">
                <joint name="RWristYaw" class="wrist" damping="0.0166" axis="1 0 0" range="-1.82387 1.82387"/>
                <inertial pos="0.03434 0.00088 0.00308" mass="0.17533" diaginertia="3.5e-5 9e-5 9e-5"/>
                <geom name="r_hand" type="capsule" fromto="0.01 0 0 0.045 0 -0.006" size="0.02"/>
                <site name="r_hand_tip" pos="0.05775 0 -0.01231" size="0.005"/>
                <body name="RFinger" pos="0.045 0 -0.006">
                  <joint name="RHand" class="hand" damping="0.035" axis="0 1 0" range="0 1"/>
                  <inertial pos="0.012 0 0" mass="0.010" diaginertia="1e-6 2e-6 2e-6"/>
                  <geom name="r_finger" type="capsule" fromto="0 0 0 0.025 0 0" size="0.008" material="joint"/>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>

      <!-- left leg -->
      <body name="LPelvis" pos="0 0.050 -0.085">
        <joint name="LHipYawPitch" class="leg201" damping="0.804" axis="0 0.7071 -0.7071" range="-1.14529 0.740718"/>
        <inertial pos="-0.00781 -0.01114 0.02661" mass="0.06981" diaginertia="3e-5 3e-5 2e-5"/>
        <body name="LHip" pos="0 0 0">
          <joint name="LHipRoll" class="leg201" damping="0.804" axis="1 0 0" range="-0.379435 0.79046"/>
          <inertial pos="-0.01549 0.00029 -0.00515" mass="0.14053" diaginertia="3e-5 5e-5 5e-5"/>
          <body name="LThigh" pos="0 0 0">
            <joint name="LHipPitch" class="leg130" damping="0.472" axis="0 1 0" range="-1.53589 0.48398"/>
            <inertial pos="0.00138 0.00221 -0.05373" mass="0.38968" diaginertia="4.0e-4 4.1e-4 1.6e-4"/>
            <geom name="l_thigh" type="capsule" fromto="0 0 -0.015 0 0 -0.085" size="0.033"/>
            <body name="LTibia" pos="0 0 -0.100">
              <joint name="LKneePitch" class="leg130" damping="0.472" axis="0 1 0" range="-0.0923279 2.11255"/>
              <inertial pos="0.00453 0.00225 -0.04936" mass="0.30142" diaginertia="3.2e-4 3.2e-4 1.1e-4"/>
              <geom name="l_tibia" type="capsule" fromto="0 0 -0.012 0 0 -0.09" size="0.03"/>
              <body name="LAnkle" pos="0 0 -0.1029">
                <joint name="LAnklePitch" class="leg130" damping="0.472" axis="0 1 0" range="-1.18944 0.922581"/>
                <inertial pos="0.00045 0.00029 0.00685" mass="0.13416" diaginertia="3e-5 3e-5 3e-5"/>
                <body name="LFoot" pos="0 0 0">
                  <joint name="LAnkleRoll" class="leg201" damping="0.804" axis="1 0 0" range="-0.397761 0.768992"/>
                  <inertial pos="0.02542 0.0033 -0.03239" mass="0.17184" diaginertia="1.5e-4 4.0e-4 4.8e-4"/>
                  <geom name="l_foot_upper" type="box" pos="0.015 0.005 -0.022" size="0.06 0.035 0.015"/>
                  <geom name="l_sole" type="box" pos="0.02 0.005 -0.04019" size="0.08 0.045 0.005" material="sole"/>
                  <!-- FSR zones: one quadrant of the sole each, a little larger than the sole -->
                  <site name="l_fsr_fl" class="fsr" pos="0.0625 0.03 -0.04519"/>
                  <site name="l_fsr_fr" class="fsr" pos="0.0625 -0.02 -0.04519"/>
                  <site name="l_fsr_rl" class="fsr" pos="-0.0225 0.03 -0.04519"/>
                  <site name="l_fsr_rr" class="fsr" pos="-0.0225 -0.02 -0.04519"/>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>

      <!-- right leg: left mirrored in y; HipYawPitch axis (0, 0.7071, +0.7071) -->
      <body name="RPelvis" pos="0 -0.050 -0.085">
        <joint name="RHipYawPitch" class="leg201" damping="0.804" axis="0 0.7071 0.7071" range="-1.14529 0.740718"/>
        <inertial pos="-0.00781 0.01114 0.02661" mass="0.06981" diaginertia="3e-5 3e-5 2e-5"/>
        <body name="RHip" pos="0 0 0">
          <joint name="RHipRoll" class="leg201" damping="0.804" axis="1 0 0" range="-0.79046 0.379435"/>
          <inertial pos="-0.01549 -0.00029 -0.00515" mass="0.14053" diaginertia="3e-5 5e-5 5e-5"/>
          <body name="RThigh" pos="0 0 0">
            <joint name="RHipPitch" class="leg130" damping="0.472" axis="0 1 0" range="-1.53589 0.48398"/>
            <inertial pos="0.00138 -0.00221 -0.05373" mass="0.38968" diaginertia="4.0e-4 4.1e-4 1.6e-4"/>
            <geom name="r_thigh" type="capsule" fromto="0 0 -0.015 0 0 -0.085" size="0.033"/>
            <body name="RTibia" pos="0 0 -0.100">
              <joint name="RKneePitch" class="leg130" damping="0.472" axis="0 1 0" range="-0.0923279 2.11255"/>
              <inertial pos="0.00453 -0.00225 -0.04936" mass="0.30142" diaginertia="3.2e-4 3.2e-4 1.1e-4"/>
              <geom name="r_tibia" type="capsule" fromto="0 0 -0.012 0 0 -0.09" size="0.03"/>
              <body name="RAnkle" pos="0 0 -0.1029">
                <joint name="RAnklePitch" class="leg130" damping="0.472" axis="0 1 0" range="-1.1863 0.932006"/>
                <inertial pos="0.00045 -0.00029 0.00685" mass="0.13416" diaginertia="3e-5 3e-5 3e-5"/>
                <body name="RFoot" pos="0 0 0">
                  <joint name="RAnkleRoll" class="leg201" damping="0.804" axis="1 0 0" range="-0.768992 0.397761"/>
                  <inertial pos="0.02542 -0.0033 -0.03239" mass="0.17184" diaginertia="1.5e-4 4.0e-4 4.8e-4"/>
                  <geom name="r_foot_upper" type="box" pos="0.015 -0.005 -0.022" size="0.06 0.035 0.015"/>
                  <geom name="r_sole" type="box" pos="0.02 -0.005 -0.04019" size="0.08 0.045 0.005" material="sole"/>
                  <site name="r_fsr_fl" class="fsr" pos="0.0625 0.02 -0.04519"/>
                  <site name="r_fsr_fr" class="fsr" pos="0.0625 -0.03 -0.04519"/>
                  <site name="r_fsr_rl" class="fsr" pos="-0.0225 0.02 -0.04519"/>
                  <site name="r_fsr_rr" class="fsr" pos="-0.0225 -0.03 -0.04519"/>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <!-- The head sphere is a coarse stand-in for the head's shell: it reaches into the torso box as
       soon as HeadPitch leaves 0, which the real head does not (its pitch limits are those of the
       shell, robot-facts.md). Robot geoms never collide with each other in the simulation anyway;
       this tells `kme check`'s self-collision test to leave the pair out. -->
  <contact>
    <exclude body1="torso" body2="Head"/>
  </contact>

  <equality>
    <!-- one physical motor drives both HipYawPitch joints: LHipYawPitch = RHipYawPitch -->
    <joint name="hip_yaw_pitch_coupling" joint1="LHipYawPitch" joint2="RHipYawPitch" polycoef="0 1 0 0 0"/>
  </equality>

  <!-- The rest pose for viewers (mujoco-simulate: "Load key"); kme::sim::MujocoSim::reset()
       computes the same state itself. qpos is in tree order (root, head, left arm, right arm,
       left leg, right leg), ctrl in actuator (NAOqi Body) order. -->
  <keyframe>
    <key name="rest"
         qpos="0 0 0.312891 1 0 0 0
               0 0
               1.4 0.2 -1.2 -0.5 0 0
               1.4 -0.2 1.2 0.5 0 0
               0 0 -0.45 0.9 -0.45 0
               0 0 -0.45 0.9 -0.45 0"
         ctrl="0 0 1.4 0.2 -1.2 -0.5 0 0 0 0 -0.45 0.9 -0.45 0 0 0 -0.45 0.9 -0.45 0 1.4 -0.2 1.2 0.5 0 0"/>
  </keyframe>

  <!-- actuators in NAOqi "Body" order; ctrlrange = joint range, forcerange = +-effort (N m) -->
  <actuator>
    <position name="HeadYaw"        joint="HeadYaw"        class="arm150" ctrlrange="-2.08567 2.08567"     forcerange="-1.547 1.547"/>
    <position name="HeadPitch"      joint="HeadPitch"      class="arm173" ctrlrange="-0.671952 0.514872"   forcerange="-1.532 1.532"/>
    <position name="LShoulderPitch" joint="LShoulderPitch" class="arm150" ctrlrange="-2.08567 2.08567"     forcerange="-1.329 1.329"/>
    <position name="LShoulderRoll"  joint="LShoulderRoll"  class="arm173" ctrlrange="-0.314159 1.32645"    forcerange="-1.7835 1.7835"/>
    <position name="LElbowYaw"      joint="LElbowYaw"      class="arm150" ctrlrange="-2.08567 2.08567"     forcerange="-1.547 1.547"/>
    <position name="LElbowRoll"     joint="LElbowRoll"     class="arm173" ctrlrange="-1.54462 -0.0349066"  forcerange="-1.532 1.532"/>
    <position name="LWristYaw"      joint="LWristYaw"      class="wrist"  ctrlrange="-1.82387 1.82387"     forcerange="-0.4075 0.4075"/>
    <position name="LHand"          joint="LHand"          class="hand"   ctrlrange="0 1"                  forcerange="-0.292 0.292"/>
    <position name="LHipYawPitch"   joint="LHipYawPitch"   class="leg201" ctrlrange="-1.14529 0.740718"    forcerange="-3.348 3.348"/>
    <position name="LHipRoll"       joint="LHipRoll"       class="leg201" ctrlrange="-0.379435 0.79046"    forcerange="-3.348 3.348"/>
    <position name="LHipPitch"      joint="LHipPitch"      class="leg130" ctrlrange="-1.53589 0.48398"     forcerange="-3.023 3.023"/>
    <position name="LKneePitch"     joint="LKneePitch"     class="leg130" ctrlrange="-0.0923279 2.11255"   forcerange="-3.023 3.023"/>
    <position name="LAnklePitch"    joint="LAnklePitch"    class="leg130" ctrlrange="-1.18944 0.922581"    forcerange="-3.023 3.023"/>
    <position name="LAnkleRoll"     joint="LAnkleRoll"     class="leg201" ctrlrange="-0.397761 0.768992"   forcerange="-3.348 3.348"/>
    <position name="RHipYawPitch"   joint="RHipYawPitch"   class="leg201" ctrlrange="-1.14529 0.740718"    forcerange="-3.348 3.348"/>
    <position name="RHipRoll"       joint="RHipRoll"       class="leg201" ctrlrange="-0.79046 0.379435"    forcerange="-3.348 3.348"/>
    <position name="RHipPitch"      joint="RHipPitch"      class="leg130" ctrlrange="-1.53589 0.48398"     forcerange="-3.023 3.023"/>
    <position name="RKneePitch"     joint="RKneePitch"     class="leg130" ctrlrange="-0.0923279 2.11255"   forcerange="-3.023 3.023"/>
    <position name="RAnklePitch"    joint="RAnklePitch"    class="leg130" ctrlrange="-1.1863 0.932006"     forcerange="-3.023 3.023"/>
    <position name="RAnkleRoll"     joint="RAnkleRoll"     class="leg201" ctrlrange="-0.768992 0.397761"   forcerange="-3.348 3.348"/>
    <position name="RShoulderPitch" joint="RShoulderPitch" class="arm150" ctrlrange="-2.08567 2.08567"     forcerange="-1.329 1.329"/>
    <position name="RShoulderRoll"  joint="RShoulderRoll"  class="arm173" ctrlrange="-1.32645 0.314159"    forcerange="-1.7835 1.7835"/>
    <position name="RElbowYaw"      joint="RElbowYaw"      class="arm150" ctrlrange="-2.08567 2.08567"     forcerange="-1.547 1.547"/>
    <position name="RElbowRoll"     joint="RElbowRoll"     class="arm173" ctrlrange="0.0349066 1.54462"    forcerange="-1.532 1.532"/>
    <position name="RWristYaw"      joint="RWristYaw"      class="wrist"  ctrlrange="-1.82387 1.82387"     forcerange="-0.4075 0.4075"/>
    <position name="RHand"          joint="RHand"          class="hand"   ctrlrange="0 1"                  forcerange="-0.292 0.292"/>
  </actuator>

  <sensor>
    <accelerometer name="imu_acc"  site="imu"/>
    <gyro          name="imu_gyro" site="imu"/>
    <framequat     name="torso_quat" objtype="body" objname="torso"/>
    <!-- foot pressure, LoLA FSR order -->
    <touch name="l_fsr_fl" site="l_fsr_fl"/>
    <touch name="l_fsr_fr" site="l_fsr_fr"/>
    <touch name="l_fsr_rl" site="l_fsr_rl"/>
    <touch name="l_fsr_rr" site="l_fsr_rr"/>
    <touch name="r_fsr_fl" site="r_fsr_fl"/>
    <touch name="r_fsr_fr" site="r_fsr_fr"/>
    <touch name="r_fsr_rl" site="r_fsr_rl"/>
    <touch name="r_fsr_rr" site="r_fsr_rr"/>
  </sensor>
</mujoco>
