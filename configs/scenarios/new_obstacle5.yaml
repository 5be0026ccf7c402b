# After the thesis's second experiment (Ch. 4: a new obstacle on UAV 1's path): corridor5, plus a static obstacle (falling debris) that appears
# on vehicle 1's final leg 20 s after launch. Vehicle 1 must replan around it; the others' paths
# stay as they are.
name: new_obstacle5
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
planner: prm
runtime: {time_scale: 5.0, negotiation_window_s: 3.0}
scripted_obstacles:
  - {id: 100, kind: static, appear_at_s: 20.0, shape: {sphere: {center: [32.0, 4.0, 3.0], radius_m: 0.25}}}
sensing: {mode: broadcast}
vehicles:
  - {id: 1, start: [2, 5.0, 3], goal: [33, 3.0, 3]}
  - {id: 2, start: [2, 6.5, 3], goal: [33, 5.5, 3]}
  - {id: 3, start: [2, 8.0, 3], goal: [33, 8.0, 3]}
  - {id: 4, start: [2, 9.5, 3], goal: [33, 10.5, 3]}
  - {id: 5, start: [2, 11.0, 3], goal: [33, 13.0, 3]}
