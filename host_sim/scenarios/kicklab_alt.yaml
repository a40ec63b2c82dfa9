# kicklab_alt.yaml - the kick lab with another hidden truth (make kick-lab-check): the learned
# library must follow the simulator's kicks, not the report's numbers (the firmware never reads
# the truth). Forward at 15 deg right and 1.4 m, head right at 45 deg, hard head left at
# -60 deg and 2.6 m; the others as default.yaml.
seed: 1818
lab:
  trials: 40
kicks:
  forward:         {angle_deg: 15,  angle_sigma_deg: 8,  dist_mm: 1400, dist_sigma_mm: 210,
                    zone_x0_mm: 150, zone_x1_mm: 290, zone_y0_mm: -70, zone_y1_mm: 70, duration_s: 0.6}
  head_right:      {angle_deg: 45,  angle_sigma_deg: 10, dist_mm: 1640, dist_sigma_mm: 250,
                    zone_x0_mm: 170, zone_x1_mm: 300, zone_y0_mm: -110, zone_y1_mm: 110, duration_s: 0.5}
  hard_head_left:  {angle_deg: -60, angle_sigma_deg: 10, dist_mm: 2600, dist_sigma_mm: 390,
                    zone_x0_mm: 170, zone_x1_mm: 300, zone_y0_mm: -110, zone_y1_mm: 110, duration_s: 0.5}
robots:
  - {team: red, number: 2, x_mm: -1700, y_mm: 0, heading_deg: 0}
