# realcam_calib.yaml - realcam.yaml's camera (issue 28) with each robot's firmware given the
# calibration the tool estimated for it: `make camcalib CAMCALIB_SEED=S` writes build/camcalib/seed_S/
# robot_{0..7}.txt for the robots of a game of seed S (tools/camcalib), one seed at a time; a game
# of a seed without its files stops with a message. Paths are from the source tree's top.
camera:
  body_motion: true
  joint_noise_deg: 0.3
  joint_offset_deg: 1.0
  joint_latency_ms: 8
  mount_deg: 0.5
  mount_mm: 1.0
  calib_file: build/camcalib/seed_{seed}/robot_{robot}.txt
