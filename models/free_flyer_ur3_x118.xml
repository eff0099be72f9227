<!--
  Proofline default model: a fully actuated spacecraft base on a free joint
  carrying a UR3-class 6R arm whose upper arm and forearm are scaled by 1.18,
  with a camera frame (site "cam") at the flange. docs/design.md §3.

  Every assumption, so that a reader can rebuild the numbers by hand:

  Units: metres, kilograms, radians. Gravity is irrelevant to the kinematics.

  Base ("base"):
    - free joint "base_free" (the only free joint; it makes "base" the base body);
    - mass 10 kg, a solid ellipsoid with semi-axes (a, b, c) = (0.25, 0.20, 0.15):
      I = m/5 · diag(b²+c², a²+c², a²+b²) = diag(0.125, 0.17, 0.205) kg·m²,
      centre of mass at the base frame origin;
    - the arm shoulder (DH frame 0) sits at (0, 0, 0.15) in the base frame, axes
      aligned with the base (the top face of the ellipsoid).

  Arm: standard UR Denavit–Hartenberg table, T_i = Rz(θ_i)·Tz(d_i)·Tx(a_i)·Rx(α_i),
    d1 = 0.1519, a2 = −0.24365·1.18 = −0.287507, a3 = −0.21325·1.18 = −0.251635,
    d4 = 0.11235, d5 = 0.08535, d6 = 0.0819, every other a_i, d_i zero;
    α = (π/2, 0, 0, π/2, −π/2, 0). Only A2 and A3 are scaled; D5 stays stock.
  How the bodies encode the table (the closed-form IK recovers it from this):
    - body "link{i}" has its frame at DH frame i−1 (θ_i = 0) and its hinge
      "joint{i}" about its local z axis through its origin, with no joint offset,
      so the joint angle q_i is the DH θ_i (all zeros = arm straight along −x);
    - body "link{i+1}" sits in "link{i}" at pos (a_i, 0, d_i), quat Rx(α_i);
    - site "cam" sits in "link6" at pos (0, 0, d6), identity orientation: it is
      DH frame 6 (the flange), the camera frame of the journal.

  Link inertias (UR3 masses 2.0, 3.42, 1.26, 0.8, 0.8, 0.35 kg):
    - link i's centre of mass is the midpoint of the segment joining its joint
      origin (its body origin) to the next joint origin (the origin of link i+1,
      or the flange for link 6), i.e. (a_i/2, 0, d_i/2) in its body frame;
    - its inertia is that of a solid cylinder of radius r = 0.04 m along that
      segment, length L = max(segment length, 0.02 m):
      axial m·r²/2, transverse m·(3r² + L²)/12, about the centre of mass.
    - The segments of this arm are along x (links 2, 3) or z (links 1, 4, 5, 6),
      so the inertias below are diagonal in the body frames.

  Geoms are for viewing only (no contact, no mass: the inertials are explicit).
-->
<mujoco model="free_flyer_ur3_x118">
  <compiler angle="radian" inertiafromgeom="false"/>
  <option gravity="0 0 0"/>
  <default>
    <geom contype="0" conaffinity="0" rgba="0.7 0.7 0.75 1"/>
  </default>

  <worldbody>
    <body name="base" pos="0 0 0">
      <freejoint name="base_free"/>
      <inertial pos="0 0 0" mass="10" diaginertia="0.125 0.17 0.205"/>
      <geom type="ellipsoid" size="0.25 0.20 0.15" rgba="0.8 0.75 0.3 1"/>

      <body name="link1" pos="0 0 0.15">
        <joint name="joint1" type="hinge" axis="0 0 1"/>
        <inertial pos="0 0 0.07595" mass="2.0"
                  diaginertia="0.004645601667 0.004645601667 0.0016"/>
        <geom type="capsule" fromto="0 0 0 0 0 0.1519" size="0.04"/>

        <body name="link2" pos="0 0 0.1519" quat="0.7071067811865476 0.7071067811865476 0 0">
          <joint name="joint2" type="hinge" axis="0 0 1"/>
          <inertial pos="-0.1437535 0 0" mass="3.42"
                    diaginertia="0.002736 0.02492617839 0.02492617839"/>
          <geom type="capsule" fromto="0 0 0 -0.287507 0 0" size="0.04"/>

          <body name="link3" pos="-0.287507 0 0">
            <joint name="joint3" type="hinge" axis="0 0 1"/>
            <inertial pos="-0.1258175 0 0" mass="1.26"
                      diaginertia="0.001008 0.007152618189 0.007152618189"/>
            <geom type="capsule" fromto="0 0 0 -0.251635 0 0" size="0.035"/>

            <body name="link4" pos="-0.251635 0 0">
              <joint name="joint4" type="hinge" axis="0 0 1"/>
              <inertial pos="0 0 0.056175" mass="0.8"
                        diaginertia="0.0011615015 0.0011615015 0.00064"/>
              <geom type="capsule" fromto="0 0 0 0 0 0.11235" size="0.03"/>

              <body name="link5" pos="0 0 0.11235" quat="0.7071067811865476 0.7071067811865476 0 0">
                <joint name="joint5" type="hinge" axis="0 0 1"/>
                <inertial pos="0 0 0.042675" mass="0.8"
                          diaginertia="0.0008056415 0.0008056415 0.00064"/>
                <geom type="capsule" fromto="0 0 0 0 0 0.08535" size="0.03"/>

                <body name="link6" pos="0 0 0.08535" quat="0.7071067811865476 -0.7071067811865476 0 0">
                  <joint name="joint6" type="hinge" axis="0 0 1"/>
                  <inertial pos="0 0 0.04095" mass="0.35"
                            diaginertia="0.000335638625 0.000335638625 0.00028"/>
                  <geom type="cylinder" fromto="0 0 0 0 0 0.0819" size="0.03"/>
                  <site name="cam" pos="0 0 0.0819" size="0.01"/>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
</mujoco>
