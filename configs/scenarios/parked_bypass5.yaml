# A low, narrow corridor with a bypass: vehicle 5 flies only 6 m and parks at its goal in the
# corridor, on the straight way of the four others. Its start lies on their paths too, so it goes
# first; then timing alone can never get past it (it is parked for ever) and the others must
# take the bypass loop around it.
name: parked_bypass5
bounds: {min: [0, 0, 0], max: [40, 16, 5]}
obstacles:
  # Main corridor x 6..34, y 2..5.2, z 1..4 (one vehicle wide once the safety distance is
  # taken off); bypass x 6..34, y 9..13, full height; both open onto halls at x 0..6 and 34..40.
  - box: {min: [0, 0, 0], max: [40, 2, 5]}
  - box: {min: [6, 5.2, 0], max: [34, 9, 5]}
  - box: {min: [6, 13, 0], max: [34, 16, 5]}
  - box: {min: [6, 2, 0], max: [34, 5.2, 1.0]}
  - box: {min: [6, 2, 4.0], max: [34, 5.2, 5]}
obstacle_point_spacing_m: 0.2
vehicle_limits: {size_m: 0.3, v_max_mps: 1.0, a_max_mps2: 1.0, reaction_time_s: 0.1}
roadmap: {seed: 5, samples: 4000, k_neighbours: 12, max_edge_length_m: 4.0}
separation_m: 1.0
runtime: {time_scale: 10.0, negotiation_window_s: 4.0, timeout_s: 300, max_delay_s: 400}
vehicles:
  - {id: 1, start: [2, 3.6, 2.5], goal: [38, 3.6, 2.5]}
  - {id: 2, start: [2, 7.0, 2.5], goal: [38, 7.0, 2.5]}
  - {id: 3, start: [2, 11.0, 2.5], goal: [38, 11.0, 2.5]}
  - {id: 4, start: [4, 14.0, 2.5], goal: [36, 14.5, 2.5]}
  - {id: 5, start: [14, 3.6, 2.5], goal: [20, 3.6, 2.5]}
