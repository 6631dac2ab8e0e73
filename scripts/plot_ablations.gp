# Overlay figures of the ablations (docs/model.md §11): tool x tracking error and
# normal-force error of every variant, log scale, PNG and SVG.
#   gnuplot -e "dir='results/paper'; variants='nominal no_observer ...'; outdir='results/paper/figures'" scripts/plot_ablations.gp
# Reads dir/<variant>/trace.csv.
if (!exists("dir")) dir = 'results/paper'
if (!exists("outdir")) outdir = dir.'/figures'
if (!exists("variants")) variants = 'nominal'

set datafile separator ','
set datafile columnheaders
set datafile missing 'nan'
set grid
set key outside right top box
set xlabel 't [s]'
set logscale y
set format y '10^{%T}'
array colors[10] = ['#1f77b4', '#d62728', '#2ca02c', '#ff7f0e', '#9467bd', '#8c564b', '#e377c2', '#7f7f7f', '#bcbd22', '#17becf']
file(v) = sprintf('%s/%s/trace.csv', dir, v)
color(i) = colors[(i - 1) % 10 + 1]
dash(i) = (i > 5) ? 2 : 1  # solid for the first five variants, dashed after

png(n) = sprintf("set terminal pngcairo size 1200,600 enhanced font 'DejaVu Sans,11'; set output '%s/%s.png'", outdir, n)
svg(n) = sprintf("set terminal svg size 1200,600 dynamic enhanced font 'DejaVu Sans,11'; set output '%s/%s.svg'", outdir, n)
draw(n) = sprintf("do for [fmt=1:2] { eval (fmt == 1 ? png('%s') : svg('%s')); eval P; unset output }", n, n)

set title 'Ablations: tool x tracking error |x - x_d|'
set ylabel '|x - x_d| [m]'
P = "plot for [i=1:words(variants)] file(word(variants, i)) using 't':(abs(column('x') - column('x_d'))) with lines lw 1.2 lc rgb color(i) dashtype dash(i) title word(variants, i) noenhanced"
eval draw('ablation_x_error')

set title 'Ablations: normal force error |f_n - F_d|'
set ylabel '|f_n - F_d| [N]'
P = "plot for [i=1:words(variants)] file(word(variants, i)) using 't':(abs(column('f_n') - column('F_d'))) with lines lw 1.2 lc rgb color(i) dashtype dash(i) title word(variants, i) noenhanced"
eval draw('ablation_force_error')
