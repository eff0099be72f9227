<!--
  A second robot for the study, written to be unlike the default model: a 6R arm
  that is NOT in Denavit-Hartenberg form (joint axes along y and x as well as z,
  link offsets with components in every direction: a shoulder offset, an elbow
  offset, a wrist offset), on a free-floating box base, with its end-effector frame
  named "tool" instead of "cam". Masses and inertias are explicit (inertial
  elements); the geoms are for looks only. Every hinge sits at its body origin
  (joint pos = 0), so a link's segment is the position of the next body on the
  chain (agents/README.md, scaled_links).

  Claims that study it name it with
    "model": "offset_arm_6r.xml", "frame": "tool",
    "scaled_links": ["upper_arm", "forearm"]
  upper_arm carries joint 2 and its child forearm sits 0.42 m away; forearm carries
  joint 3 and its child wrist1 sits 0.36 m away: those are the two lengths alpha
  multiplies.
-->
<mujoco model="offset_arm_6r">
  <compiler angle="radian" inertiafromgeom="false"/>
  <option gravity="0 0 0"/>
  <worldbody>
    <body name="base" pos="0 0 0">
      <freejoint name="base_free"/>
      <inertial pos="0.01 -0.02 0.0" mass="24" diaginertia="0.60 0.52 0.40"/>
      <geom type="box" size="0.30 0.25 0.20" contype="0" conaffinity="0"/>
      <body name="turret" pos="0.10 0.05 0.20">
        <joint name="j1" type="hinge" axis="0 0 1"/>
        <inertial pos="0 0.01 0.05" mass="2.8" diaginertia="0.012 0.011 0.008"/>
        <geom type="cylinder" size="0.05 0.06" contype="0" conaffinity="0"/>
        <body name="upper_arm" pos="0 0.11 0.09">
          <joint name="j2" type="hinge" axis="0 1 0"/>
          <inertial pos="0.01 -0.02 0.21" mass="3.9" quat="0.9962 0.0872 0 0"
                    diaginertia="0.062 0.060 0.006"/>
          <geom type="capsule" fromto="0 0 0 0.02 -0.04 0.42" size="0.045" contype="0"
                conaffinity="0"/>
          <body name="forearm" pos="0.02 -0.04 0.42">
            <joint name="j3" type="hinge" axis="0 1 0"/>
            <inertial pos="0.18 0.015 0.01" mass="2.1" diaginertia="0.004 0.026 0.025"/>
            <geom type="capsule" fromto="0 0 0 0.36 0.03 0.02" size="0.04" contype="0"
                  conaffinity="0"/>
            <body name="wrist1" pos="0.36 0.03 0.02">
              <joint name="j4" type="hinge" axis="1 0 0"/>
              <inertial pos="0.03 0 0" mass="0.9" diaginertia="0.0011 0.0012 0.0010"/>
              <body name="wrist2" pos="0.07 -0.02 0.0">
                <joint name="j5" type="hinge" axis="0 1 0"/>
                <inertial pos="0.03 0 0.01" mass="0.8" diaginertia="0.0010 0.0011 0.0009"/>
                <body name="hand" pos="0.06 0.0 0.03">
                  <joint name="j6" type="hinge" axis="1 0 0"/>
                  <inertial pos="0.04 0 0" mass="0.5" diaginertia="0.0006 0.0007 0.0006"/>
                  <site name="tool" pos="0.09 0.01 0.02" size="0.01"/>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
</mujoco>
