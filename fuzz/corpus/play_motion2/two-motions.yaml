# play_motion2 parameters written for KME's tests: two motions, one for a Nao's arms, one for an
# arm no bundled robot has
/**:
  ros__parameters:
    motions:
      wave:
        joints: [RShoulderPitch, RShoulderRoll,
                 RElbowRoll]
        positions: [1.4, -0.2, 0.5,
                    -1.0, -0.3, 1.2,
                    1.4, -0.2, 0.5]
        times_from_start: [0.8, 2.0, 3.5]
        meta:
          name: Wave
          usage: demo
          description: the right arm waves once
      reach:
        joints: [torso_lift_joint, arm_1_joint]
        positions: [0.19, 1.6, 0.16, 0.2]
        times_from_start: [1.0, 3.0]
