<!--
  Test model written in yet another style: a UR5-like arm with the body tree
  authored as a Denavit–Hartenberg chain in radians, inertias given as
  diaginertia on the body frames, a base at the origin but whose arm mount is
  rotated, a second tree in the world (a fixed target marker), and the camera
  frame site named "tool_camera" (so it loads only with --frame tool_camera).
  The arm's DH table: d = (0.089159, 0, 0, 0.10915, 0.09465, 0.0823),
  a = (0, -0.425, -0.39225, 0, 0, 0), alpha = (pi/2, 0, 0, pi/2, -pi/2, 0).
-->
<mujoco model="dh_site_named">
  <compiler angle="radian"/>
  <option timestep="0.001"/>
  <worldbody>
    <body name="target_marker" pos="2 0 0">
      <geom type="sphere" size="0.05" mass="1"/>
    </body>
    <body name="bus">
      <freejoint name="bus_free"/>
      <geom type="box" size="0.5 0.4 0.3" mass="120"/>
      <body name="l1" pos="0 0 0.3" euler="0 0 1.5707963267948966">
        <joint name="j1" axis="0 0 1"/>
        <inertial pos="0 0 0.04" mass="3.7" diaginertia="0.0102675 0.0102675 0.00666"/>
        <body name="l2" pos="0 0 0.089159" euler="1.5707963267948966 0 0">
          <joint name="j2" axis="0 0 1"/>
          <inertial pos="-0.2125 0 0.136" mass="8.393" diaginertia="0.0151074 0.133886 0.133886"/>
          <body name="l3" pos="-0.425 0 0">
            <joint name="j3" axis="0 0 1"/>
            <inertial pos="-0.196125 0 0.0165" mass="2.275" diaginertia="0.004095 0.0311796 0.0311796"/>
            <body name="l4" pos="-0.39225 0 0">
              <joint name="j4" axis="0 0 1"/>
              <inertial pos="0 0 0.05" mass="1.219" diaginertia="0.0025599 0.0025599 0.0021942"/>
              <body name="l5" pos="0 0 0.10915" euler="1.5707963267948966 0 0">
                <joint name="j5" axis="0 0 1"/>
                <inertial pos="0 0 0.045" mass="1.219" diaginertia="0.0025599 0.0025599 0.0021942"/>
                <body name="l6" pos="0 0 0.09465" euler="-1.5707963267948966 0 0">
                  <joint name="j6" axis="0 0 1"/>
                  <inertial pos="0 0 0.03" mass="0.1879" diaginertia="0.0000848 0.0000848 0.0001321"/>
                  <site name="tool_camera" pos="0 0 0.0823"/>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
</mujoco>
