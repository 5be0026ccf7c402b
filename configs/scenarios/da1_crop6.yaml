# Six vehicles in a crop of a real game level: the MovingAI benchmark map DA1 (Warframe;
# configs/maps/DA1.3dmap, 1 m voxels). Voxels x 150..186, y 78..114, z 236..252 of the map are
# placed at world [0, 36] x [0, 36] x [0, 16]: a hollow walled structure stands in the middle,
# another in a corner. The vehicles cross the crop around and over the structure: their paths
# meet beside it.
name: da1_crop6
bounds: {min: [0.5, 0.5, 1.0], max: [35.5, 35.5, 15.0]}
obstacles:
  - voxel_map:
      file: ../maps/DA1.3dmap
      voxel_size_m: 1.0
      origin: [-150, -78, -236]
      crop: {min: [0, 0, 0], max: [36, 36, 16]}
obstacle_point_spacing_m: 0.25
vehicle_limits: {size_m: 0.2, v_max_mps: 0.6, a_max_mps2: 1.0, reaction_time_s: 0.1}
roadmap: {seed: 1, samples: 3000, k_neighbours: 12, max_edge_length_m: 5.0}
separation_m: 1.0
planner: prm
runtime: {time_scale: 8.0, negotiation_window_s: 4.0, timeout_s: 100}
vehicles:
  - {id: 1, start: [2, 14, 7], goal: [34, 14, 7]}
  - {id: 2, start: [2, 4, 7], goal: [34, 26, 7]}
  - {id: 3, start: [2, 26, 7], goal: [34, 4, 7]}
  - {id: 4, start: [34, 20, 9], goal: [2, 20, 9]}
  - {id: 5, start: [22, 2, 7], goal: [22, 30, 7]}
  - {id: 6, start: [12, 32, 9], goal: [12, 2, 9]}
