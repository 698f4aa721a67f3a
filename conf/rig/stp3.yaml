# The four-camera CARLA rig of the paper's closed-loop setting (ST-P3: front, front-left, front-right,
# back). Same fields as conf/rig/nuscenes.yaml; the ego frame's origin is the vehicle's reference
# point, here the CARLA vehicle actor's origin (not the rear axle: CAM_BACK at x = -1.6 m sits inside
# the car from there), x forward, y left, z up (metres), yaw in degrees counter-clockwise (left)
# positive, cameras level.
# Mounts and FOVs are this project's choice for a car of CARLA's Lincoln MKZ size (the paper does not
# list them); a CARLA agent converts them to CARLA's left-handed sensor transforms (y right, yaw right).
name: stp3
lidar: {x: 1.3, y: 0.0, z: 2.5}
cameras:
  - {name: CAM_FRONT,       x: 1.3, y: 0.0, z: 2.3, yaw_deg: 0.0,   fov_deg: 100.0, native_size: [600, 800]}
  - {name: CAM_FRONT_LEFT,  x: 1.3, y: 0.0, z: 2.3, yaw_deg: 60.0,  fov_deg: 100.0, native_size: [600, 800]}
  - {name: CAM_FRONT_RIGHT, x: 1.3, y: 0.0, z: 2.3, yaw_deg: -60.0, fov_deg: 100.0, native_size: [600, 800]}
  - {name: CAM_BACK,        x: -1.6, y: 0.0, z: 2.3, yaw_deg: 180.0, fov_deg: 100.0, native_size: [600, 800]}
