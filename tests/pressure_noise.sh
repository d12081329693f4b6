#!/usr/bin/env bash
# Pressure noise during discharge (doc/stability.md): in a small plane-strain silo the RMS
# difference between a particle's pressure and its Shepard average, relative to rho0 g H, is
# measured over the flowing phase with the stress filter off and on; the filter must at least
# halve it. Both numbers are printed.
set -u
exe=$1
src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
opts=(-options_file "$src/inputs/silo-plane-strain.opts" -particle_spacing 0.04 -time_end 0.6
      -output_progress_every 1000000 -silo_particles_interval 0 -output_pressure_noise)
mean_noise() {  # mean pressure_noise over rows after the outlet opens (t > 0.3 s), over rho g H
  awk -F, 'NR == 1 { for (i = 1; i <= NF; ++i) if ($i == "pressure_noise") c = i; next }
           $1 > 0.3 && $c > 0 { s += $c; n++ } END { printf "%.5f", s / n / (2260 * 9.81 * 1.5) }' "$1"
}
"$exe" "${opts[@]}" -stress_filter_every 0 -output_dir "$work/off" > "$work/off.log" 2>&1 ||
  { echo "FAIL: run without the filter"; tail -3 "$work/off.log"; exit 1; }
"$exe" "${opts[@]}" -stress_filter_every 10 -output_dir "$work/on" > "$work/on.log" 2>&1 ||
  { echo "FAIL: run with the filter"; tail -3 "$work/on.log"; exit 1; }
off=$(mean_noise "$work/off/series.csv")
on=$(mean_noise "$work/on/series.csv")
echo "pressure noise / rho g H while flowing: filter off $off, filter every 10 steps $on"
awk -v a="$off" -v b="$on" 'BEGIN { exit !(a > 0 && b < 0.5 * a) }' || { echo "FAIL: the filter did not halve the noise"; exit 1; }
echo ok
