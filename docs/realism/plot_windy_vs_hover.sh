#!/bin/bash
# Homework problem 4's six plots for scenes/windy.yaml (solid) over the ideal scenes/hover.yaml
# (dashed), in one picture: docs/realism/windy_vs_hover.png.
# Usage: docs/realism/plot_windy_vs_hover.sh WINDY_DIR HOVER_DIR OUT.png  (the output folders of
#   hummingbird run scenes/windy.yaml and hummingbird run scenes/hover.yaml)
windy=$1/state.csv; hover=$2/state.csv; out=$3
gnuplot <<GP
set terminal pngcairo size 1400,1300 font ",10"
set output '$out'
set datafile separator ','
set key outside right top
set grid
set multiplot layout 3,2 title "windy (solid: tau = 5 ms, drag, 3 m/s wind + gusts, noise, 1 period delay) against hover (dashed: ideal)"
panel(t, yl) = 0
set xlabel 't (s)'
set title 'position o (m, frame 0, z down)'; set ylabel 'm'
plot for [c=2:4] '$windy' u 1:c skip 1 w l lw 1.5 lc c-1 t sprintf('o%d', c-1), \
     for [c=2:4] '$hover' u 1:c skip 1 w l dt 2 lc c-1 notitle
set title 'orientation theta (rad, ZYX)'; set ylabel 'rad'
plot for [c=5:7] '$windy' u 1:c skip 1 w l lw 1.5 lc c-4 t sprintf('theta%d', c-4), \
     for [c=5:7] '$hover' u 1:c skip 1 w l dt 2 lc c-4 notitle
set title 'velocity v (m/s, frame 0)'; set ylabel 'm/s'
plot for [c=8:10] '$windy' u 1:c skip 1 w l lw 1.5 lc c-7 t sprintf('v%d', c-7), \
     for [c=8:10] '$hover' u 1:c skip 1 w l dt 2 lc c-7 notitle
set title 'angular velocity w (rad/s, frame 1)'; set ylabel 'rad/s'
plot for [c=11:13] '$windy' u 1:c skip 1 w l lw 1.5 lc c-10 t sprintf('w%d', c-10), \
     for [c=11:13] '$hover' u 1:c skip 1 w l dt 2 lc c-10 notitle
set title 'input u (N m, N)'; set ylabel 'N m, N'
plot for [c=14:17] '$windy' u 1:c skip 1 w steps lw 1.5 lc c-13 t sprintf('u%d', c-13), \
     for [c=14:17] '$hover' u 1:c skip 1 w steps dt 2 lc c-13 notitle
set title 'spin rates sigma (rad/s; windy: achieved)'; set ylabel 'rad/s'
plot for [c=18:21] '$windy' u 1:c skip 1 w l lw 1.5 lc c-17 t sprintf('sigma%d', c-17), \
     for [c=18:21] '$hover' u 1:c skip 1 w steps dt 2 lc c-17 notitle
unset multiplot
GP
