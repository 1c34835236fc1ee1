# Forest path (N Fig. 10): a soil path winds through woods; the direct line
# from start to goal runs into trees and dense undergrowth. A long-range
# learner should follow the path ("resists the shorter yet non-traversable
# direct path through the woods"). Schema: see open_field.yaml.
name: forest_path
seed: 202
description: Winding soil path through a wood with undergrowth; the straight line is blocked.
bounds: {min: [-25, -45], max: [95, 45]}
haze_visibility_m: 180
terrain:
  base: grass
  variant: 1
  roughness_m: 0.15
  features:
    - {type: hill, center: [35, -22], radius_m: 22, height_m: 2.5}
    - {type: rough, center: [30, 20], radius_m: 8, amplitude_m: 0.15}
regions:
  # Forest floor: darker grass and leaf litter (soil) under the trees.
  - {terrain: grass, variant: 0, shape: rect, center: [35, 0], size_m: [42, 80]}
  - {terrain: soil, shape: circle, center: [25, -12], radius_m: 6}
  - {terrain: soil, shape: circle, center: [42, 14], radius_m: 5}
  - {terrain: soil, shape: path, width_m: 2.6,
     points: [[-25, 0], [0, 0], [9, 0], [16, 7], [24, 13], [33, 14], [41, 9], [47, 0], [53, -6], [62, -3], [70, 0], [95, 0]]}
objects:
  - {type: tree, position: [14, -2.5], height_m: 7, trunk_radius_m: 0.3, canopy_radius_m: 2.6}
  - {type: bush, position: [12, 2.8], radius_m: 0.9, height_m: 1.2, variant: 1}
  - {type: rock, position: [6, -3], size_m: [0.8, 0.6, 0.5]}
scatter:
  - object: {type: tree, height_m: 6.5, trunk_radius_m: 0.2, canopy_radius_m: 2.2}
    count: 260
    area: {shape: rect, center: [35, 0], size_m: [40, 80]}
    min_spacing_m: 2.6
    scale: [0.7, 1.3]
    path_clearance_m: 1.6
    start_clearance_m: 8
  # Dense undergrowth: the wood is not passable off the path.
  - object: {type: bush, radius_m: 1.25, height_m: 1.2}
    count: 380
    area: {shape: rect, center: [35, 0], size_m: [40, 80]}
    min_spacing_m: 1.5
    scale: [0.7, 1.3]
    path_clearance_m: 1.0
    start_clearance_m: 8
  - object: {type: bush, radius_m: 1.0, height_m: 1.0, variant: 1}
    count: 150
    area: {shape: rect, center: [35, 0], size_m: [40, 80]}
    min_spacing_m: 1.3
    path_clearance_m: 1.0
    start_clearance_m: 8
  - object: {type: rock, size_m: [0.6, 0.5, 0.4]}
    count: 30
    area: {shape: rect, center: [35, 0], size_m: [40, 80]}
    min_spacing_m: 2.0
    path_clearance_m: 1.0
start: {position: [0, 0], yaw_deg: 0}
goal: {position: [75, 0]}
lighting:
  - {time_s: 0, sun_elevation_deg: 35, sun_azimuth_deg: 120, exposure: 1.05}
  - {time_s: 900, sun_elevation_deg: 25, sun_azimuth_deg: 160, exposure: 1.2}
