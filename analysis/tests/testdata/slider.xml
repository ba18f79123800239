<!-- A foot on the floor carrying a 1 kg weight 0.3 m up on a slide along x: the cart-table model
     of the ZMP in its simplest form, for the analysis tests. -->
<mujoco model="slider">
  <compiler angle="radian" autolimits="false"/>
  <option timestep="0.002" gravity="0 0 -9.81"/>
  <worldbody>
    <geom name="floor" type="plane" size="2 2 0.1"/>
    <body name="foot" pos="0 0 0.02">
      <freejoint name="root"/>
      <geom name="sole" type="box" size="0.1 0.05 0.02" mass="2"/>
      <body name="cart" pos="0 0 0.3">
        <joint name="slide" type="slide" axis="1 0 0" limited="true" range="-0.1 0.1" armature="0.5" damping="3"/>
        <geom name="weight" type="sphere" size="0.02" mass="1"/>
      </body>
    </body>
  </worldbody>
  <actuator>
    <position name="slide" joint="slide" kp="400" ctrllimited="true" ctrlrange="-0.1 0.1" forcelimited="true" forcerange="-40 40"/>
  </actuator>
</mujoco>
