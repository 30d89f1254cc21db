# Parameters of grasp_vision hand_camera_vision. SI units, radians.
/**:
  ros__parameters:
    use_depth: true                 # wait for hand_camera/depth/image_raw of each image
    table_frame: table
    table_height: 0.0               # m
    object_height: 0.01             # m, top height assumed when there is no depth
    metric_resolution: 0.0005       # m per cell of the top-view grid
    contour_tolerance: 0.0005       # m, contour simplification into straight segments
    segmentation:
      method: auto                  # auto (depth when present), depth, colour
      height_threshold: 0.003       # m above the table
      colour_min_contrast: 25.0     # grey levels
      min_area_px: 80
    tree:
      smoothing: 0.001              # m
      spur_ratio: 1.6
      min_spur_fraction: 0.08
      min_branch: 0.002             # m
