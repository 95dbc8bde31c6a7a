set terminal pngcairo size 1100,800 enhanced font 'Sans,12'
set output 'docs/figures/search_door_belief.png'
set title 'search, episode 0: final error 7.17 m, path 119.83 m, 4603 packets, 241.55 s' noenhanced
set xlabel 'x [m]'
set ylabel 'y [m]'
set cblabel 'final belief: log10 P(node in the cell), believed frame' noenhanced
set xrange [0:10]
set yrange [0:6]
set size ratio -1
set palette rgbformulae 33,13,10
set key outside bottom center horizontal box opaque
set arrow 1 from 5,0 to 5,2.4 nohead lw 4 lc rgb 'black' front
set arrow 2 from 5,3.6 to 5,6 nohead lw 4 lc rgb 'black' front
plot 'docs/figures/search_door_belief.dat' index 0 using 1:2:3 with image notitle, \
     'docs/figures/search_door_belief.dat' index 1 using 1:2 with points pt 5 ps 0.5 lc rgb '#ffff00' title 'belief''s 90 % region (edge)' noenhanced, \
     'docs/figures/search_door_belief.dat' index 2 using 1:2 with lines lw 2 lc rgb '#ffffff' title 'search path (true)' noenhanced, \
     'docs/figures/search_door_belief.dat' index 3 using 1:2 with points pt 7 ps 0.8 lc rgb '#ffffff' title 'search iterates' noenhanced, \
     'docs/figures/search_door_belief.dat' index 4 using 1:2 with lines lw 1 dt 3 lc rgb '#555555' title 'search believed (odometry)' noenhanced, \
     'docs/figures/search_door_belief.dat' index 5 using 1:2 with points pt 1 ps 1.2 lw 2 lc rgb '#ff7f00' title 'search contacts' noenhanced, \
     '+' using (8.5):(1.5) every ::0::0 with points pt 2 ps 3 lw 3 lc rgb 'red' title 'node target' noenhanced, \
     '+' using (8.631777614):(0.8387944397) every ::0::0 with points pt 6 ps 2.5 lw 3 lc rgb '#000000' title 'search estimate' noenhanced, \
     '+' using (8.5):(1.5) every ::0::0 with points pt 4 ps 2.5 lw 3 lc rgb '#ff00ff' title 'optimum (large-scale)' noenhanced, \
     NaN with lines lw 4 lc rgb 'black' title 'walls'
