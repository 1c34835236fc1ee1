# Hay-bale cul-de-sac (H §III.E): "a haybail cul-de-sac in otherwise open
# terrain. The robot is placed 25m away, near two haybails in view of the
# cameras ... The goal was placed 20m beyond the cul-de-sac such that the
# direct path of the robot led into the cul-de-sac."
# The U opens towards the robot (mouth at x = 25), back wall at x = 31.
# Schema: see open_field.yaml.
name: culdesac
seed: 303
description: U of lying round bales 25 m ahead, open towards the robot; goal 20 m beyond it.
bounds: {min: [-20, -40], max: [80, 40]}
haze_visibility_m: 300
terrain:
  base: grass
  variant: 0
  roughness_m: 0.08
regions:
  - {terrain: grass, variant: 1, shape: circle, center: [14, -9], radius_m: 7}
  - {terrain: grass, variant: 1, shape: circle, center: [40, 12], radius_m: 9}
  - {terrain: soil, shape: circle, center: [28, 0], radius_m: 3.0}
objects:
  # The two bales near the start, in view of the cameras.
  - {type: hay_bale, position: [4.5, 2.6], standing: true, radius_m: 0.75, length_m: 1.2}
  - {type: hay_bale, position: [5.0, -2.8], yaw_deg: 80, radius_m: 0.6, length_m: 1.2}
  # Back wall (x = 31), bales lying with their axes along y.
  - {type: hay_bale, position: [31, -4.2], yaw_deg: 90}
  - {type: hay_bale, position: [31, -3.0], yaw_deg: 90}
  - {type: hay_bale, position: [31, -1.8], yaw_deg: 90}
  - {type: hay_bale, position: [31, -0.6], yaw_deg: 90}
  - {type: hay_bale, position: [31, 0.6], yaw_deg: 90}
  - {type: hay_bale, position: [31, 1.8], yaw_deg: 90}
  - {type: hay_bale, position: [31, 3.0], yaw_deg: 90}
  - {type: hay_bale, position: [31, 4.2], yaw_deg: 90}
  # Side walls (y = +-4.8), bales lying along x, from the mouth at x = 25.
  - {type: hay_bale, position: [25.6, 4.8]}
  - {type: hay_bale, position: [26.8, 4.8]}
  - {type: hay_bale, position: [28.0, 4.8]}
  - {type: hay_bale, position: [29.2, 4.8]}
  - {type: hay_bale, position: [30.4, 4.8]}
  - {type: hay_bale, position: [25.6, -4.8]}
  - {type: hay_bale, position: [26.8, -4.8]}
  - {type: hay_bale, position: [28.0, -4.8]}
  - {type: hay_bale, position: [29.2, -4.8]}
  - {type: hay_bale, position: [30.4, -4.8]}
scatter:
  - object: {type: rock, size_m: [0.4, 0.35, 0.3]}
    count: 12
    area: {shape: rect, center: [30, 0], size_m: [60, 60]}
    min_spacing_m: 4
    scale: [0.5, 1.2]
  - object: {type: tree, height_m: 9, canopy_radius_m: 3.0, trunk_radius_m: 0.25}
    count: 25
    area: {shape: rect, center: [72, 0], size_m: [12, 78]}
    min_spacing_m: 4
# Evaluation (farsight sim-test): the inside of the U, which the robot should never enter.
trap: {shape: rect, center: [28, 0], size_m: [6, 9.6]}
start: {position: [0, 0], yaw_deg: 0}
goal: {position: [51, 0]}
lighting:
  - {time_s: 0, sun_elevation_deg: 50, sun_azimuth_deg: 200, exposure: 1.0}
  - {time_s: 600, sun_elevation_deg: 38, sun_azimuth_deg: 225, exposure: 1.08}
