# Generated from the C++ build (diagrams/paper_closed_loop.cc) by examples/paper_files;
# do not edit: run `paper_files --out diagrams/paper` (ctest paper_files_current checks it).
# F̂_t := 0 (MRAC out of the loop, still estimating)
blockwork: 1
base: nominal.yaml
disconnect:
  - "controller/friction_mrac.Ft_hat -> controller/rigid_controller.Ft_hat"
add:
  - name: controller/Ft_hat_zero
    type: constant
    parameters:
      value: [0, 0]
connect:
  - "controller/Ft_hat_zero.y -> controller/rigid_controller.Ft_hat"
