"""Physical constants."""

GRAVITY = 9.81  # m/s^2, the paper's (and ADAMS's default) acceleration of gravity
