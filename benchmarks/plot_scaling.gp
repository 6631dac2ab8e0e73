# Scaling figure of docs/performance.md (benchmarks/run_all.sh sets dir, out).
set terminal pngcairo size 1500,460 font ",10"
set output out
set multiplot layout 1,3
set logscale xy
set grid
set key top left

set title "Framework overhead: chain of N leaves"
set xlabel "N (leaves)"
set ylabel "CPU time per leaf per evaluation [ns]"
f = dir."/framework_overhead.tsv"
plot f using ((strcol(1) eq "Output" && strcol(2) eq "diagram") ? $3 : NaN):($4/$3) w lp t "outputs, diagram", \
     f using ((strcol(1) eq "Output" && strcol(2) eq "diagram") ? $3 : NaN):($5/$3) w lp t "outputs, hand-written loop", \
     f using ((strcol(1) eq "Lags" && strcol(2) eq "diagram") ? $3 : NaN):($4/$3) w lp t "lag derivatives, diagram", \
     f using ((strcol(1) eq "Lags" && strcol(2) eq "diagram") ? $3 : NaN):($5/$3) w lp t "lag derivatives, hand-written loop"

set title "Build + context: N Gain blocks"
set xlabel "N (blocks)"
set ylabel "CPU time [ms]"
g = dir."/scale.tsv"
plot g using ((strcol(1) eq "Build" && strcol(2) eq "diagram") ? $3 : NaN):($4/1e6) w lp t "flat diagram", \
     g using ((strcol(1) eq "Build" && strcol(2) eq "nested3") ? $3 : NaN):($4/1e6) w lp t "nested 3 levels", \
     g using ((strcol(1) eq "Build" && strcol(2) eq "diagram") ? $3 : NaN):($5/1e6) w lp t "constructing the blocks only", \
     g using ((strcol(1) eq "Build" && strcol(2) eq "diagram") ? $3 : NaN):($3*2e-2) w l dt 2 lc rgb "gray" t "goal: 2 s at 100,000, linear"

set title "Stiff chain of N lags, CVODE BDF to t = 1 s"
set xlabel "N (states)"
set ylabel "CPU time per step [us]"
s = dir."/stiff.dat"
plot s using ((strcol(2) eq "banded") ? $1 : NaN):($5/$6/1e3) w lp t "dense", \
     s using ((strcol(2) eq "banded") ? $1 : NaN):($3/$4/1e3) w lp t "banded", \
     s using ((strcol(2) eq "klu") ? $1 : NaN):($3/$4/1e3) w lp t "KLU (sparse)"
unset multiplot
