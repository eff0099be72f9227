<!-- Universal Robots UR5e (6 hinges) on a free-flying base. Kinematics and inertials from
     MuJoCo Menagerie universal_robots_ur5e/ur5e.xml (commit 1b428b08bb26ca6024e7b21e8ff21a59f847eb87,
     BSD-3-Clause, see README.md); meshes, geoms, materials, actuators and keyframes
     removed, joint armature and damping dropped (they do not enter kinematics or the
     rigid-body inertia); the arm's base body mounted on the free body "spacecraft"; site
     "cam" added at the tool flange, 0.1 m along wrist_3_link's y axis (the published
     model has no site). -->
<mujoco model="ur5e_free_flyer">
  <compiler angle="radian" autolimits="true"/>
  <default>
    <joint axis="0 1 0" range="-6.28319 6.28319"/>
  </default>
  <worldbody>
    <body name="spacecraft">
      <freejoint name="base_free"/>
      <inertial mass="150" pos="0 0 -0.35" diaginertia="18 18 12"/>
      <body name="base" quat="1 0 0 1">
        <inertial mass="4.0" pos="0 0 0" diaginertia="0.00443333156 0.00443333156 0.0072"/>
        <body name="shoulder_link" pos="0 0 0.163">
          <inertial mass="3.7" pos="0 0 0" diaginertia="0.0102675 0.0102675 0.00666"/>
          <joint name="shoulder_pan_joint" axis="0 0 1"/>
          <body name="upper_arm_link" pos="0 0.138 0" quat="1 0 1 0">
            <inertial mass="8.393" pos="0 0 0.2125" diaginertia="0.133886 0.133886 0.0151074"/>
            <joint name="shoulder_lift_joint"/>
            <body name="forearm_link" pos="0 -0.131 0.425">
              <inertial mass="2.275" pos="0 0 0.196" diaginertia="0.0311796 0.0311796 0.004095"/>
              <joint name="elbow_joint" range="-3.1415 3.1415"/>
              <body name="wrist_1_link" pos="0 0 0.392" quat="1 0 1 0">
                <inertial mass="1.219" pos="0 0.127 0" diaginertia="0.0025599 0.0025599 0.0021942"/>
                <joint name="wrist_1_joint"/>
                <body name="wrist_2_link" pos="0 0.127 0">
                  <inertial mass="1.219" pos="0 0 0.1" diaginertia="0.0025599 0.0025599 0.0021942"/>
                  <joint name="wrist_2_joint" axis="0 0 1"/>
                  <body name="wrist_3_link" pos="0 0 0.1">
                    <inertial mass="0.1889" pos="0 0.0771683 0" quat="1 0 0 1"
                        diaginertia="0.000132134 9.90863e-05 9.90863e-05"/>
                    <joint name="wrist_3_joint"/>
                    <site name="cam" pos="0 0.1 0" quat="-1 1 0 0"/>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
</mujoco>
