# Eight vehicles on a circle of radius 8 m in open space, each flying to the antipodal point:
# every path crosses every other at the centre (the standard swap case of swarm planners).
name: antipodal8_open
bounds: {min: [0, 0, 0], max: [24, 24, 6]}
obstacles: []
obstacle_point_spacing_m: 0.25
vehicle_limits: {size_m: 0.3, v_max_mps: 1.0, a_max_mps2: 1.0, reaction_time_s: 0.1}
roadmap: {seed: 8, samples: 2500, k_neighbours: 12, max_edge_length_m: 5.0}
separation_m: 1.0
runtime: {time_scale: 10.0, negotiation_window_s: 4.0, timeout_s: 240, max_delay_s: 400}
vehicles:
  - {id: 1, start: [20.00, 12.00, 3.0], goal: [4.00, 12.00, 3.0]}
  - {id: 2, start: [17.66, 17.66, 3.0], goal: [6.34, 6.34, 3.0]}
  - {id: 3, start: [12.00, 20.00, 3.0], goal: [12.00, 4.00, 3.0]}
  - {id: 4, start: [6.34, 17.66, 3.0], goal: [17.66, 6.34, 3.0]}
  - {id: 5, start: [4.00, 12.00, 3.0], goal: [20.00, 12.00, 3.0]}
  - {id: 6, start: [6.34, 6.34, 3.0], goal: [17.66, 17.66, 3.0]}
  - {id: 7, start: [12.00, 4.00, 3.0], goal: [12.00, 20.00, 3.0]}
  - {id: 8, start: [17.66, 6.34, 3.0], goal: [6.34, 17.66, 3.0]}
