<!--
  The 3 vs. 2 keepaway field: a 20 m x 20 m region, three keepers, two takers and a ball.

  Loads on its own (python -m mujoco.viewer assets/field.xml).  keepaway_mj/field.py
  rebuilds it for K keepers vs T takers on any region size, rewriting every physics
  number from keepaway_mj/params.py; tests/test_field.py checks this file matches.

  Motion is in the plane: players have slide x, slide y and hinge z (heading), the ball
  slide x and slide y.  Joint damping under implicit integration multiplies speed by the
  server's decay once per 100 ms cycle of 10 substeps.  Nothing touches the floor, so
  there is no gravity, friction or rolling: contacts (frictionless, condim 1) only push
  overlapping players and the ball apart, as the server does.

  Each slide joint's ref equals its body's x or y, so qpos is the world position and the
  model opens with the players at their corners.
-->
<mujoco model="keepaway">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.01" integrator="implicitfast" gravity="0 0 0"/>
  <size memory="1M"/>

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
    <material name="hull" rgba="1 1 1 0.15"/>
  </asset>

  <default>
    <default class="visual">
      <geom contype="0" conaffinity="0" density="0" group="1"/>
    </default>
    <default class="line">
      <geom type="box" material="line" contype="0" conaffinity="0" density="0" group="1"/>
    </default>
    <default class="player">
      <joint type="slide" damping="671.7075846965206" armature="0"/>
      <!-- A vertical capsule whose axis starts at the ball's height, so the player
           and the ball touch at 0.3 + 0.085 m centre to centre in the plane. -->
      <geom type="capsule" fromto="0 0 0.085 0 0 1.5" size="0.3" condim="1" mass="70"
            contype="1" conaffinity="1" material="hull" group="3"/>
    </default>
  </default>

  <worldbody>
    <light name="sun" pos="0 0 30" dir="0 0 -1" directional="true"/>
    <camera name="overhead" pos="0 0 32" xyaxes="1 0 0 0 1 0"/>
    <camera name="stand" pos="0 -24 18" xyaxes="1 0 0 0 0.6 0.8"/>
    <geom name="floor" type="plane" size="15 15 0.1" material="grass" class="visual"/>
    <geom name="line_north" class="line" pos="0 10 0.002" size="10.05 0.05 0.002"/>
    <geom name="line_south" class="line" pos="0 -10 0.002" size="10.05 0.05 0.002"/>
    <geom name="line_east" class="line" pos="10 0 0.002" size="0.05 10.05 0.002"/>
    <geom name="line_west" class="line" pos="-10 0 0.002" size="0.05 10.05 0.002"/>

    <body name="ball" pos="0 0 0.085">
      <joint name="ball_x" type="slide" axis="1 0 0" damping="0.27930252344515405"/>
      <joint name="ball_y" type="slide" axis="0 1 0" damping="0.27930252344515405"/>
      <geom name="ball" type="sphere" size="0.085" mass="0.45" condim="1" material="ball"/>
    </body>

    <body name="keeper_0" pos="-8.5 -8.5 0" childclass="player">
      <joint name="keeper_0_x" axis="1 0 0" ref="-8.5"/>
      <joint name="keeper_0_y" axis="0 1 0" ref="-8.5"/>
      <joint name="keeper_0_heading" type="hinge" axis="0 0 1" damping="0"/>
      <geom name="keeper_0_collision"/>
      <geom name="keeper_0_body" class="visual" type="cylinder" size="0.3 0.6" pos="0 0 0.6" material="keeper"/>
      <geom name="keeper_0_nose" class="visual" type="box" size="0.12 0.05 0.05" pos="0.3 0 1.1" material="nose"/>
    </body>
    <body name="keeper_1" pos="8.5 -8.5 0" childclass="player">
      <joint name="keeper_1_x" axis="1 0 0" ref="8.5"/>
      <joint name="keeper_1_y" axis="0 1 0" ref="-8.5"/>
      <joint name="keeper_1_heading" type="hinge" axis="0 0 1" damping="0"/>
      <geom name="keeper_1_collision"/>
      <geom name="keeper_1_body" class="visual" type="cylinder" size="0.3 0.6" pos="0 0 0.6" material="keeper"/>
      <geom name="keeper_1_nose" class="visual" type="box" size="0.12 0.05 0.05" pos="0.3 0 1.1" material="nose"/>
    </body>
    <body name="keeper_2" pos="8.5 8.5 0" childclass="player">
      <joint name="keeper_2_x" axis="1 0 0" ref="8.5"/>
      <joint name="keeper_2_y" axis="0 1 0" ref="8.5"/>
      <joint name="keeper_2_heading" type="hinge" axis="0 0 1" damping="0"/>
      <geom name="keeper_2_collision"/>
      <geom name="keeper_2_body" class="visual" type="cylinder" size="0.3 0.6" pos="0 0 0.6" material="keeper"/>
      <geom name="keeper_2_nose" class="visual" type="box" size="0.12 0.05 0.05" pos="0.3 0 1.1" material="nose"/>
    </body>

    <body name="taker_0" pos="-8.5 8.5 0" childclass="player">
      <joint name="taker_0_x" axis="1 0 0" ref="-8.5"/>
      <joint name="taker_0_y" axis="0 1 0" ref="8.5"/>
      <joint name="taker_0_heading" type="hinge" axis="0 0 1" damping="0"/>
      <geom name="taker_0_collision"/>
      <geom name="taker_0_body" class="visual" type="cylinder" size="0.3 0.6" pos="0 0 0.6" material="taker"/>
      <geom name="taker_0_nose" class="visual" type="box" size="0.12 0.05 0.05" pos="0.3 0 1.1" material="nose"/>
    </body>
    <body name="taker_1" pos="-7.7 8.5 0" childclass="player">
      <joint name="taker_1_x" axis="1 0 0" ref="-7.7"/>
      <joint name="taker_1_y" axis="0 1 0" ref="8.5"/>
      <joint name="taker_1_heading" type="hinge" axis="0 0 1" damping="0"/>
      <geom name="taker_1_collision"/>
      <geom name="taker_1_body" class="visual" type="cylinder" size="0.3 0.6" pos="0 0 0.6" material="taker"/>
      <geom name="taker_1_nose" class="visual" type="box" size="0.12 0.05 0.05" pos="0.3 0 1.1" material="nose"/>
    </body>
  </worldbody>
</mujoco>
