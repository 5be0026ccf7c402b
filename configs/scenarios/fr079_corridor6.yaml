# Six vehicles fly the real corridors of building 079 at the University of Freiburg: the OctoMap
# project's laser scan (configs/maps/geb079.bt, 8 cm leaves). Unknown space counts as occupied,
# so the vehicles fly only where the scan saw free space: the 2 m wide main corridor and the
# parts of its rooms the scanner saw through their doors. Three fly east and three west, between
# the corridor's ends and two rooms on either side of it: their paths meet in the corridor.
name: fr079_corridor6
bounds: {min: [-7.0, -7.4, 0.2], max: [30.0, 7.2, 2.4]}
obstacles:
  - octomap: {file: ../maps/geb079.bt, occupancy_threshold: 0.5, unknown: occupied}
obstacle_point_spacing_m: 0.1
vehicle_limits: {size_m: 0.15, v_max_mps: 0.4, a_max_mps2: 1.5, reaction_time_s: 0.1}
roadmap: {seed: 79, samples: 15000, k_neighbours: 12, max_edge_length_m: 2.0}
separation_m: 0.5
planner: prm
runtime: {time_scale: 8.0, negotiation_window_s: 4.0, max_delay_s: 300, timeout_s: 110}
vehicles:
  - {id: 1, start: [-5.3, 0.0, 1.0], goal: [19.3, 3.3, 1.8]}
  - {id: 2, start: [0.3, -3.7, 1.3], goal: [24.0, -0.4, 0.9]}
  - {id: 3, start: [26.2, -0.2, 1.8], goal: [0.8, -3.3, 1.2]}
  - {id: 4, start: [18.4, 2.5, 1.7], goal: [-4.6, 0.5, 1.0]}
  - {id: 5, start: [-5.4, -0.1, 1.9], goal: [25.1, -0.7, 0.9]}
  - {id: 6, start: [24.4, -0.4, 1.7], goal: [2.7, -1.9, 0.6]}
