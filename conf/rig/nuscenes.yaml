# The nuScenes six-camera rig (CAM_* names and order of the nuScenes devkit), mounted on the ego car.
# Frame of the mounts: the ego frame, origin at the vehicle's reference point, here nuScenes' (the ego
# frame of its calibration: the rear axle on the ground), x forward, y left, z up (metres);
# yaw in degrees, counter-clockwise (left) positive, 0 = looking forward; cameras are level.
# fov_deg is the horizontal field of view; native_size [H, W] is the sensor's image size before the
# data config resizes it (intrinsics follow the resize).
name: nuscenes
lidar: {x: 0.94, y: 0.0, z: 1.84}   # LIDAR_TOP: origin of the planning frame (x right, y forward, z up)
cameras:
  - {name: CAM_FRONT,       x: 1.70, y: 0.016, z: 1.51, yaw_deg: 0.0,    fov_deg: 70.0,  native_size: [900, 1600]}
  - {name: CAM_FRONT_RIGHT, x: 1.55, y: -0.49, z: 1.50, yaw_deg: -55.0,  fov_deg: 70.0,  native_size: [900, 1600]}
  - {name: CAM_FRONT_LEFT,  x: 1.52, y: 0.49,  z: 1.51, yaw_deg: 55.0,   fov_deg: 70.0,  native_size: [900, 1600]}
  - {name: CAM_BACK,        x: 0.03, y: 0.003, z: 1.57, yaw_deg: 180.0,  fov_deg: 110.0, native_size: [900, 1600]}
  - {name: CAM_BACK_LEFT,   x: 1.04, y: 0.48,  z: 1.56, yaw_deg: 110.0,  fov_deg: 70.0,  native_size: [900, 1600]}
  - {name: CAM_BACK_RIGHT,  x: 1.05, y: -0.48, z: 1.56, yaw_deg: -110.0, fov_deg: 70.0,  native_size: [900, 1600]}
