name: tiny
calibration: calib/cameras.yaml
frames: "frames/{camera}/{frame:06d}.png"
background: "b.png"
frame_range: [0, 5]
volume:
  min: [-0.5, -0.5, 0.0]
  max: [0.5, 0.5, 1.0]
voxel_size: 0.1
