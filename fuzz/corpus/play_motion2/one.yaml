motions:
  m:
    joints: [HeadYaw]
    positions: [0.1]
    times_from_start: [1]
