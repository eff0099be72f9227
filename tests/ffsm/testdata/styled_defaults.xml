<!--
  Test model in a deliberately different MJCF style from the default one:
  default classes with a joint-axis default (y), a childclass, unnormalized
  quaternions and axis-angle / euler orientations, explicit rotated inertials
  (quat, fullinertia), inertia from geoms on some links, hinge anchors (pos) off the
  body origin and non-zero reference angles (ref), welded bodies without joints
  (a camera bracket on the chain, a solar panel on the base), a base off the
  origin, a static floor in the world, actuators, sensors and a keyframe.
  The frame is the site "cam".
-->
<mujoco model="styled_defaults">
  <compiler angle="degree" eulerseq="xyz" inertiafromgeom="auto"/>
  <default>
    <default class="arm">
      <joint type="hinge" axis="0 1 0" damping="0.1"/>
      <geom type="capsule" size="0.03" density="2700" contype="0" conaffinity="0"/>
      <default class="wrist">
        <joint axis="0 0 1"/>
      </default>
    </default>
  </default>
  <worldbody>
    <geom name="floor" type="plane" size="5 5 0.1" pos="0 0 -3"/>
    <body name="spacecraft" pos="1.5 -2.0 0.75" quat="2 0.3 -0.4 0.1">
      <freejoint/>
      <inertial pos="0.02 -0.01 0.03" quat="1 1 0 0" mass="42" diaginertia="1.9 2.4 3.1"/>
      <body name="solar_panel" pos="0 0.6 0" euler="0 0 30">
        <inertial pos="0 0.4 0" mass="3" fullinertia="0.2 0.02 0.21 0.001 -0.002 0.003"/>
      </body>
      <body name="shoulder" pos="0.1 0.05 0.3" quat="3 0 0 1" childclass="arm">
        <joint name="shoulder_pan" axis="0 0 1" pos="0 0 0.02" ref="10"/>
        <geom fromto="0 0 0 0 0 0.12"/>
        <body name="upper_arm" pos="0 0.12 0.12" axisangle="0 1 0 90">
          <joint name="shoulder_lift"/>
          <inertial pos="0 0 0.15" quat="0.9 0.1 0.2 -0.3" mass="3.1" diaginertia="0.03 0.028 0.004"/>
          <geom fromto="0 0 0 0 0 0.3"/>
          <body name="forearm" pos="0 -0.1 0.3">
            <joint name="elbow" ref="-20" pos="0 0.01 0"/>
            <geom fromto="0 0 0 0 0 0.27" size="0.025"/>
            <body name="wrist_1" pos="0 0 0.27" quat="0.5 0.5 0.5 0.5">
              <joint name="wrist_1"/>
              <inertial pos="0 0.05 0" mass="0.7" fullinertia="0.001 0.0012 0.0009 0.0001 0 -0.0002"/>
              <body name="wrist_2" pos="0 0.1 0">
                <joint name="wrist_2" class="wrist"/>
                <geom type="cylinder" fromto="0 0 0 0 0 0.09" size="0.03"/>
                <body name="wrist_3" pos="0 0 0.09" euler="-90 0 0">
                  <joint name="wrist_3" axis="0.1 1 0.05"/>
                  <geom type="box" size="0.03 0.02 0.02"/>
                  <body name="bracket" pos="0 0.08 0" quat="1 0 0.2 0">
                    <inertial pos="0.01 0 0.02" mass="0.25" diaginertia="0.0001 0.0002 0.00015"/>
                    <site name="cam" pos="0 0.02 0.01" quat="0.7 0 0.7 0.1"/>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor joint="shoulder_pan" gear="50"/>
    <position joint="elbow" kp="10"/>
    <velocity joint="wrist_3" kv="1"/>
  </actuator>
  <sensor>
    <framepos objtype="site" objname="cam"/>
  </sensor>
  <keyframe>
    <key name="home" qpos="1.5 -2 0.75 1 0 0 0 0.1 0.2 0.3 0.4 0.5 0.6"/>
  </keyframe>
</mujoco>
