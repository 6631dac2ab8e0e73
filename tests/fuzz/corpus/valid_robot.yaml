blockwork: 1
name: robot_on_surface
blocks:
  - {name: torque, type: constant, parameters: {value: [0.5, -0.2]}}
  - name: robot
    diagram:
      blocks:
        - {name: arm, type: flexible_joint_arm, parameters: {Kj: 150, q0: [-1.52, 1.62], m1: 1.5, l2: 0.4}}
        - {name: sensor, type: contact_force_sensor, parameters: {y_s: 0.3, K_s: 10000}}
        - {name: friction, type: stribeck_friction, parameters: {mu_s: 0.3, mu_c: 0.2, sign_mode: tanh, eps_v: 0.001}}
        - {name: force, type: adder, parameters: {signs: "++", size: 2}}
      connections:
        - "arm.x -> sensor.x"
        - "arm.xd -> friction.xd"
        - "sensor.F_n -> friction.F_n"
        - "sensor.F_n -> force.u0"
        - "friction.F_t -> force.u1"
        - "force.y -> arm.F_s"
      inputs:
        - {name: u, to: arm.u}
      outputs:
        - {name: x, from: arm.x}
        - {name: qdd, from: arm.qdd}
        - {name: F_s, from: force.y}
  - {name: ref, type: hybrid_reference}
  - {name: filt, type: derivative_filter, parameters: {size: 2, omega_f: 100}}
  - {name: obs, type: sliding_observer}
  - {name: mrac, type: friction_mrac, parameters: {sign_mode: exact}}
  - {name: ctrl, type: rigid_subsystem_controller, parameters: {p_hat0: [1, 2, 3, 4, 5]}}
  - {name: jtc, type: joint_torque_controller}
  - {name: zero, type: constant, parameters: {value: [0, 0]}}
connections:
  - "torque.y -> robot.u"
  - "robot.x -> filt.u"
  - "zero.y -> obs.tau_j"
  - "torque.y -> obs.u"
  - "robot.qdd -> obs.qdd"
  - "filt.y -> mrac.xd"
  - "filt.yd -> mrac.xdd"
  - "robot.F_s -> mrac.F_s"
  - "zero.y -> mrac.s_r_prime"
  - "zero.y -> ctrl.q"
  - "zero.y -> ctrl.qd"
  - "ref.x_d -> ctrl.x_d"
  - "ref.xd_d -> ctrl.xd_d"
  - "ref.xdd_d -> ctrl.xdd_d"
  - "robot.F_s -> ctrl.F_n"
  - "mrac.Ft_hat -> ctrl.Ft_hat"
  - "obs.x1_hat -> jtc.tau_j"
  - "obs.x2_hat -> jtc.tau_j_dot"
  - "ctrl.tau_md -> jtc.tau_md"
  - "zero.y -> jtc.tau_md_dot"
  - "zero.y -> jtc.tau_md_ddot"
  - "robot.qdd -> jtc.qdd"
outputs:
  - {name: u, from: jtc.u}
simulation:
  integrator: bdf
  rtol: 1e-6
  atol: 1e-8
  t_final: 0.1
  state_limit: 1e6
  initial_state:
    robot/arm: [-1.52, 1.62, 0, 0, -1.52, 1.62, 0, 0]
  atol_by_path:
    robot: 1e-9
log:
  period: 0.01
  ports: [robot.x, robot/sensor.F_n, jtc.u]
metrics:
  - {name: force_error, kind: max_abs, of: "robot/sensor.F_n[1]", window: [0.05, 0.1]}
