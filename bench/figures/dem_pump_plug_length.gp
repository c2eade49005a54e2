# Piston pressure on the sliding plateau (0.3-0.4 s) against the plug length, reduced pump DEM,
# B1 at 0.53 m/s (docs/dem-pump.md). Data: out/s5/L*/pressure.csv of the runs listed there;
# 0.935 m: the mean of four runs (seeds 1-3, and seed 1 after a round-off change), +- one sd.
# gnuplot bench/figures/dem_pump_plug_length.gp  ->  bench/figures/dem_pump_plug_length.png
set terminal pngcairo size 820,560 font ",11"
set output "bench/figures/dem_pump_plug_length.png"
set title "Reduced pumping DEM (B1, 0.53 m/s): piston pressure grows exponentially with plug length"
set xlabel "plug length L (m)"
set ylabel "piston pressure on the plateau, 0.3-0.4 s (MPa)"
set logscale y
set grid
set key top left
set xrange [0.2:1.0]
f(x) = 2.449e-4 * exp(6.772 * x)
test(x) = 0.0419 * x
$runs << EOD
0.30 0.0018 0
0.45 0.0054 0
0.60 0.0143 0
0.935 0.1362 0.0120
EOD
plot $runs using 1:2:3 with yerrorbars pt 7 ps 1.4 lc rgb "#1f77b4" title "DEM runs", \
     f(x) lw 2 lc rgb "#1f77b4" dt 2 title "fit: 0.245 kPa x exp(6.77 L / m)  (Janssen: 4 mu K / D, mu K = 0.17)", \
     test(x) lw 2 lc rgb "#d62728" title "test B1-15: 0.0419 MPa/m x L (linear in L)"
