# A dynamic obstacle coming head-on along vehicle 1's straight path through an open hall: no
# slowing lets it pass, so vehicle 1 makes a kinodynamic detour and rejoins its path; vehicle 2
# flies a parallel lane and is not affected.
name: headon_dynamic
bounds: {min: [0, 0, 0], max: [30, 14, 6]}
obstacles:
  - box: {min: [10, 12.5, 0], max: [12, 14, 6]}
obstacle_point_spacing_m: 0.2
vehicle_limits: {size_m: 0.3, v_max_mps: 1.0, a_max_mps2: 1.0, reaction_time_s: 0.1}
roadmap: {seed: 5, samples: 2500, k_neighbours: 12, max_edge_length_m: 5.0}
separation_m: 1.0
planner: prm
runtime: {time_scale: 5.0, negotiation_window_s: 3.0}
scripted_obstacles:
  - {id: 300, kind: dynamic, appear_at_s: 4.0, vanish_at_s: 70.0, velocity_mps: [-0.5, 0, 0],
     shape: {sphere: {center: [29.0, 6.0, 3.0], radius_m: 0.4}}}
sensing: {mode: broadcast}
vehicles:
  - {id: 1, start: [2, 6, 3], goal: [28, 6, 3]}
  - {id: 2, start: [2, 10.5, 3], goal: [28, 10.5, 3]}
