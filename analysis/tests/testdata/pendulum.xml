<!-- A 0.5 kg point-like weight 0.2 m out on a horizontal hinge (about y) of a fixed base, with 0.01
     kg m^2 of rotor inertia: torque = (m l^2 + I + armature) qddot + m g l cos(q). -->
<mujoco model="pendulum">
  <compiler angle="radian" autolimits="false"/>
  <option gravity="0 0 -9.81"/>
  <worldbody>
    <body name="base" pos="0 0 1">
      <geom name="base" type="box" size="0.03 0.03 0.03" contype="0" conaffinity="0"/>
      <body name="arm" pos="0 0 0">
        <joint name="swing" type="hinge" axis="0 -1 0" limited="true" range="-3 3" armature="0.01"/>
        <inertial pos="0.2 0 0" mass="0.5" diaginertia="1e-6 1e-6 1e-6"/>
        <geom name="rod" type="capsule" fromto="0.01 0 0 0.2 0 0" size="0.005" mass="0" contype="0" conaffinity="0"/>
      </body>
    </body>
  </worldbody>
</mujoco>
