# Generated from the C++ build (diagrams/paper_closed_loop.cc) by examples/paper_files;
# do not edit: run `paper_files --out diagrams/paper` (ctest paper_files_current checks it).
# diagnostic (not in docs/model.md §11): p̂(0) = p, the rigid controller's model exact
blockwork: 1
base: nominal.yaml
set:
  controller/rigid_controller.p_hat0_scale: 1
