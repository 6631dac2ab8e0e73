# Generated from the C++ build (diagrams/paper_closed_loop.cc) by examples/paper_files;
# do not edit: run `paper_files --out diagrams/paper` (ctest paper_files_current checks it).
# F̂_t := measured tangential force [F_s,x, 0]
blockwork: 1
base: nominal.yaml
disconnect:
  - "controller/friction_mrac.Ft_hat -> controller/rigid_controller.Ft_hat"
add:
  - name: controller/tangential_part
    type: gain
    parameters:
      matrix: {rows: 2, cols: 2, data: [1, 0, 0, 0]}
connect:
  - "controller/tangential_part.y -> controller/rigid_controller.Ft_hat"
  - "controller.F_s -> controller/tangential_part.u"
