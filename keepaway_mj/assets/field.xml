<!--
  The 3 vs. 2 keepaway field: a 20 m x 20 m region, 3 keepers,
  2 takers and a ball.  Written by keepaway_mj/field.py from keepaway_mj/params.py;
  do not edit by hand (python -m keepaway_mj.field rewrites assets/field.xml).

  Players have slide x, slide y, hinge z (heading) and a head with hinge z (neck,
  relative to the body); the ball has slide x and slide y.  Every mass sits on its
  body's vertical axis, so turning and sliding never push each other.  One Euler step of one
  cycle with eulerdamp disabled, and slide damping m(1 - decay)/dt, give the server's
  motion exactly.  Contacts are off: the task splits overlapping objects apart as the
  server does.  Each slide joint's ref equals its body's x or y, so qpos is the world
  position and the model opens with the players at their corners.
-->
<mujoco model="keepaway_3v2">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.1" integrator="Euler" gravity="0 0 0">
    <flag contact="disable" eulerdamp="disable"/>
  </option>

  <visual>
    <global offwidth="1280" offheight="720" elevation="-60" azimuth="90"/>
    <headlight ambient="0.4 0.4 0.4" diffuse="0.6 0.6 0.6"/>
  </visual>

  <asset>
    <texture name="grass" type="2d" builtin="checker" rgb1="0.20 0.45 0.20"
             rgb2="0.18 0.40 0.18" width="512" height="512"/>
    <material name="grass" texture="grass" texrepeat="10 10"/>
    <material name="line" rgba="1 1 1 1"/>
    <material name="keeper" rgba="0.15 0.35 0.85 1"/>
    <material name="taker" rgba="0.85 0.15 0.15 1"/>
    <material name="ball" rgba="0.95 0.95 0.95 1"/>
    <material name="nose" rgba="1 0.85 0.1 1"/>
    <material name="eyes" rgba="0.1 0.1 0.1 1"/>
  </asset>

  <default>
    <geom contype="0" conaffinity="0"/>
    <default class="line">
      <geom type="box" material="line" density="0"/>
    </default>
    <default class="player">
      <joint type="slide" damping="420"/>
      <default class="angle">
        <joint type="hinge" axis="0 0 1" damping="0"/>
      </default>
    </default>
  </default>

  <worldbody>
    <light name="sun" pos="0 0 30" dir="0 0 -1" directional="true"/>
    <camera name="overhead" pos="0 0 32" xyaxes="1 0 0 0 1 0"/>
    <camera name="stand" pos="0 -24 18" xyaxes="1 0 0 0 0.6 0.8"/>
    <geom name="floor" type="plane" size="15 15 0.1" material="grass"/>
    <geom name="line_north" class="line" pos="0 10 0.002" size="10.05 0.05 0.002"/>
    <geom name="line_south" class="line" pos="0 -10 0.002" size="10.05 0.05 0.002"/>
    <geom name="line_east" class="line" pos="10 0 0.002" size="0.05 10.05 0.002"/>
    <geom name="line_west" class="line" pos="-10 0 0.002" size="0.05 10.05 0.002"/>

    <body name="ball" pos="0 0 0.085">
      <joint name="ball_x" type="slide" axis="1 0 0" damping="0.27"/>
      <joint name="ball_y" type="slide" axis="0 1 0" damping="0.27"/>
      <geom name="ball" type="sphere" size="0.085" mass="0.45" material="ball"/>
    </body>

    <body name="keeper_0" pos="-8.5 -8.5 0" childclass="player">
      <joint name="keeper_0_x" axis="1 0 0" ref="-8.5"/>
      <joint name="keeper_0_y" axis="0 1 0" ref="-8.5"/>
      <joint name="keeper_0_heading" class="angle"/>
      <inertial pos="0 0 0" mass="69.5" diaginertia="1 1 1"/>
      <geom name="keeper_0_body" type="cylinder" size="0.3 0.6" pos="0 0 0.6" material="keeper"/>
      <geom name="keeper_0_nose" type="box" size="0.12 0.05 0.05" pos="0.3 0 1" material="nose"/>
      <body name="keeper_0_head" pos="0 0 1.3">
        <joint name="keeper_0_neck" class="angle"/>
        <inertial pos="0 0 0" mass="0.5" diaginertia="0.01 0.01 0.01"/>
        <geom name="keeper_0_eyes" type="box" size="0.1 0.18 0.04" pos="0.12 0 0" material="eyes"/>
      </body>
    </body>
    <body name="keeper_1" pos="8.5 -8.5 0" childclass="player">
      <joint name="keeper_1_x" axis="1 0 0" ref="8.5"/>
      <joint name="keeper_1_y" axis="0 1 0" ref="-8.5"/>
      <joint name="keeper_1_heading" class="angle"/>
      <inertial pos="0 0 0" mass="69.5" diaginertia="1 1 1"/>
      <geom name="keeper_1_body" type="cylinder" size="0.3 0.6" pos="0 0 0.6" material="keeper"/>
      <geom name="keeper_1_nose" type="box" size="0.12 0.05 0.05" pos="0.3 0 1" material="nose"/>
      <body name="keeper_1_head" pos="0 0 1.3">
        <joint name="keeper_1_neck" class="angle"/>
        <inertial pos="0 0 0" mass="0.5" diaginertia="0.01 0.01 0.01"/>
        <geom name="keeper_1_eyes" type="box" size="0.1 0.18 0.04" pos="0.12 0 0" material="eyes"/>
      </body>
    </body>
    <body name="keeper_2" pos="8.5 8.5 0" childclass="player">
      <joint name="keeper_2_x" axis="1 0 0" ref="8.5"/>
      <joint name="keeper_2_y" axis="0 1 0" ref="8.5"/>
      <joint name="keeper_2_heading" class="angle"/>
      <inertial pos="0 0 0" mass="69.5" diaginertia="1 1 1"/>
      <geom name="keeper_2_body" type="cylinder" size="0.3 0.6" pos="0 0 0.6" material="keeper"/>
      <geom name="keeper_2_nose" type="box" size="0.12 0.05 0.05" pos="0.3 0 1" material="nose"/>
      <body name="keeper_2_head" pos="0 0 1.3">
        <joint name="keeper_2_neck" class="angle"/>
        <inertial pos="0 0 0" mass="0.5" diaginertia="0.01 0.01 0.01"/>
        <geom name="keeper_2_eyes" type="box" size="0.1 0.18 0.04" pos="0.12 0 0" material="eyes"/>
      </body>
    </body>
    <body name="taker_0" pos="-8.5 8.5 0" childclass="player">
      <joint name="taker_0_x" axis="1 0 0" ref="-8.5"/>
      <joint name="taker_0_y" axis="0 1 0" ref="8.5"/>
      <joint name="taker_0_heading" class="angle"/>
      <inertial pos="0 0 0" mass="69.5" diaginertia="1 1 1"/>
      <geom name="taker_0_body" type="cylinder" size="0.3 0.6" pos="0 0 0.6" material="taker"/>
      <geom name="taker_0_nose" type="box" size="0.12 0.05 0.05" pos="0.3 0 1" material="nose"/>
      <body name="taker_0_head" pos="0 0 1.3">
        <joint name="taker_0_neck" class="angle"/>
        <inertial pos="0 0 0" mass="0.5" diaginertia="0.01 0.01 0.01"/>
        <geom name="taker_0_eyes" type="box" size="0.1 0.18 0.04" pos="0.12 0 0" material="eyes"/>
      </body>
    </body>
    <body name="taker_1" pos="-7.7 8.5 0" childclass="player">
      <joint name="taker_1_x" axis="1 0 0" ref="-7.7"/>
      <joint name="taker_1_y" axis="0 1 0" ref="8.5"/>
      <joint name="taker_1_heading" class="angle"/>
      <inertial pos="0 0 0" mass="69.5" diaginertia="1 1 1"/>
      <geom name="taker_1_body" type="cylinder" size="0.3 0.6" pos="0 0 0.6" material="taker"/>
      <geom name="taker_1_nose" type="box" size="0.12 0.05 0.05" pos="0.3 0 1" material="nose"/>
      <body name="taker_1_head" pos="0 0 1.3">
        <joint name="taker_1_neck" class="angle"/>
        <inertial pos="0 0 0" mass="0.5" diaginertia="0.01 0.01 0.01"/>
        <geom name="taker_1_eyes" type="box" size="0.1 0.18 0.04" pos="0.12 0 0" material="eyes"/>
      </body>
    </body>
  </worldbody>
</mujoco>
