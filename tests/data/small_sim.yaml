# Small settings for fast end-to-end tests. The default balance of gain and cost (gain.balance:
# per_decision) does not depend on the number of rays, so 16 x 16 rays need no rescaling.
gain:
  balance: per_decision
mission:
  cruise_speed_mps: 1.0  # MODEL's 1 m/s along the path: the time limits of the tests are set for it
  climb_speed_mps: 0.0
  descent_speed_mps: 0.0
