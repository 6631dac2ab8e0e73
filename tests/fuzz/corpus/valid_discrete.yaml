blockwork: 1
name: discrete
blocks:
  - {name: st, type: step, parameters: {step_time: 0.05, initial_value: 0, final_value: 1, size: 1}}
  - {name: zoh, type: zero_order_hold, parameters: {period: 0.01, offset: 0, size: 1}}
  - {name: z, type: unit_delay, parameters: {period: 0.01, initial_value: 0}}
  - {name: delay, type: discrete_time_delay, parameters: {period: 0.01, delay_steps: 3}}
  - {name: der, type: discrete_derivative, parameters: {period: 0.01, suppress_initial_transient: 1}}
  - {name: int, type: discrete_integrator, parameters: {period: 0.01, gain: 2, method: trapezoidal, lower: -1, upper: 1}}
  - {name: dpid, type: discrete_pid, parameters: {period: 0.01, kp: 1, ki: 0.5, kd: 0.01, method: backward_euler, anti_windup: clamping, lower: -2, upper: 2}}
  - {name: dtf, type: transfer_function, parameters: {num: [0.5, 0], den: [1, -0.5], period: 0.01}}
  - {name: log, type: signal_logger, parameters: {size: 1, period: 0.02}}
  - {name: stop, type: range_stop, parameters: {lower: -10, upper: 10}}
connections:
  - "st.y -> zoh.u"
  - "zoh.y -> z.u"
  - "z.y -> delay.u"
  - "delay.y -> der.u"
  - "der.y -> int.u"
  - "int.y -> dpid.e"
  - "dpid.y -> dtf.u"
  - "dtf.y -> log.u"
  - "dtf.y -> stop.u"
simulation:
  integrator: bdf
  max_step: 0.05
  t_final: 0.5
