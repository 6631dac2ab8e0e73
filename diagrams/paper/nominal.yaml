# Generated from the C++ build (diagrams/paper_closed_loop.cc) by examples/paper_files;
# do not edit: run `paper_files --out diagrams/paper` (ctest paper_files_current checks it).
# the paper's closed loop (docs/model.md §1–§9)
# blockwork diagram file (docs/diagram-files.md)
blockwork: 1
name: paper_closed_loop
blocks:
  - name: robot_environment
    diagram:
      blocks:
        - name: arm
          type: flexible_joint_arm
          parameters:
            m1: 26.3
            m2: 15
            l1: 0.44
            l2: 0.38
            g0: 9.81
            Hm: [1, 1]
            Kj: [100, 100]
            q0: [-1.520654862543559, 1.6246501056027376]
            qd0: [0, 0]
            theta0: [-0.8751574590435426, 2.1807991150133748]
            thetad0: [0, 0]
        - name: contact
          type: contact_force_sensor
          parameters:
            y_s: -0.4
            K_s: 100
        - name: friction
          type: stribeck_friction
          parameters:
            mu_s: 0.2
            mu_c: 0.15
            rho: 1
            k: 10
            sign_mode: tanh
            eps_v: 0.001
        - name: force_sum
          type: adder
          parameters:
            size: 2
            signs: "++"
        - name: torque_sensor
          type: adder
          parameters:
            size: 2
            signs: "++"
        - name: torque_noise
          type: constant
          parameters:
            value: [0, 0]
      connections:
        - "arm.x -> contact.x"
        - "arm.xd -> friction.xd"
        - "contact.F_n -> friction.F_n"
        - "contact.F_n -> force_sum.u0"
        - "friction.F_t -> force_sum.u1"
        - "force_sum.y -> arm.F_s"
        - "arm.tau_j -> torque_sensor.u0"
        - "torque_noise.y -> torque_sensor.u1"
      inputs:
        - {name: u, to: arm.u}
      outputs:
        - {name: q, from: arm.q}
        - {name: qd, from: arm.qd}
        - {name: qdd, from: arm.qdd}
        - {name: theta, from: arm.theta}
        - {name: thetad, from: arm.thetad}
        - {name: tau_j, from: arm.tau_j}
        - {name: x, from: arm.x}
        - {name: xd, from: arm.xd}
        - {name: xdd, from: arm.xdd}
        - {name: tau_j_dot, from: arm.tau_j_dot}
        - {name: F_n, from: contact.F_n}
        - {name: contact, from: contact.contact}
        - {name: F_t, from: friction.F_t}
        - {name: mu, from: friction.mu}
        - {name: F_s, from: force_sum.y}
        - {name: tau_j_meas, from: torque_sensor.y}
  - name: controller
    diagram:
      blocks:
        - name: reference
          type: hybrid_reference
          parameters:
            x0: 0.4
            A_x: 0.05
            T_x: 1.5
            a_f: -2
            T_f: 10
            t1: 2.5
            t2: 7.5
            y_s: -0.4
            K_s: 100
            force_repeats: 1
        - name: rigid_controller
          type: rigid_subsystem_controller
          parameters:
            m1: 26.3
            m2: 15
            l1: 0.44
            l2: 0.38
            g0: 9.81
            sigma: [1, 0]
            k_s: 100
            lambda_r: [250, 250]
            r: [50, 50]
            gamma_r: [0.1, 0.1, 0.1, 0.1, 0.1]
            p_hat0_scale: 0.8
        - name: tau_md_filter
          type: derivative_filter
          parameters:
            size: 2
            omega_f: 1000
        - name: joint_torque_controller
          type: joint_torque_controller
          parameters:
            h_m_hat: [1.2, 1.2]
            a_hat: [0.012, 0.012]
            d_h: [0.22, 0.22]
            d_a: [0.0022, 0.0022]
            p_j: [250, 250]
            lambda_j: [200, 200]
            n_j: [200, 200]
            t_m: [10, 10]
            phi_j: 1
        - name: observer
          type: sliding_observer
          parameters:
            gamma_1: [20, 20]
            lambda_0: [40, 40]
            delta_gain: [210, 210]
            k1: 2
            k2: 100
            delta: 0.1
            phi: 1
            eps_o: 0.001
            c_u: .inf
            h_m_hat: [1.2, 1.2]
            a_hat: [0.012, 0.012]
            d_h: [0.22, 0.22]
            d_a: [0.0022, 0.0022]
        - name: friction_mrac
          type: friction_mrac
          parameters:
            rho_f: 50
            eta: 100
            f_min: 0.05
            v_min: 0.005
            mu_hat0: 0.1
            lambda_hat0: 1
            rho_hat0: 0.5
            k_hat0: 5
            sign_mode: tanh
            eps_v: 0.001
            locate_guard_switches: 1
      connections:
        - "reference.x_d -> rigid_controller.x_d"
        - "reference.xd_d -> rigid_controller.xd_d"
        - "reference.xdd_d -> rigid_controller.xdd_d"
        - "friction_mrac.Ft_hat -> rigid_controller.Ft_hat"
        - "rigid_controller.s_r_prime -> friction_mrac.s_r_prime"
        - "rigid_controller.tau_md -> tau_md_filter.u"
        - "rigid_controller.tau_md -> joint_torque_controller.tau_md"
        - "tau_md_filter.yd -> joint_torque_controller.tau_md_dot"
        - "tau_md_filter.ydd -> joint_torque_controller.tau_md_ddot"
        - "observer.x2_hat -> joint_torque_controller.tau_j_dot"
        - "joint_torque_controller.u -> observer.u"
      inputs:
        - {name: q, to: rigid_controller.q}
        - {name: qd, to: rigid_controller.qd}
        - {name: F_n, to: rigid_controller.F_n}
        - {name: qdd, to: [joint_torque_controller.qdd, observer.qdd]}
        - {name: tau_j_meas, to: [joint_torque_controller.tau_j, observer.tau_j]}
        - {name: xd, to: friction_mrac.xd}
        - {name: xdd, to: friction_mrac.xdd}
        - {name: F_s, to: friction_mrac.F_s}
      outputs:
        - {name: u, from: joint_torque_controller.u}
        - {name: tau_md, from: rigid_controller.tau_md}
        - {name: s_r_prime, from: rigid_controller.s_r_prime}
        - {name: x_d, from: reference.x_d}
        - {name: F_d, from: reference.F_d}
        - {name: x1_hat, from: observer.x1_hat}
        - {name: x2_hat, from: observer.x2_hat}
        - {name: mu_hat, from: friction_mrac.mu_hat}
        - {name: Ft_hat, from: friction_mrac.Ft_hat}
        - {name: p_hat, from: rigid_controller.p_hat}
connections:
  - "robot_environment.q -> controller.q"
  - "robot_environment.qd -> controller.qd"
  - "robot_environment.F_n -> controller.F_n"
  - "robot_environment.qdd -> controller.qdd"
  - "robot_environment.tau_j_meas -> controller.tau_j_meas"
  - "robot_environment.xd -> controller.xd"
  - "robot_environment.xdd -> controller.xdd"
  - "robot_environment.F_s -> controller.F_s"
  - "controller.u -> robot_environment.u"
simulation:
  integrator: bdf
  rtol: 1e-07
  atol: 1e-09
  atol_by_path:
    controller/observer: 1e-06
  t_final: 10
  state_limit: 1e+06
  max_steps: 5000000
  max_nonlinear_iterations: 10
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
    - controller.x1_hat
    - controller.x2_hat
    - controller.u
    - controller.tau_md
    - controller.mu_hat
    - controller.p_hat
    - robot_environment.tau_j_dot
metrics:
  - {name: x_error_max, kind: max_abs, of: "robot_environment.x[0]", minus: "controller.x_d[0]", window: [1, 10], components: max}
  - {name: x_error_rms, kind: rms, of: "robot_environment.x[0]", minus: "controller.x_d[0]", window: [1, 10], components: max}
  - {name: force_error_max, kind: max_abs, of: "robot_environment.F_n[1]", minus: "controller.F_d[0]", window: [1, 10], components: max}
  - {name: force_error_rms, kind: rms, of: "robot_environment.F_n[1]", minus: "controller.F_d[0]", window: [1, 10], components: max}
  - {name: tau_dot_error_max, kind: max_abs, of: controller.x2_hat, minus: robot_environment.tau_j_dot, window: [1, 10], components: max}
  - {name: tau_dot_error_rms, kind: rms, of: controller.x2_hat, minus: robot_environment.tau_j_dot, window: [1, 10], components: max}
  - {name: max_abs_u_1_10, kind: max_abs, of: controller.u, window: [1, 9.9995], components: max}
