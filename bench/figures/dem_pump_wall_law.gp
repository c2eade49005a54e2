# Horizontal loss per metre (stage mean / plug length) against the plug length, reduced pump DEM,
# B1 at 0.53 m/s (docs/dem-pump.md, "Closing the loop on the DEM"): the Coulomb wall (the paper's
# law; its plateau means, G x 0.03) grows with the length (a Janssen plug); the lubricating layer
# (G x 0.01, 0.2-0.6 s) is flat, as the test's linear loss; aggregate reaching through the layer
# with Coulomb friction (--cap-reach-through) is not; the layer + 33.7 tau0 (the defaults) keeps a
# pressure linear in the length, less an end deficit. Data: the runs listed in docs/dem-pump.md.
# gnuplot bench/figures/dem_pump_wall_law.gp  ->  bench/figures/dem_pump_wall_law.png
set terminal pngcairo size 900,580 font ",11"
set output "bench/figures/dem_pump_wall_law.png"
set title "Reduced pumping DEM, B1 at 0.53 m/s: loss per metre against the plug length, by wall law"
set xlabel "plug length L (m)"
set ylabel "horizontal loss per metre, stage mean / L (MPa/m)"
set logscale y
set grid
set key outside right center box
set xrange [0.25:1.0]
set yrange [0.004:0.3]
$coulomb << EOD
0.30 0.0060
0.45 0.0120
0.60 0.0238
0.935 0.1457
EOD
$layer << EOD
0.45 0.01200
0.60 0.01244
0.935 0.01267
EOD
$reach << EOD
0.45 0.01956
0.935 0.04257
EOD
$layer_c << EOD
0.45 0.0352
0.60 0.0392
0.935 0.0416
EOD
plot $coulomb with linespoints pt 7 ps 1.3 lw 2 lc rgb "#0072b2" title "Coulomb wall (the paper's law)", \
     $reach with linespoints pt 9 ps 1.3 lw 2 lc rgb "#e69f00" title "layer + CAP Coulomb friction through it", \
     $layer with linespoints pt 5 ps 1.3 lw 2 lc rgb "#009e73" title "lubricating layer (tribometer, e = 3 mm)", \
     $layer_c with linespoints pt 13 ps 1.5 lw 2 lc rgb "#cc79a7" title "layer + c tau0 (the loop's effect)", \
     0.0419 lw 2 dt 2 lc rgb "#d55e00" title "test B1-15: 0.0419 MPa/m at every length"
