# Tall grass: patches of 0.7-1.1 m grass that stereo sees as a wall but the
# robot drives through (with drag), next to stiff green bushes and rocks of
# similar colour that are truly lethal. Schema: see open_field.yaml.
name: tall_grass
seed: 404
description: Traversable tall grass fields between start and goal, with look-alike stiff bushes.
bounds: {min: [-20, -35], max: [80, 35]}
haze_visibility_m: 240
terrain:
  base: grass
  variant: 0
  roughness_m: 0.1
  features:
    - {type: hill, center: [55, 20], radius_m: 20, height_m: 2.0}
regions:
  - {terrain: tall_grass, variant: 0, grass_height_m: 0.9, drag: 0.35, shape: rect, center: [18, 0], size_m: [12, 26], yaw_deg: 8}
  - {terrain: tall_grass, variant: 1, grass_height_m: 1.1, drag: 0.45, shape: circle, center: [36, -8], radius_m: 6}
  - {terrain: tall_grass, variant: 0, grass_height_m: 0.7, drag: 0.3, shape: circle, center: [10, 12], radius_m: 5}
  - {terrain: grass, variant: 1, shape: circle, center: [30, 10], radius_m: 6}
  - {terrain: soil, shape: path, width_m: 2.0, points: [[-20, -14], [10, -16], [30, -20], [60, -18], [80, -10]]}
objects:
  - {type: bush, position: [26, 3], radius_m: 0.9, height_m: 1.1}
  - {type: bush, position: [26.5, 5], radius_m: 0.8, height_m: 1.0}
  - {type: bush, position: [27, 7], radius_m: 0.9, height_m: 1.2}
  - {type: rock, position: [8, -3], size_m: [0.8, 0.7, 0.6]}
scatter:
  - object: {type: bush, radius_m: 0.7, height_m: 1.0}
    count: 20
    area: {shape: rect, center: [45, 0], size_m: [30, 60]}
    min_spacing_m: 3
  - object: {type: tree, height_m: 8, canopy_radius_m: 2.5}
    count: 15
    area: {shape: rect, center: [70, 0], size_m: [15, 60]}
    min_spacing_m: 4
start: {position: [0, 0], yaw_deg: 0}
goal: {position: [50, 0]}
lighting:
  - {time_s: 0, sun_elevation_deg: 55, sun_azimuth_deg: 100, exposure: 1.0}
  - {time_s: 900, sun_elevation_deg: 45, sun_azimuth_deg: 140, exposure: 0.95}
