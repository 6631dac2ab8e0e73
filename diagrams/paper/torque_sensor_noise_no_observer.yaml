# Generated from the C++ build (diagrams/paper_closed_loop.cc) by examples/paper_files;
# do not edit: run `paper_files --out diagrams/paper` (ctest paper_files_current checks it).
# torque_sensor_noise with no_observer (DerivativeFilter, ω_f = 5e4)
blockwork: 1
base: nominal.yaml
remove:
  - robot_environment/torque_noise
  - controller/observer
add:
  - name: robot_environment/torque_noise
    type: gaussian_noise
    parameters:
      std: [0.05, 0.05]
      period: 0.001
      seed: 20240611
      offset: 0
      size: 2
  - name: controller/tau_j_filter
    type: derivative_filter
    parameters:
      size: 2
      omega_f: 50000
connect:
  - "robot_environment/torque_noise.y -> robot_environment/torque_sensor.u1"
  - "controller/tau_j_filter.yd -> controller/joint_torque_controller.tau_j_dot"
  - "controller.tau_j_meas -> controller/tau_j_filter.u"
export_outputs:
  - {name: controller.x1_hat, from: controller/tau_j_filter.y}
  - {name: controller.x2_hat, from: controller/tau_j_filter.yd}
simulation:
  atol_by_path: {}
