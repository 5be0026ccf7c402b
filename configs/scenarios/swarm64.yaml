# Sixty-four vehicles (two rows of eight lanes, four heights) cross a wall with two tunnels:
# the scale benchmark (64 processes on one machine). Back row to the near goals, front row to the
# far ones, each at its own height.
name: swarm64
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
# Twice real time, not ten times as the smaller swarms: 65 processes share 2 cores here, and
# states then arrive up to half a second late (p95, docs/benchmarks.md). At 10x that was 5 s of
# flight before a peer heard of a change, and vehicles met (0.04 m). A peer silent for 2.5 s (5 s
# of flight, half what 1 s is at 10x) is lost: at 1 s, a loaded moment "lost" dozens of live
# peers at once, whose last positions then walled others in (a vehicle parked beside its goal
# for ever behind one of them).
runtime: {time_scale: 2.0, negotiation_window_s: 20.0, peer_wait_s: 60.0, peer_silence_s: 2.5, timeout_s: 600, max_delay_s: 600}
vehicles:
  - {id: 1, start: [2, 2.5, 2.0], goal: [38, 2.5, 2.0]}
  - {id: 2, start: [2, 5.5, 2.0], goal: [38, 5.5, 2.0]}
  - {id: 3, start: [2, 8.5, 2.0], goal: [38, 8.5, 2.0]}
  - {id: 4, start: [2, 11.5, 2.0], goal: [38, 11.5, 2.0]}
  - {id: 5, start: [2, 14.5, 2.0], goal: [38, 14.5, 2.0]}
  - {id: 6, start: [2, 17.5, 2.0], goal: [38, 17.5, 2.0]}
  - {id: 7, start: [2, 20.5, 2.0], goal: [38, 20.5, 2.0]}
  - {id: 8, start: [2, 23.5, 2.0], goal: [38, 23.5, 2.0]}
  - {id: 9, start: [2, 2.5, 3.5], goal: [38, 2.5, 3.5]}
  - {id: 10, start: [2, 5.5, 3.5], goal: [38, 5.5, 3.5]}
  - {id: 11, start: [2, 8.5, 3.5], goal: [38, 8.5, 3.5]}
  - {id: 12, start: [2, 11.5, 3.5], goal: [38, 11.5, 3.5]}
  - {id: 13, start: [2, 14.5, 3.5], goal: [38, 14.5, 3.5]}
  - {id: 14, start: [2, 17.5, 3.5], goal: [38, 17.5, 3.5]}
  - {id: 15, start: [2, 20.5, 3.5], goal: [38, 20.5, 3.5]}
  - {id: 16, start: [2, 23.5, 3.5], goal: [38, 23.5, 3.5]}
  - {id: 17, start: [2, 2.5, 5.0], goal: [38, 2.5, 5.0]}
  - {id: 18, start: [2, 5.5, 5.0], goal: [38, 5.5, 5.0]}
  - {id: 19, start: [2, 8.5, 5.0], goal: [38, 8.5, 5.0]}
  - {id: 20, start: [2, 11.5, 5.0], goal: [38, 11.5, 5.0]}
  - {id: 21, start: [2, 14.5, 5.0], goal: [38, 14.5, 5.0]}
  - {id: 22, start: [2, 17.5, 5.0], goal: [38, 17.5, 5.0]}
  - {id: 23, start: [2, 20.5, 5.0], goal: [38, 20.5, 5.0]}
  - {id: 24, start: [2, 23.5, 5.0], goal: [38, 23.5, 5.0]}
  - {id: 25, start: [2, 2.5, 6.5], goal: [38, 2.5, 6.5]}
  - {id: 26, start: [2, 5.5, 6.5], goal: [38, 5.5, 6.5]}
  - {id: 27, start: [2, 8.5, 6.5], goal: [38, 8.5, 6.5]}
  - {id: 28, start: [2, 11.5, 6.5], goal: [38, 11.5, 6.5]}
  - {id: 29, start: [2, 14.5, 6.5], goal: [38, 14.5, 6.5]}
  - {id: 30, start: [2, 17.5, 6.5], goal: [38, 17.5, 6.5]}
  - {id: 31, start: [2, 20.5, 6.5], goal: [38, 20.5, 6.5]}
  - {id: 32, start: [2, 23.5, 6.5], goal: [38, 23.5, 6.5]}
  - {id: 33, start: [5, 4.0, 2.0], goal: [41, 4.0, 2.0]}
  - {id: 34, start: [5, 7.0, 2.0], goal: [41, 7.0, 2.0]}
  - {id: 35, start: [5, 10.0, 2.0], goal: [41, 10.0, 2.0]}
  - {id: 36, start: [5, 13.0, 2.0], goal: [41, 13.0, 2.0]}
  - {id: 37, start: [5, 16.0, 2.0], goal: [41, 16.0, 2.0]}
  - {id: 38, start: [5, 19.0, 2.0], goal: [41, 19.0, 2.0]}
  - {id: 39, start: [5, 22.0, 2.0], goal: [41, 22.0, 2.0]}
  - {id: 40, start: [5, 25.0, 2.0], goal: [41, 25.0, 2.0]}
  - {id: 41, start: [5, 4.0, 3.5], goal: [41, 4.0, 3.5]}
  - {id: 42, start: [5, 7.0, 3.5], goal: [41, 7.0, 3.5]}
  - {id: 43, start: [5, 10.0, 3.5], goal: [41, 10.0, 3.5]}
  - {id: 44, start: [5, 13.0, 3.5], goal: [41, 13.0, 3.5]}
  - {id: 45, start: [5, 16.0, 3.5], goal: [41, 16.0, 3.5]}
  - {id: 46, start: [5, 19.0, 3.5], goal: [41, 19.0, 3.5]}
  - {id: 47, start: [5, 22.0, 3.5], goal: [41, 22.0, 3.5]}
  - {id: 48, start: [5, 25.0, 3.5], goal: [41, 25.0, 3.5]}
  - {id: 49, start: [5, 4.0, 5.0], goal: [41, 4.0, 5.0]}
  - {id: 50, start: [5, 7.0, 5.0], goal: [41, 7.0, 5.0]}
  - {id: 51, start: [5, 10.0, 5.0], goal: [41, 10.0, 5.0]}
  - {id: 52, start: [5, 13.0, 5.0], goal: [41, 13.0, 5.0]}
  - {id: 53, start: [5, 16.0, 5.0], goal: [41, 16.0, 5.0]}
  - {id: 54, start: [5, 19.0, 5.0], goal: [41, 19.0, 5.0]}
  - {id: 55, start: [5, 22.0, 5.0], goal: [41, 22.0, 5.0]}
  - {id: 56, start: [5, 25.0, 5.0], goal: [41, 25.0, 5.0]}
  - {id: 57, start: [5, 4.0, 6.5], goal: [41, 4.0, 6.5]}
  - {id: 58, start: [5, 7.0, 6.5], goal: [41, 7.0, 6.5]}
  - {id: 59, start: [5, 10.0, 6.5], goal: [41, 10.0, 6.5]}
  - {id: 60, start: [5, 13.0, 6.5], goal: [41, 13.0, 6.5]}
  - {id: 61, start: [5, 16.0, 6.5], goal: [41, 16.0, 6.5]}
  - {id: 62, start: [5, 19.0, 6.5], goal: [41, 19.0, 6.5]}
  - {id: 63, start: [5, 22.0, 6.5], goal: [41, 22.0, 6.5]}
  - {id: 64, start: [5, 25.0, 6.5], goal: [41, 25.0, 6.5]}
