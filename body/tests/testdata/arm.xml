<!-- A six-joint arm on a fixed base for the body layer's tests: shoulder yaw and pitch, elbow
     pitch, wrist roll, pitch and yaw; 0.3 + 0.25 m links, a 0.1 m hand. -->
<mujoco model="test_arm">
  <compiler angle="radian" autolimits="false"/>
  <default>
    <joint type="hinge" limited="true" range="-2.5 2.5"/>
    <geom type="capsule" size="0.03" rgba="0.8 0.8 0.8 1"/>
  </default>
  <worldbody>
    <geom name="floor" type="plane" size="2 2 0.1"/>
    <body name="base" pos="0 0 0.1">
      <geom type="cylinder" size="0.06 0.05"/>
      <body name="shoulder" pos="0 0 0.05">
        <joint name="shoulder_yaw" axis="0 0 1" range="-3 3"/>
        <geom type="sphere" size="0.04"/>
        <body name="upper_arm" pos="0 0 0.05">
          <joint name="shoulder_pitch" axis="0 1 0" range="-1.8 1.8"/>
          <geom fromto="0 0 0 0 0 0.3"/>
          <body name="forearm" pos="0 0 0.3">
            <joint name="elbow" axis="0 1 0" range="-2.6 0"/>
            <geom fromto="0 0 0 0 0 0.25"/>
            <body name="wrist" pos="0 0 0.25">
              <joint name="wrist_roll" axis="0 0 1"/>
              <geom type="sphere" size="0.03"/>
              <body name="wrist2" pos="0 0 0">
                <joint name="wrist_pitch" axis="0 1 0" range="-1.7 1.7"/>
                <geom type="sphere" size="0.028"/>
                <body name="hand" pos="0 0 0.05">
                  <joint name="wrist_yaw" axis="0 0 1"/>
                  <geom name="hand" type="box" size="0.03 0.04 0.05" pos="0 0 0.05"/>
                  <site name="tool" pos="0 0 0.1"/>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
</mujoco>
