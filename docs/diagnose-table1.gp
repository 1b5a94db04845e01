# docs/diagnose-table1.gp - Table 1 against the diagonal fit that
# diagnose examines.  Reads the table docs/diagnose-table1.bd exports;
# writes docs/diagnose-table1.png.
set terminal pngcairo size 1200,420 font ",10"
set output "docs/diagnose-table1.png"
set multiplot layout 1,3 title "Mandapuram 2012 STHT (Table 1): measured and the diagonal fit (fit seed=6)"
set xlabel "frequency (Hz)"
set key top right
set grid
data = "share/data/mandapuram2012_table1.txt"
base = "docs/diagnose-table1-base.txt"
# Columns: freq_hz stht_x stht_y stht_z in every file.
do for [i = 2:4] {
	set title sprintf("STHT %s", word("x y z", i - 1))
	set ylabel "|P_head / P_0|" noenhanced
	plot data using 1:i with points pt 7 ps 0.8 lc rgb "black" title "measured", \
	     base using 1:i with lines lw 2 lc rgb "#1f77b4" title "diagonal fit", \
	     1 with lines lc rgb "gray" dt 3 title "low-frequency limit 1"
}
unset multiplot
