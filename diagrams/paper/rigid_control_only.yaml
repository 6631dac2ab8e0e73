# Generated from the C++ build (diagrams/paper_closed_loop.cc) by examples/paper_files;
# do not edit: run `paper_files --out diagrams/paper` (ctest paper_files_current checks it).
# u := τ_md (no joint torque loop, no observer) (expected to diverge)
blockwork: 1
base: nominal.yaml
remove:
  - controller/tau_md_filter
  - controller/joint_torque_controller
  - controller/observer
disconnect:
  - "robot_environment.qdd -> controller.qdd"
  - "robot_environment.tau_j_meas -> controller.tau_j_meas"
export_outputs:
  - {name: controller.u, from: controller/rigid_controller.tau_md}
simulation:
  atol_by_path: {}
log:
  period: 0.001
  ports:
    - robot_environment.q
    - robot_environment.qd
    - robot_environment.theta
    - robot_environment.thetad
    - robot_environment.tau_j
    - robot_environment.tau_j_meas
    - robot_environment.x
    - robot_environment.xd
    - robot_environment.F_n
    - robot_environment.F_t
    - robot_environment.mu
    - robot_environment.contact
    - controller.x_d
    - controller.F_d
    - controller.u
    - controller.tau_md
    - controller.mu_hat
    - controller.p_hat
    - robot_environment.tau_j_dot
remove_metrics:
  - tau_dot_error_max
  - tau_dot_error_rms
