# The thesis's first experiment (Ch. 4, Table 4-1): five vehicles, six-waypoint paths, the §3.2
# pseudo-control-point spline over uniform knots [0, 10] (16 control points, 20 knots, step
# 10/13 = 0.769), and the thesis's rescaling: a lower-priority vehicle adds δ (steps of 0.5) to
# every knot after the leading four. Vehicles 1, 3, 4 and 5 merge into one lane (x 8 to 16) at
# the same knot time; vehicle 2 flies its own. Ranked by closeness to where the paths meet, 1, 3,
# 4 and 5 pass in that order, so the swarm must end with the table's knots: 1 and 2 unchanged,
# 3, 4 and 5 shifted by +0.5, +1.0 and +1.5. The routes are given as via points (the thesis's
# paths came from its own random map, which it does not print).
name: thesis_table41
bounds: {min: [-6, -12, 0], max: [30, 12, 5]}
obstacles: []
vehicle_limits: {size_m: 0.3, v_max_mps: 10.0, a_max_mps2: 20.0, reaction_time_s: 0.1}
roadmap: {seed: 41, samples: 200, k_neighbours: 8, max_edge_length_m: 6.0}
separation_m: 1.0
trajectory: {spline: thesis, duration_s: 10, rescaling: thesis, rescale_step_s: 0.5}
runtime: {time_scale: 1.0, negotiation_window_s: 3.0, timeout_s: 60}
vehicles:
  - {id: 1, start: [0, -2, 2], via: [[2, -1.5, 2], [8, 0, 2], [16, 0, 2], [22, -1.5, 2]], goal: [24, -2, 2]}
  - {id: 2, start: [0, 8, 2], via: [[2, 8.5, 2], [8, 9, 2], [16, 9, 2], [22, 8.5, 2]], goal: [24, 8, 2]}
  - {id: 3, start: [0, 2, 2], via: [[2, 1.5, 2], [8, 0, 2], [16, 0, 2], [22, 1.5, 2]], goal: [24, 2, 2]}
  - {id: 4, start: [-1, -4, 2], via: [[1.5, -3.2, 2], [8, 0, 2], [16, 0, 2], [22, -3.5, 2]], goal: [24, -4.5, 2]}
  - {id: 5, start: [-1, 4, 2], via: [[1.5, 3.2, 2], [8, 0, 2], [16, 0, 2], [22, 3.5, 2]], goal: [24, 4.5, 2]}
# Table 4-1 as the thesis prints it (cut to three decimals).
reference_knots:
  source: thesis Table 4-1
  decimals: 3
  vehicles:
    1: [0, 0, 0, 0, 0.769, 1.538, 2.307, 3.076, 3.846, 4.615, 5.384, 6.153, 6.923, 7.692, 8.461, 9.230, 10, 10, 10, 10]
    2: [0, 0, 0, 0, 0.769, 1.538, 2.307, 3.076, 3.846, 4.615, 5.384, 6.153, 6.923, 7.692, 8.461, 9.230, 10, 10, 10, 10]
    3: [0, 0, 0, 0, 1.269, 2.038, 2.807, 3.576, 4.346, 5.115, 5.884, 6.653, 7.423, 8.192, 8.961, 9.730, 10.5, 10.5, 10.5, 10.5]
    4: [0, 0, 0, 0, 1.769, 2.538, 3.307, 4.076, 4.846, 5.615, 6.384, 7.153, 7.923, 8.692, 9.461, 10.230, 11, 11, 11, 11]
    5: [0, 0, 0, 0, 2.269, 3.038, 3.807, 4.576, 5.346, 6.115, 6.884, 7.653, 8.423, 9.192, 9.961, 10.730, 11.5, 11.5, 11.5, 11.5]
