<!-- A two-link arm on a fixed block that can fold its second link back into the block, beside a
     post that touches the first link in the rest pose: self-collision for the analysis tests. -->
<mujoco model="folding_arm">
  <compiler angle="radian" autolimits="false"/>
  <default>
    <joint type="hinge" axis="0 0 1" limited="true" range="-3 3"/>
    <geom type="capsule" size="0.02"/>
  </default>
  <worldbody>
    <geom name="floor" type="plane" size="2 2 0.1" pos="0 0 -0.5"/>
    <body name="block" pos="0 0 0">
      <geom name="block" type="box" size="0.05 0.05 0.05"/>
    </body>
    <body name="post" pos="0.15 -0.03 0">
      <geom name="post" type="box" size="0.01 0.01 0.01"/>
    </body>
    <body name="link1" pos="0.08 0 0">
      <joint name="j1" range="-0.5 0.5"/>
      <geom name="link1" fromto="0 0 0 0.2 0 0"/>
      <body name="link2" pos="0.2 0 0">
        <joint name="j2"/>
        <geom name="link2" fromto="0 0 0 0.25 0 0"/>
      </body>
    </body>
  </worldbody>
</mujoco>
