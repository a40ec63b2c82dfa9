# realcam_calib.yaml - realcam.yaml's camera (issue 28) with each robot's firmware given the
# calibration the tool estimated for it: `make camcalib` writes build/camcalib/robot_{0..7}.txt
# from realcam.yaml's robots and seed (tools/camcalib). Paths are from the source tree's top.
camera:
  body_motion: true
  joint_noise_deg: 0.3
  joint_offset_deg: 1.0
  joint_latency_ms: 8
  mount_deg: 0.5
  mount_mm: 1.0
  calib_file: build/camcalib/robot_{robot}.txt
