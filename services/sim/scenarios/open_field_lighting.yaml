# open_field with a mid-run lighting change, for the appearance learners'
# adaptation test (issue #7: "a simulator run whose lighting changes mid-run
# recovers its 12-40 m error to within 2 points of before within 5 s"). The
# world (seed, terrain, objects) is open_field's, so `--sim open_field` over
# the same drive is the control run. Within 0.5 s from t = 15 s the sun drops
# from 42 to 12 deg elevation and swings 50 deg (warmer, longer shadows) and
# the exposure falls from 1.0 to 0.6: a cloud bank and a camera that does not
# re-expose. Schema: see open_field.yaml.
name: open_field_lighting
seed: 101
description: open_field (same world, same seed) whose light changes abruptly at 15 s - sun from 42 to 12 deg, exposure 1.0 to 0.6.
bounds: {min: [-30, -45], max: [110, 45]}
haze_visibility_m: 260
terrain:
  base: grass
  variant: 0
  roughness_m: 0.12
  features:
    - {type: hill, center: [45, 25], radius_m: 30, height_m: 3.0}
    - {type: hill, center: [70, -30], radius_m: 24, height_m: 2.0}
    - {type: rough, center: [28, -8], radius_m: 4, amplitude_m: 0.12}
    - {type: ditch, from: [55, -20], to: [62, 20], width_m: 1.6, depth_m: 0.5}
regions:
  - {terrain: grass, variant: 1, shape: circle, center: [20, 12], radius_m: 9}
  - {terrain: grass, variant: 1, shape: rect, center: [50, -12], size_m: [16, 10], yaw_deg: 25}
  - {terrain: soil, shape: circle, center: [12, -6], radius_m: 3.5}
  - {terrain: soil, shape: circle, center: [33, 4], radius_m: 2.5}
  - {terrain: sand, shape: circle, center: [40, -25], radius_m: 5}
  - {terrain: mud, shape: circle, center: [24, -14], radius_m: 2.5}
  - {terrain: gravel, shape: path, width_m: 3.0, points: [[-30, 20], [10, 16], [40, 8], [80, 10], [110, 18]]}
objects:
  - {type: rock, position: [9, 2], size_m: [0.7, 0.6, 0.5]}
  - {type: rock, position: [15, -3], size_m: [1.2, 0.9, 0.8]}
  - {type: bush, position: [18, 4], radius_m: 0.8, height_m: 1.1}
  - {type: bush, position: [13, -7], radius_m: 0.7, height_m: 0.9, variant: 1}
  - {type: hay_bale, position: [26, 3], yaw_deg: 70}
  - {type: tree, position: [30, -5], height_m: 8, canopy_radius_m: 2.6}
  - {type: fence, position: [60, -40], end: [60, -22], height_m: 1.2}
scatter:
  - object: {type: tree, height_m: 9, trunk_radius_m: 0.22, canopy_radius_m: 2.8}
    count: 60
    area: {shape: rect, center: [95, 0], size_m: [20, 85]}
    min_spacing_m: 3.5
    path_clearance_m: 2.0
  - object: {type: rock, size_m: [0.5, 0.4, 0.35]}
    count: 40
    area: {shape: rect, center: [40, 0], size_m: [80, 80]}
    min_spacing_m: 2.0
    scale: [0.5, 1.6]
    path_clearance_m: 1.0
  - object: {type: bush, radius_m: 0.7, height_m: 1.0}
    count: 25
    area: {shape: rect, center: [45, 0], size_m: [80, 80]}
    min_spacing_m: 3.0
    path_clearance_m: 1.0
start: {position: [0, 0], yaw_deg: 0}
goal: {position: [85, 0]}
lighting:
  - {time_s: 0, sun_elevation_deg: 42, sun_azimuth_deg: 150, exposure: 1.0}
  - {time_s: 15, sun_elevation_deg: 42, sun_azimuth_deg: 150, exposure: 1.0}
  - {time_s: 15.5, sun_elevation_deg: 12, sun_azimuth_deg: 200, exposure: 0.6}
