# Generated from the C++ build (diagrams/paper_closed_loop.cc) by examples/paper_files;
# do not edit: run `paper_files --out diagrams/paper` (ctest paper_files_current checks it).
# Gaussian noise (0.05 N m, 1 kHz, held) on the measured τ_j, observer uncapped (c_u = ∞) (expected to diverge)
blockwork: 1
base: nominal.yaml
remove:
  - robot_environment/torque_noise
add:
  - name: robot_environment/torque_noise
    type: gaussian_noise
    parameters:
      std: [0.05, 0.05]
      period: 0.001
      seed: 20240611
      offset: 0
      size: 2
connect:
  - "robot_environment/torque_noise.y -> robot_environment/torque_sensor.u1"
