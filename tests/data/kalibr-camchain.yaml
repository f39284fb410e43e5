# The shape of Kalibr's camera chain, as Kalibr's wiki gives it ("Yaml
# formats": camchain.yaml and camchain-imucam.yaml; "Supported models"):
# for each camera camN its camera_model and intrinsics, distortion_model and
# distortion_coeffs, resolution, T_cam_imu (camera from IMU), T_cn_cnm1
# (camera n from camera n - 1, from cam1 on), timeshift_cam_imu,
# cam_overlaps and rostopic. Written for sewerrt's tests (tests/export_layout.py
# compares the keys, nesting, types and array lengths of sewerrt's export
# with it); the numbers are made up, not a real calibration.
cam0:
  camera_model: pinhole
  intrinsics: [458.5, 457.25, 367.0, 248.5]
  distortion_model: radtan
  distortion_coeffs: [-0.28, 0.07, 0.0002, 1.5e-05]
  resolution: [752, 480]
  T_cam_imu:
  - [0.0148, -0.9998, 0.0041, 0.0652]
  - [0.9996, 0.0150, 0.0257, -0.0207]
  - [-0.0258, 0.0037, 0.9997, -0.0081]
  - [0.0, 0.0, 0.0, 1.0]
  timeshift_cam_imu: 0.0
  cam_overlaps: [1]
  rostopic: /cam0/image_raw
cam1:
  camera_model: pinhole
  intrinsics: [457.5, 456.0, 379.25, 255.0]
  distortion_model: radtan
  distortion_coeffs: [-0.28, 0.07, -0.0001, -3.5e-05]
  resolution: [752, 480]
  T_cam_imu:
  - [0.0126, -0.9998, 0.0102, -0.0446]
  - [0.9997, 0.0128, 0.0228, -0.0211]
  - [-0.0229, 0.0099, 0.9997, -0.0060]
  - [0.0, 0.0, 0.0, 1.0]
  T_cn_cnm1:
  - [1.0, 0.0023, 0.0004, -0.1101]
  - [-0.0023, 0.9999, 0.0141, 0.0004]
  - [-0.0004, -0.0141, 0.9999, -0.0009]
  - [0.0, 0.0, 0.0, 1.0]
  timeshift_cam_imu: 0.0
  cam_overlaps: [0]
  rostopic: /cam1/image_raw
