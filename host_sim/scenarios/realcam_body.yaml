# realcam_body.yaml - the default game with only the body's motion of realcam.yaml (issue 28): the
# camera rides the trotting body model (host_sim/accel), the head joints and the mounting are exact.
# The tilt correction's measure (README, "The firmware copes with the body's tilt").
camera:
  body_motion: true
