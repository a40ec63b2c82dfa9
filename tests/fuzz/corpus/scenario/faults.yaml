seed: 5
physics: {dt_us: 500}
radio: {loss: 0.3, delay_ms: 200, duplicate: 0.2}
camera: {render: true, drop_rate: 0.2, freeze_rate: 0.2, y_noise: 10}
kicks:
  forward: {zone_x0_mm: 100, zone_x1_mm: 300, zone_y0_mm: -80, zone_y1_mm: 80, duration_s: 1}
robots:
  - {team: red, number: 1, x_mm: -1950, y_mm: 0, heading_deg: 0, camera_drop_rate: 0.5}
  - {team: blue, number: 4, x_mm: 500, y_mm: 0, heading_deg: 180, camera_freeze_rate: 0.8}
output: {picture_every_s: 1, train_every_s: 1}
