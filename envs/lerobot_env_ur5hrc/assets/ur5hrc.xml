<!--
  UR5 (CB3) human-robot collaboration scene, original MJCF.

  Kinematics follow the UR5 DH table exactly: each link body sits at DH frame {i-1}
  and rotates about its local z; the child offset is Tz(d_i) Tx(a_i) Rx(alpha_i).
  Masses are the datasheet link masses; inertias are rod/cylinder approximations.
  Armature stands in for the reflected rotor inertia of the harmonic drives (it also
  keeps the 100 Hz zero-order-hold impedance loop stable on the light wrist links).

  Collision classes: scene geoms (table, objects) contype=1 conaffinity=3, obstacles 0/2,
  robot geoms contype=2 conaffinity=0: robot-scene contacts exist, robot self-contacts
  do not. Geom group 3 holds the obstacles: the renderer hides it, physics does not.
-->
<mujoco model="ur5hrc">
  <compiler angle="radian" autolimits="true"/>
  <!-- Dense Jacobians and a capped solver: the scene is small, and physics time is the speed budget -->
  <option timestep="0.002" integrator="implicitfast" gravity="0 0 -9.81" jacobian="dense" iterations="20" ls_iterations="6">
    <flag sleep="enable"/>
  </option>

  <visual>
    <!-- coarse tessellation of the primitive shapes: with Mesa llvmpipe it halves the render time -->
    <quality shadowsize="0" offsamples="0" numslices="12" numstacks="6"/>
    <global offwidth="640" offheight="480"/>
    <headlight ambient="0.45 0.45 0.45" diffuse="0.5 0.5 0.5" specular="0 0 0"/>
  </visual>

  <default>
    <joint damping="1.0"/>
    <geom contype="2" conaffinity="0" friction="1.0 0.005 0.0001" solref="0.004 1"/>
    <default class="scene">
      <geom contype="1" conaffinity="3"/>
    </default>
    <default class="visual">
      <geom contype="0" conaffinity="0"/>
    </default>
    <default class="object">
      <geom contype="1" conaffinity="3" friction="1.2 0.01 0.0001" mass="0"/>
    </default>
    <default class="obstacle">
      <!-- contype 0, conaffinity 2: they touch the robot only (no table or object contacts to pay for) -->
      <geom contype="0" conaffinity="2" group="3" rgba="0.9 0.2 0.2 0.35"/>
    </default>
  </default>

  <asset>
    <material name="robot_grey" rgba="0.72 0.74 0.78 1"/>
    <material name="robot_blue" rgba="0.25 0.45 0.75 1"/>
    <material name="dark" rgba="0.15 0.15 0.17 1"/>
    <material name="table" rgba="0.62 0.52 0.40 1"/>
    <material name="floor" rgba="0.30 0.32 0.34 1"/>
    <material name="skin" rgba="0.90 0.72 0.60 1"/>
    <material name="slot" rgba="0.10 0.10 0.10 1"/>
  </asset>

  <worldbody>
    <light name="sun" directional="true" pos="0.5 0 2" dir="0 0 -1" castshadow="false" diffuse="0.6 0.6 0.6"/>
    <geom name="floor" class="visual" type="plane" pos="0 0 -0.75" size="4 4 0.1" material="floor"/>
    <!-- The table collides as the plane z=0 (box-box contacts would cost physics time); the box is its look -->
    <geom name="table" class="visual" type="box" pos="0.4 0 -0.02" size="0.6 0.85 0.02" material="table"/>
    <geom name="table_surface" class="scene" type="plane" size="0 0 1" rgba="0 0 0 0"/>

    <camera name="front" pos="1.25 0 0.8" xyaxes="0 1 0 -0.707 0 0.707" fovy="40"/>

    <!-- UR5. frictionloss: the gearboxes' Coulomb friction (N m; shoulder/elbow joints 2, wrist 0.5).
         Without it the gravity-compensated arm is nearly frictionless, the human's and the robot's forces
         cancel whenever the arm moves steadily, and the pHRI angle measures nothing but accelerations. -->
    <body name="base" pos="0 0 0">
      <geom name="base" type="cylinder" size="0.075 0.04" pos="0 0 0.04" material="dark"/>
      <body name="link1">
        <joint name="q1" axis="0 0 1" armature="1.0" frictionloss="2.0"/>
        <inertial pos="0 0 0.06" mass="3.7" diaginertia="0.0103 0.0103 0.0067"/>
        <geom type="cylinder" size="0.06 0.05" pos="0 0 0.07" material="robot_blue"/>
        <body name="link2" pos="0 0 0.089159" quat="0.70710678 0.70710678 0 0">
          <joint name="q2" axis="0 0 1" armature="1.0" frictionloss="2.0"/>
          <inertial pos="-0.2125 0 0.136" mass="8.393" diaginertia="0.015 0.134 0.134"/>
          <geom type="cylinder" size="0.06 0.07" pos="0 0 0.07" material="robot_blue"/>
          <geom type="capsule" fromto="0 0 0.136 -0.425 0 0.136" size="0.05" material="robot_grey"/>
          <body name="link3" pos="-0.425 0 0">
            <joint name="q3" axis="0 0 1" armature="0.8" frictionloss="2.0"/>
            <inertial pos="-0.196 0 0.0165" mass="2.33" diaginertia="0.004 0.031 0.031"/>
            <geom type="cylinder" size="0.05 0.07" pos="0 0 0.07" material="robot_blue"/>
            <geom type="capsule" fromto="0 0 0.02 -0.39225 0 0.02" size="0.04" material="robot_grey"/>
            <body name="link4" pos="-0.39225 0 0">
              <joint name="q4" axis="0 0 1" armature="0.3" frictionloss="0.5"/>
              <inertial pos="0 0 0.09" mass="1.219" diaginertia="0.0022 0.0022 0.0021"/>
              <geom type="cylinder" size="0.045 0.055" pos="0 0 0.06" material="robot_blue"/>
              <body name="link5" pos="0 0 0.10915" quat="0.70710678 0.70710678 0 0">
                <joint name="q5" axis="0 0 1" armature="0.3" frictionloss="0.5"/>
                <inertial pos="0 0 0.05" mass="1.219" diaginertia="0.0022 0.0022 0.0021"/>
                <geom type="cylinder" size="0.045 0.05" pos="0 0 0.045" material="robot_blue"/>
                <body name="link6" pos="0 0 0.09465" quat="0.70710678 -0.70710678 0 0">
                  <joint name="q6" axis="0 0 1" armature="0.2" frictionloss="0.5"/>
                  <inertial pos="0 0 0.06" mass="0.1879" diaginertia="0.00013 0.00013 0.00018"/>
                  <geom type="cylinder" size="0.04 0.035" pos="0 0 0.045" material="robot_grey"/>
                  <body name="flange" pos="0 0 0.0823">
                    <site name="flange" size="0.005"/>
                    <!-- Robotiq-FT300-like sensor housing (robot side): 75 mm x 37.5 mm -->
                    <geom name="ft_housing" type="cylinder" size="0.0375 0.01875" pos="0 0 0.01875" mass="0.15" material="dark"/>
                    <body name="tool" pos="0 0 0.0375">
                      <!-- F/T measurement frame: the interface between sensor and gripper -->
                      <site name="ft_site" size="0.006"/>
                      <geom name="gripper_base" type="box" size="0.03 0.055 0.035" pos="0 0 0.035" mass="0.6" material="dark"/>
                      <site name="handle" pos="0 0 0.035" size="0.008"/>
                      <site name="tcp" pos="0 0 0.115" size="0.004" rgba="1 0 0 0"/>
                      <camera name="wrist" pos="0.07 0 0.03" xyaxes="1 0 0 0 -1 0" fovy="60"/>
                      <body name="finger_right" pos="0 0.006 0.07">
                        <joint name="finger_right" type="slide" axis="0 1 0" range="0 0.04" damping="2" armature="0.01"/>
                        <geom name="finger_right" type="box" size="0.012 0.006 0.03" pos="0 0 0.03" mass="0.04" material="robot_grey"/>
                      </body>
                      <body name="finger_left" pos="0 -0.006 0.07">
                        <joint name="finger_left" type="slide" axis="0 -1 0" range="0 0.04" damping="2" armature="0.01"/>
                        <geom name="finger_left" type="box" size="0.012 0.006 0.03" pos="0 0 0.03" mass="0.04" material="robot_grey"/>
                      </body>
                    </body>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>

    <!-- Three graspable objects. Each body carries every shape; the task enables one geom per body
         (the others: no contacts, group 4, which the renderer hides). Explicit inertia: 0.1 kg. -->
    <body name="obj_0" pos="0.4 0.3 0.03">
      <freejoint/>
      <inertial pos="0 0 0" mass="0.1" diaginertia="3e-5 3e-5 3e-5"/>
      <geom name="obj_0_cube" class="object" type="box" size="0.02 0.02 0.02"/>
      <geom name="obj_0_cylinder" class="object" type="cylinder" size="0.02 0.025"/>
      <geom name="obj_0_block" class="object" type="box" size="0.017 0.017 0.035"/>
    </body>
    <body name="obj_1" pos="0.5 0.3 0.03">
      <freejoint/>
      <inertial pos="0 0 0" mass="0.1" diaginertia="3e-5 3e-5 3e-5"/>
      <geom name="obj_1_cube" class="object" type="box" size="0.02 0.02 0.02"/>
      <geom name="obj_1_cylinder" class="object" type="cylinder" size="0.02 0.025"/>
      <geom name="obj_1_block" class="object" type="box" size="0.017 0.017 0.035"/>
    </body>
    <body name="obj_2" pos="0.6 0.3 0.03">
      <freejoint/>
      <inertial pos="0 0 0" mass="0.1" diaginertia="3e-5 3e-5 3e-5"/>
      <geom name="obj_2_cube" class="object" type="box" size="0.02 0.02 0.02"/>
      <geom name="obj_2_cylinder" class="object" type="cylinder" size="0.02 0.025"/>
      <geom name="obj_2_block" class="object" type="box" size="0.017 0.017 0.035"/>
    </body>

    <!-- Slots: marked pads with a low rim (visual only; placement is judged geometrically) -->
    <body name="slot_0" mocap="true" pos="3 1 -0.749">
      <geom class="visual" type="box" size="0.04 0.04 0.002" material="slot"/>
      <geom class="visual" type="box" size="0.045 0.004 0.008" pos="0 0.045 0" rgba="0.9 0.9 0.9 1"/>
      <geom class="visual" type="box" size="0.045 0.004 0.008" pos="0 -0.045 0" rgba="0.9 0.9 0.9 1"/>
      <geom class="visual" type="box" size="0.004 0.045 0.008" pos="0.045 0 0" rgba="0.9 0.9 0.9 1"/>
      <geom class="visual" type="box" size="0.004 0.045 0.008" pos="-0.045 0 0" rgba="0.9 0.9 0.9 1"/>
    </body>
    <body name="slot_1" mocap="true" pos="3 1.2 -0.749">
      <geom class="visual" type="box" size="0.04 0.04 0.002" material="slot"/>
      <geom class="visual" type="box" size="0.045 0.004 0.008" pos="0 0.045 0" rgba="0.9 0.9 0.9 1"/>
      <geom class="visual" type="box" size="0.045 0.004 0.008" pos="0 -0.045 0" rgba="0.9 0.9 0.9 1"/>
      <geom class="visual" type="box" size="0.004 0.045 0.008" pos="0.045 0 0" rgba="0.9 0.9 0.9 1"/>
      <geom class="visual" type="box" size="0.004 0.045 0.008" pos="-0.045 0 0" rgba="0.9 0.9 0.9 1"/>
    </body>

    <!-- PHRIObstacle's goal B, visible: a magenta ball on a post down to the table (UR5Sim.place_goal_marker) -->
    <body name="goal_marker" mocap="true" pos="3 -2.5 -0.5">
      <geom class="visual" type="sphere" size="0.022" rgba="0.9 0.2 0.85 1"/>
      <geom name="goal_post" class="visual" type="cylinder" size="0.006 0.08" pos="0 0 -0.08" rgba="0.9 0.2 0.85 1"/>
    </body>

    <!-- WritingAssist's marker: graspable like the objects, 12 cm long, standing upright. Parked on the z=0
         contact plane behind the front camera in the other tasks (it rests there, so it costs no physics) -->
    <body name="marker" pos="3 0.6 0.0605">
      <freejoint/>
      <inertial pos="0 0 0" mass="0.02" diaginertia="2.5e-5 2.5e-5 1e-6"/>
      <geom name="marker" class="object" type="cylinder" size="0.009 0.06" rgba="0.95 0.95 0.95 1"/>
      <geom name="marker_cap" class="visual" type="cylinder" size="0.0098 0.014" pos="0 0 0.047" rgba="0.85 0.1 0.1 1"/>
      <geom name="marker_tip" class="visual" type="cylinder" size="0.0093 0.004" pos="0 0 -0.056" rgba="0.85 0.1 0.1 1"/>
    </body>
    <!-- Its holder (a block with the square slot the marker stands in) and the sheet the letter is written on:
         visual only (the marker stands on the table; being in the slot is judged geometrically) -->
    <body name="marker_holder" mocap="true" pos="3 -0.6 -0.749">
      <geom class="visual" type="box" size="0.026 0.004 0.015" pos="0 0.022 0.015" rgba="0.2 0.35 0.7 1"/>
      <geom class="visual" type="box" size="0.026 0.004 0.015" pos="0 -0.022 0.015" rgba="0.2 0.35 0.7 1"/>
      <geom class="visual" type="box" size="0.004 0.018 0.015" pos="0.022 0 0.015" rgba="0.2 0.35 0.7 1"/>
      <geom class="visual" type="box" size="0.004 0.018 0.015" pos="-0.022 0 0.015" rgba="0.2 0.35 0.7 1"/>
      <geom class="visual" type="box" size="0.018 0.018 0.001" pos="0 0 0.001" material="slot"/>
    </body>
    <body name="writing_sheet" mocap="true" pos="3 -1 -0.749">
      <geom class="visual" type="box" size="0.07 0.09 0.0005" pos="0 0 0.0005" rgba="0.97 0.97 0.94 1"/>
    </body>

    <!-- Obstacles the policy cannot see (group 3, hidden by the renderer). Mocap: static, placed per episode.
         Half sizes x (across the path), y (along it), z; the PHRIObstacle task reads them from here -->
    <body name="obstacle_low" mocap="true" pos="3 -1.5 -0.5">
      <geom name="obstacle_low" class="obstacle" type="box" size="0.10 0.05 0.11"/>
    </body>
    <body name="obstacle_high" mocap="true" pos="3 -2 -0.5">
      <geom name="obstacle_high" class="obstacle" type="box" size="0.05 0.05 0.25"/>
    </body>

    <!-- The scripted human's hand: visible, never collides -->
    <body name="hand" mocap="true" pos="1.0 0 0.3">
      <geom class="visual" type="box" size="0.045 0.04 0.014" material="skin"/>
      <geom class="visual" type="capsule" fromto="-0.045 -0.03 0 -0.09 -0.03 0" size="0.009" material="skin"/>
      <geom class="visual" type="capsule" fromto="-0.045 -0.01 0 -0.095 -0.01 0" size="0.009" material="skin"/>
      <geom class="visual" type="capsule" fromto="-0.045 0.01 0 -0.092 0.01 0" size="0.009" material="skin"/>
      <geom class="visual" type="capsule" fromto="-0.045 0.03 0 -0.085 0.03 0" size="0.008" material="skin"/>
      <geom class="visual" type="capsule" fromto="0.0 0.04 0 -0.03 0.07 0" size="0.009" material="skin"/>
      <geom class="visual" type="capsule" fromto="0.045 0 0 0.2 0 0" size="0.03" material="skin"/>
    </body>
  </worldbody>

  <equality>
    <!-- Grasp attachment, switched on when both closing fingers touch an object (see sim.py) -->
    <weld name="grasp" body1="tool" body2="obj_0" active="false" solref="0.004 1"/>
  </equality>

  <actuator>
    <motor name="q1" joint="q1" ctrlrange="-150 150"/>
    <motor name="q2" joint="q2" ctrlrange="-150 150"/>
    <motor name="q3" joint="q3" ctrlrange="-150 150"/>
    <motor name="q4" joint="q4" ctrlrange="-28 28"/>
    <motor name="q5" joint="q5" ctrlrange="-28 28"/>
    <motor name="q6" joint="q6" ctrlrange="-28 28"/>
    <position name="finger_right" joint="finger_right" kp="300" ctrlrange="0 0.04" forcerange="-25 25"/>
    <position name="finger_left" joint="finger_left" kp="300" ctrlrange="0 0.04" forcerange="-25 25"/>
  </actuator>

  <sensor>
    <force name="ft_force" site="ft_site"/>
    <torque name="ft_torque" site="ft_site"/>
    <!-- Robot-obstacle contact, evaluated in C every physics step -->
    <contact name="hit_obstacle_low" geom1="obstacle_low" subtree2="link1" data="found"/>
    <contact name="hit_obstacle_high" geom1="obstacle_high" subtree2="link1" data="found"/>
  </sensor>
</mujoco>
