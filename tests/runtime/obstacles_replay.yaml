# swarm_obstacles replay test (tests/runtime/test_obstacles_runtime.cpp): one vehicle flies along
# y = 2 while a dynamic sphere crosses the empty strip at y = 8, z = 4 and a static box appears
# and vanishes in a far corner; neither comes near the vehicle. Both vanish (1.5 and 1.25 wall
# seconds after launch at time scale 4) well before the vehicle arrives (about 4 wall seconds).
name: obstacles_replay
bounds: {min: [0, 0, 0], max: [20, 10, 5]}
obstacles:
  - box: {min: [18, 0, 0], max: [19, 1, 1]}
obstacle_point_spacing_m: 0.2
vehicle_limits: {size_m: 0.3, v_max_mps: 1.0, a_max_mps2: 1.0, reaction_time_s: 0.1}
roadmap: {seed: 5, samples: 400, k_neighbours: 10, max_edge_length_m: 5.0}
separation_m: 1.0
runtime: {time_scale: 4.0, negotiation_window_s: 2.0, timeout_s: 60.0}
scripted_obstacles:
  - {id: 10, kind: dynamic, appear_at_s: 1.0, vanish_at_s: 6.0, velocity_mps: [1, 0, 0],
     shape: {sphere: {center: [5, 8, 4], radius_m: 0.3}}}
  - {id: 11, kind: static, appear_at_s: 2.0, vanish_at_s: 5.0,
     shape: {box: {min: [14, 6, 0], max: [15, 7, 1]}}}
sensing: {mode: broadcast}
vehicles:
  - {id: 1, start: [2, 2, 2], goal: [16, 2, 2]}
