# corridor5 with the tdc_jps grid planner (issue 5) instead of the PRM. After the thesis experiment (Ch. 4; the tunnel is ours): five vehicles start close together on the west side, fly through one
# narrow tunnel in a thick wall (a collapsed building's only passage) and spread to goals on the
# east side. Their roadmap paths converge in the tunnel, so they must be separated in time.
name: corridor5_tdc_jps
bounds: {min: [0, 0, 0], max: [36, 16, 6]}
obstacles:
  # The wall, x 16..24, with a 4 m x 4 m tunnel at y 6..10, z 1..5.
  - box: {min: [16, 0, 0], max: [24, 6, 6]}
  - box: {min: [16, 10, 0], max: [24, 16, 6]}
  - box: {min: [16, 6, 0], max: [24, 10, 1]}
  - box: {min: [16, 6, 5], max: [24, 10, 6]}
  # Rubble on both sides.
  - random_cylinders: {seed: 7, count: 8, min: [5, 1, 0], max: [14, 15, 6], radius_min_m: 0.3, radius_max_m: 0.7}
  - random_cylinders: {seed: 11, count: 3, min: [26, 2, 0], max: [30, 14, 6], radius_min_m: 0.3, radius_max_m: 0.6}
obstacle_point_spacing_m: 0.2
vehicle_limits: {size_m: 0.3, v_max_mps: 1.0, a_max_mps2: 1.0, reaction_time_s: 0.1}
roadmap: {seed: 42, samples: 4000, k_neighbours: 12, max_edge_length_m: 5.0}
separation_m: 1.0
planner: tdc_jps
grid: {voxel_size_m: 0.5}
runtime: {time_scale: 5.0, negotiation_window_s: 3.0}
vehicles:
  - {id: 1, start: [2, 5.0, 3], goal: [33, 3.0, 3]}
  - {id: 2, start: [2, 6.5, 3], goal: [33, 5.5, 3]}
  - {id: 3, start: [2, 8.0, 3], goal: [33, 8.0, 3]}
  - {id: 4, start: [2, 9.5, 3], goal: [33, 10.5, 3]}
  - {id: 5, start: [2, 11.0, 3], goal: [33, 13.0, 3]}
