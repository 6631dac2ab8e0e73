# Generated from the C++ build (diagrams/paper_closed_loop.cc) by examples/paper_files;
# do not edit: run `paper_files --out diagrams/paper` (ctest paper_files_current checks it).
# torque_sensor_noise with the observer's |u − x_1| capped at c_u = T_m = 10 N m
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
set:
  controller/observer.c_u: 10
