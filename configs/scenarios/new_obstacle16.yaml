# swarm16 plus a static obstacle appearing behind the first tunnel 40 s after launch: the
# obstacle-reaction benchmark at 16 vehicles (bench/obstacles).
name: new_obstacle16
bounds: {min: [0, 0, 0], max: [44, 26, 8]}
obstacles:
  # The wall, x 18..24, with two 5 m x 5 m tunnels at y 5..10 and y 16..21, z 1.5..6.5.
  - box: {min: [18, 0, 0], max: [24, 5, 8]}
  - box: {min: [18, 10, 0], max: [24, 16, 8]}
  - box: {min: [18, 21, 0], max: [24, 26, 8]}
  - box: {min: [18, 5, 0], max: [24, 10, 1.5]}
  - box: {min: [18, 5, 6.5], max: [24, 10, 8]}
  - box: {min: [18, 16, 0], max: [24, 21, 1.5]}
  - box: {min: [18, 16, 6.5], max: [24, 21, 8]}
  - random_cylinders: {seed: 5, count: 8, min: [9, 2, 0], max: [15, 24, 8], radius_min_m: 0.3, radius_max_m: 0.6}
obstacle_point_spacing_m: 0.25
vehicle_limits: {size_m: 0.3, v_max_mps: 1.0, a_max_mps2: 1.0, reaction_time_s: 0.1}
roadmap: {seed: 42, samples: 5000, k_neighbours: 12, max_edge_length_m: 5.0}
separation_m: 1.0
runtime: {time_scale: 10.0, negotiation_window_s: 5.0, timeout_s: 240, max_delay_s: 400}
scripted_obstacles:
  # Falling debris beyond the first tunnel's exit, 12 s after launch, where the lanes of
  # vehicles 2, 9 and 10 (through the first tunnel) pass 16 to 20 s later at near-limit speed.
  - {id: 100, kind: static, appear_at_s: 12.0, shape: {sphere: {center: [31.3, 6.0, 4.4], radius_m: 0.5}}}
sensing: {mode: broadcast}
vehicles:
  - {id: 1, start: [2, 2.5, 2.5], goal: [38, 2.5, 2.5]}
  - {id: 2, start: [2, 5.5, 2.5], goal: [38, 5.5, 2.5]}
  - {id: 3, start: [2, 8.5, 2.5], goal: [38, 8.5, 2.5]}
  - {id: 4, start: [2, 11.5, 2.5], goal: [38, 11.5, 2.5]}
  - {id: 5, start: [2, 14.5, 2.5], goal: [38, 14.5, 2.5]}
  - {id: 6, start: [2, 17.5, 2.5], goal: [38, 17.5, 2.5]}
  - {id: 7, start: [2, 20.5, 2.5], goal: [38, 20.5, 2.5]}
  - {id: 8, start: [2, 23.5, 2.5], goal: [38, 23.5, 2.5]}
  - {id: 9, start: [5, 4.0, 5.5], goal: [41, 4.0, 5.5]}
  - {id: 10, start: [5, 7.0, 5.5], goal: [41, 7.0, 5.5]}
  - {id: 11, start: [5, 10.0, 5.5], goal: [41, 10.0, 5.5]}
  - {id: 12, start: [5, 13.0, 5.5], goal: [41, 13.0, 5.5]}
  - {id: 13, start: [5, 16.0, 5.5], goal: [41, 16.0, 5.5]}
  - {id: 14, start: [5, 19.0, 5.5], goal: [41, 19.0, 5.5]}
  - {id: 15, start: [5, 22.0, 5.5], goal: [41, 22.0, 5.5]}
  - {id: 16, start: [5, 24.5, 5.5], goal: [41, 24.5, 5.5]}
