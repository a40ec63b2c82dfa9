# kicklab.yaml - the kick lab (make kick-lab, tools/kicklab; report sections 6.1, 6.2): one robot
# on an empty field learning what its kicks do; the lab tool plays the report's human, putting
# the ball down in front of the robot for each trial (and the robot where the kick has room).
# The kicks' hidden effects are default.yaml's (the report's Fig. 4(b)); the robot never reads
# them: it measures them with its own vision and localisation.
seed: 18
lab:
  trials: 40                 # per kick and procedure (angle, distance), each its own seeded run
robots:
  - {team: red, number: 2, x_mm: -1700, y_mm: 0, heading_deg: 0}   # (the lab tool places it)
