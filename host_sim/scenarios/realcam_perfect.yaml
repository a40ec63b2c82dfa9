# realcam_perfect.yaml - realcam.yaml's camera (issue 28) with each firmware given its robot's joint
# offsets and mounting as its calibration (camera.calibrated: a perfect calibration, the bound for
# the calibration tool's; the body's motion and the joints' noise and latency stay).
camera:
  calibrated: true
  body_motion: true
  joint_noise_deg: 0.3
  joint_offset_deg: 1.0
  joint_latency_ms: 8
  mount_deg: 0.5
  mount_mm: 1.0
