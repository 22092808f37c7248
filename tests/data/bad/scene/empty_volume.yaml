name: tiny
calibration: calib/cameras.yaml
frames: "frames/{camera}/{frame:06d}.png"
background: "background/{camera}/{frame:06d}.png"
frame_range: [0, 2]
background_range: [0, 1]
fps: 25
ground_z: 0.0
volume:
  min: [-0.5, -0.5, 0.0]
  max: [-0.5, 0.5, 1.0]
voxel_size: 0.1
