# match.yaml - the match `make match` plays: default.yaml's teams and field (every key not
# given here is default.yaml's) with the referee on: two halves of 10 minutes, the league's
# game states, kick-offs, placement and penalties (host_sim/referee.h). The game ends when the
# second half is finished; duration_s is only the cap.
seed: 1
duration_s: 3600
referee:
  on: true
output:
  picture_every_s: 120       # camera sheets every two minutes (the field view is in the video)
