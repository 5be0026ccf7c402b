# Two vehicles head-on in open space, each goal on the other's straight path: whoever arrives
# first parks on the other's way, so no timing separates them; one must re-route around it.
name: headon_open2
bounds: {min: [0, 0, 0], max: [24, 12, 6]}
obstacles: []
obstacle_point_spacing_m: 0.25
vehicle_limits: {size_m: 0.3, v_max_mps: 1.0, a_max_mps2: 1.0, reaction_time_s: 0.1}
roadmap: {seed: 2, samples: 1500, k_neighbours: 12, max_edge_length_m: 5.0}
separation_m: 1.0
runtime: {time_scale: 10.0, negotiation_window_s: 3.0, timeout_s: 180, max_delay_s: 300}
vehicles:
  - {id: 1, start: [2, 6, 3], goal: [18, 6, 3]}
  - {id: 2, start: [22, 6, 3], goal: [6, 6, 3]}
