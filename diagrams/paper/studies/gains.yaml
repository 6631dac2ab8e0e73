# The paper loop's force and tracking errors against the rigid-subsystem
# gains R (r) and Λ_r (lambda_r) and the adaptation gain Γ_r (gamma_r),
# each a number given to every entry (docs/studies.md, "The worked example").
#   blockwork sweep diagrams/paper/studies/gains.yaml --out results/gains --plot
blockwork_study: 1
name: gains
diagram: ../nominal.yaml
parameters:
  - path: controller/rigid_controller.r
    range: {from: 25, to: 100, points: 5, spacing: log}
  - path: controller/rigid_controller.lambda_r
    range: {from: 125, to: 500, points: 5, spacing: log}
  - path: controller/rigid_controller.gamma_r
    values: [0.05, 0.1, 0.2]
limits:
  max_steps: 2000000
