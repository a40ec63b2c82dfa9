# tournament.yaml - the games `make tournament` plays: default.yaml's teams and field (every key
# not given here is default.yaml's) with the referee on, as a match is played: two halves of
# 150 s (five minutes of play), kick-offs, placement at SET and the league's penalties. The game
# ends when the second half is finished; duration_s is only the cap.
seed: 1
duration_s: 3600
referee:
  on: true
  half_s: 150
