# Generated from the C++ build (diagrams/paper_closed_loop.cc) by examples/paper_files;
# do not edit: run `paper_files --out diagrams/paper` (ctest paper_files_current checks it).
# no_observer with ω_f = 1000 rad/s (below the ≈2.4e4 stability limit of docs/model.md §11) (expected to diverge)
blockwork: 1
base: nominal.yaml
remove:
  - controller/observer
add:
  - name: controller/tau_j_filter
    type: derivative_filter
    parameters:
      size: 2
      omega_f: 1000
connect:
  - "controller/tau_j_filter.yd -> controller/joint_torque_controller.tau_j_dot"
  - "controller.tau_j_meas -> controller/tau_j_filter.u"
export_outputs:
  - {name: controller.x1_hat, from: controller/tau_j_filter.y}
  - {name: controller.x2_hat, from: controller/tau_j_filter.yd}
simulation:
  atol_by_path: {}
