# Generated from the C++ build (diagrams/paper_closed_loop.cc) by examples/paper_files;
# do not edit: run `paper_files --out diagrams/paper` (ctest paper_files_current checks it).
# Γ_r = 0 (p̂ frozen at 0.8 p)
blockwork: 1
base: nominal.yaml
set:
  controller/rigid_controller.gamma_r: [0, 0, 0, 0, 0]
