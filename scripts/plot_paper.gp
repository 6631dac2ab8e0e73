# Figures of one closed-loop run (docs/model.md §10; paper figs. 1-9
# plus the tool x tracking error and the friction estimate), PNG and SVG.
# Reads the trace that examples/paper_reproduction writes:
#   gnuplot -e "trace='results/paper/trace.csv'; outdir='results/paper/figures'; variant='nominal'" scripts/plot_paper.gp
if (!exists("trace")) trace = 'results/paper/trace.csv'
if (!exists("outdir")) outdir = 'results/paper/figures'
if (!exists("variant")) variant = 'nominal'
# Columns with no finite sample in this variant, space-separated with a space
# on each side (' x1_hat1 x1_hat2 '; paper_reproduction passes them): their
# figures are skipped, since gnuplot stops at a plot with no valid point.
if (!exists("absent")) absent = ' '
have(c) = strstrt(absent, ' ' . c . ' ') == 0

set datafile separator ','
set datafile columnheaders
set datafile missing 'nan'
set grid
set offsets graph 0, 0, 0.05, 0.05
set key top right box opaque
set xlabel 't [s]'
set style line 1 lc rgb '#1f77b4' lw 1.5
set style line 2 lc rgb '#d62728' lw 1.5
set style line 3 lc rgb '#7f7f7f' lw 1 dt 2

png(n) = sprintf("set terminal pngcairo size 1000,560 enhanced font 'DejaVu Sans,11'; set output '%s/%s.png'", outdir, n)
svg(n) = sprintf("set terminal svg size 1000,560 dynamic enhanced font 'DejaVu Sans,11'; set output '%s/%s.svg'", outdir, n)
# Draws command string P into figure n, once per format.
draw(n) = sprintf("do for [fmt=1:2] { eval (fmt == 1 ? png('%s') : svg('%s')); eval P; unset output }", n, n)

set title sprintf("Fig. 1 - joint 1 motor angle (%s)", variant) noenhanced
set ylabel 'θ_1 [rad]'
P = "plot trace using 't':'theta1' with lines ls 1 title 'θ_1'"
eval draw('fig01_motor_angle_1')

set title sprintf("Fig. 2 - joint 2 motor angle (%s)", variant) noenhanced
set ylabel 'θ_2 [rad]'
P = "plot trace using 't':'theta2' with lines ls 1 title 'θ_2'"
eval draw('fig02_motor_angle_2')

set title sprintf("Fig. 3 - joint 1 motor velocity (%s)", variant) noenhanced
set ylabel 'dθ_1/dt [rad/s]'
P = "plot trace using 't':'thetadot1' with lines ls 1 title 'dθ_1/dt'"
eval draw('fig03_motor_velocity_1')

set title sprintf("Fig. 4 - joint 2 motor velocity (%s)", variant) noenhanced
set ylabel 'dθ_2/dt [rad/s]'
P = "plot trace using 't':'thetadot2' with lines ls 1 title 'dθ_2/dt'"
eval draw('fig04_motor_velocity_2')

# Fig. 5: desired and applied normal force (top) and the force error (bottom).
P = "set multiplot layout 2,1 title sprintf('Fig. 5 - normal force (%s)', variant) noenhanced; " . \
    "set title ''; set ylabel 'force [N]'; unset xlabel; " . \
    "plot trace using 't':'F_d' with lines ls 2 title 'F_d (desired)', '' using 't':'f_n' with lines ls 1 title 'f_n (applied)'; " . \
    "set xlabel 't [s]'; set ylabel 'f_n - F_d [N]'; " . \
    "plot trace using 't':(column('f_n') - column('F_d')) with lines ls 1 title 'force error'; " . \
    "unset multiplot"
eval draw('fig05_force')
set xlabel 't [s]'

set title sprintf("Fig. 6 - joint 1 torque estimation error (%s)", variant) noenhanced
set ylabel 'x̂_{1,1} - τ_{j,1} [N m]'
P = "plot trace using 't':(column('x1_hat1') - column('tau_j1')) with lines ls 1 title 'x̂_1 - τ_j (joint 1)'"
if (have('x1_hat1')) { eval draw('fig06_torque_error_1') }

set title sprintf("Fig. 7 - joint 2 torque estimation error (%s)", variant) noenhanced
set ylabel 'x̂_{1,2} - τ_{j,2} [N m]'
P = "plot trace using 't':(column('x1_hat2') - column('tau_j2')) with lines ls 1 title 'x̂_1 - τ_j (joint 2)'"
if (have('x1_hat2')) { eval draw('fig07_torque_error_2') }

set title sprintf("Fig. 8 - joint 1 torque-derivative error (%s)", variant) noenhanced
set ylabel 'x̂_{2,1} - dτ_{j,1}/dt [N m/s]'
P = "plot trace using 't':(column('x2_hat1') - column('tau_j_dot1')) with lines ls 1 title 'x̂_2 - dτ_j/dt (joint 1)', " . \
    "0.1 with lines ls 3 title '±δ = ±0.1 N m/s', -0.1 with lines ls 3 notitle"
if (have('x2_hat1')) { eval draw('fig08_torque_derivative_error_1') }

set title sprintf("Fig. 9 - joint 2 torque-derivative error (%s)", variant) noenhanced
set ylabel 'x̂_{2,2} - dτ_{j,2}/dt [N m/s]'
P = "plot trace using 't':(column('x2_hat2') - column('tau_j_dot2')) with lines ls 1 title 'x̂_2 - dτ_j/dt (joint 2)', " . \
    "0.1 with lines ls 3 title '±δ = ±0.1 N m/s', -0.1 with lines ls 3 notitle"
if (have('x2_hat2')) { eval draw('fig09_torque_derivative_error_2') }

set title sprintf("Tool x tracking error (%s)", variant) noenhanced
set ylabel 'x - x_d [mm]'
P = "plot trace using 't':(1000 * (column('x') - column('x_d'))) with lines ls 1 title 'x - x_d'"
eval draw('fig10_x_tracking_error')

set title sprintf("Friction coefficient: estimate vs true (%s)", variant) noenhanced
set ylabel 'μ [1]'
P = "plot trace using 't':'mu' with lines ls 2 title 'μ(s) (true)'" . \
    (have('mu_hat') ? ", '' using 't':'mu_hat' with lines ls 1 title 'μ̂ (MRAC)'" : "")
eval draw('fig11_friction_estimate')
