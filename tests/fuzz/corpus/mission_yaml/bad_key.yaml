mission:
  box_min_m: [1, 2]
  unknown_key: 3
