# Twenty-four vehicles on a circle of radius 14 m around a central pillar (radius 2 m), each
# flying to the antipodal point: every path bends around the pillar and meets the others there.
name: antipodal24_pillar
bounds: {min: [0, 0, 0], max: [36, 36, 6]}
obstacles:
  - cylinder: {base: [18, 18, 0], radius_m: 2.0, height_m: 6}
obstacle_point_spacing_m: 0.25
vehicle_limits: {size_m: 0.3, v_max_mps: 1.0, a_max_mps2: 1.0, reaction_time_s: 0.1}
roadmap: {seed: 24, samples: 5000, k_neighbours: 12, max_edge_length_m: 5.0}
separation_m: 1.0
runtime: {time_scale: 10.0, negotiation_window_s: 6.0, timeout_s: 300, max_delay_s: 600}
vehicles:
  - {id: 1, start: [32.00, 18.00, 3.0], goal: [4.00, 18.00, 3.0]}
  - {id: 2, start: [31.52, 21.62, 3.0], goal: [4.48, 14.38, 3.0]}
  - {id: 3, start: [30.12, 25.00, 3.0], goal: [5.88, 11.00, 3.0]}
  - {id: 4, start: [27.90, 27.90, 3.0], goal: [8.10, 8.10, 3.0]}
  - {id: 5, start: [25.00, 30.12, 3.0], goal: [11.00, 5.88, 3.0]}
  - {id: 6, start: [21.62, 31.52, 3.0], goal: [14.38, 4.48, 3.0]}
  - {id: 7, start: [18.00, 32.00, 3.0], goal: [18.00, 4.00, 3.0]}
  - {id: 8, start: [14.38, 31.52, 3.0], goal: [21.62, 4.48, 3.0]}
  - {id: 9, start: [11.00, 30.12, 3.0], goal: [25.00, 5.88, 3.0]}
  - {id: 10, start: [8.10, 27.90, 3.0], goal: [27.90, 8.10, 3.0]}
  - {id: 11, start: [5.88, 25.00, 3.0], goal: [30.12, 11.00, 3.0]}
  - {id: 12, start: [4.48, 21.62, 3.0], goal: [31.52, 14.38, 3.0]}
  - {id: 13, start: [4.00, 18.00, 3.0], goal: [32.00, 18.00, 3.0]}
  - {id: 14, start: [4.48, 14.38, 3.0], goal: [31.52, 21.62, 3.0]}
  - {id: 15, start: [5.88, 11.00, 3.0], goal: [30.12, 25.00, 3.0]}
  - {id: 16, start: [8.10, 8.10, 3.0], goal: [27.90, 27.90, 3.0]}
  - {id: 17, start: [11.00, 5.88, 3.0], goal: [25.00, 30.12, 3.0]}
  - {id: 18, start: [14.38, 4.48, 3.0], goal: [21.62, 31.52, 3.0]}
  - {id: 19, start: [18.00, 4.00, 3.0], goal: [18.00, 32.00, 3.0]}
  - {id: 20, start: [21.62, 4.48, 3.0], goal: [14.38, 31.52, 3.0]}
  - {id: 21, start: [25.00, 5.88, 3.0], goal: [11.00, 30.12, 3.0]}
  - {id: 22, start: [27.90, 8.10, 3.0], goal: [8.10, 27.90, 3.0]}
  - {id: 23, start: [30.12, 11.00, 3.0], goal: [5.88, 25.00, 3.0]}
  - {id: 24, start: [31.52, 14.38, 3.0], goal: [4.48, 21.62, 3.0]}
