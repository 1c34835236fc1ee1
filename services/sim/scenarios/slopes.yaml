# Slopes: ramps and hills of known slope on different terrain types, for
# slip learning (J §5: slip per terrain type as a function of slope).
# Ramps rise along +x from their start and stay level after length_m.
# Schema: see open_field.yaml.
name: slopes
seed: 505
description: Ramps of 5-20 degrees on soil, sand, gravel and grass, plus mud hollows.
bounds: {min: [-20, -40], max: [100, 40]}
haze_visibility_m: 250
terrain:
  base: grass
  variant: 0
  roughness_m: 0.05
  features:
    - {type: ramp, start: [8, 0], slope_deg: 5, direction_deg: 0, length_m: 12}
    - {type: ramp, start: [28, 0], slope_deg: 10, direction_deg: 0, length_m: 10}
    - {type: ramp, start: [46, 0], slope_deg: 15, direction_deg: 0, length_m: 8}
    - {type: hill, center: [30, -24], radius_m: 14, height_m: 4.0}
    - {type: hill, center: [60, 26], radius_m: 10, height_m: 3.5}
    - {type: hill, center: [75, -5], radius_m: 8, height_m: -1.2}
    - {type: ditch, from: [64, -30], to: [64, 30], width_m: 2.0, depth_m: 0.6}
regions:
  - {terrain: soil, shape: rect, center: [14, 0], size_m: [12, 80]}
  - {terrain: sand, shape: rect, center: [33, 0], size_m: [10, 80]}
  - {terrain: gravel, shape: rect, center: [50, 0], size_m: [8, 80]}
  - {terrain: mud, shape: circle, center: [75, -5], radius_m: 6}
  - {terrain: sand, shape: circle, center: [60, 26], radius_m: 8}
scatter:
  - object: {type: rock, size_m: [0.5, 0.4, 0.35]}
    count: 25
    area: {shape: rect, center: [40, 0], size_m: [100, 70]}
    min_spacing_m: 3
    scale: [0.5, 1.5]
    start_clearance_m: 5
start: {position: [0, 0], yaw_deg: 0}
goal: {position: [88, 0]}
lighting:
  - {time_s: 0, sun_elevation_deg: 40, sun_azimuth_deg: 60, exposure: 1.0}
  - {time_s: 1200, sun_elevation_deg: 20, sun_azimuth_deg: 100, exposure: 1.25}
