# Twelve vehicles cross a forest (seeded cylinders) in both directions: six west to east low,
# six east to west higher, lanes interleaved, so every westbound path meets eastbound ones.
name: forest_crossing12
bounds: {min: [0, 0, 0], max: [40, 24, 6]}
obstacles:
  - random_cylinders: {seed: 12, count: 18, min: [10, 1, 0], max: [30, 23, 6], radius_min_m: 0.3, radius_max_m: 0.7}
obstacle_point_spacing_m: 0.25
vehicle_limits: {size_m: 0.3, v_max_mps: 1.0, a_max_mps2: 1.0, reaction_time_s: 0.1}
roadmap: {seed: 12, samples: 5000, k_neighbours: 12, max_edge_length_m: 5.0}
separation_m: 1.0
runtime: {time_scale: 10.0, negotiation_window_s: 5.0, timeout_s: 300, max_delay_s: 600}
vehicles:
  - {id: 1, start: [2, 3.0, 2.5], goal: [38, 4.6, 2.5]}
  - {id: 2, start: [2, 6.2, 2.5], goal: [38, 7.8, 2.5]}
  - {id: 3, start: [2, 9.4, 2.5], goal: [38, 11.0, 2.5]}
  - {id: 4, start: [2, 12.6, 2.5], goal: [38, 14.2, 2.5]}
  - {id: 5, start: [2, 15.8, 2.5], goal: [38, 17.4, 2.5]}
  - {id: 6, start: [2, 19.0, 2.5], goal: [38, 20.6, 2.5]}
  - {id: 7, start: [38, 4.6, 3.5], goal: [2, 3.0, 3.5]}
  - {id: 8, start: [38, 7.8, 3.5], goal: [2, 6.2, 3.5]}
  - {id: 9, start: [38, 11.0, 3.5], goal: [2, 9.4, 3.5]}
  - {id: 10, start: [38, 14.2, 3.5], goal: [2, 12.6, 3.5]}
  - {id: 11, start: [38, 17.4, 3.5], goal: [2, 15.8, 3.5]}
  - {id: 12, start: [38, 20.6, 3.5], goal: [2, 19.0, 3.5]}
