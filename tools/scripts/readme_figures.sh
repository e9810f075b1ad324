#!/bin/bash
# Reruns the commands behind the figures of the flexible body and its studies in
# docs/validation.md (tools/scripts/validation_report.sh calls it) and prints each figure (the
# report's section named in brackets):
#   step      halving the comparison scenario's step (The flexible body in the vehicle)
#   conv      the convergence table of the modal basis (The flexible body in the vehicle)
#   compare   the rigid against the flexible body, metrics and PSD bands
#   strut     the strut-mount study's sweep.csv table (The strut-mount study)
#   rig       the modal body on a rig against the FE model (The modal body)
#   twist     the 45 deg twist cleat against the bump bar: the body's bending and torsion
#             modes' peaks and shares (README)
# usage: tools/scripts/readme_figures.sh [BUILD_DIR] [SECTION...]   (default build, every section)
# About 4 minutes on two cores; OPENBLAS_NUM_THREADS=1 as the golden files are made.
set -eu
build=${1:-build}
shift || true
sections=${*:-step conv compare strut rig twist}
fr=$build/tools/flexride
scn=scenarios/rigid_vs_flex_40kph.yaml
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
export OPENBLAS_NUM_THREADS=1
run() { # OUT SET... : a flexible run of the comparison scenario, no plots
  local out=$1
  shift
  local args=()
  for s in "$@"; do args+=(--set "$s"); done
  "$fr" -q run "$scn" --set output.plots=false "${args[@]}" --out "$tmp/$out" 2> /dev/null
}
rmsi() { jq -r ".points.$2.$3.rmsi_peak" "$tmp/$1/summary.json"; } # RUN POINT DIR

for sec in $sections; do
  case $sec in
  step)
    echo "== step: rmsi_peak of the flexible run, a step against its half (every point)"
    run h0 solver.dt=0.00025 & run h1 & wait
    run h2 solver.dt=0.0000625
    for pair in "h0 h1 0.25" "h1 h2 0.125"; do
      set -- $pair
      for d in "x z" "y"; do
        for p in driver_seat rear_seat steering_wheel floor; do
          for k in $d; do
            echo "$p $k $(rmsi "$1" $p $k) $(rmsi "$2" $p $k)"
          done
        done | awk -v d="$d" -v h="$3" '{ c = 100 * ($3 / $4 - 1); a = c < 0 ? -c : c
                               if (a > w) { w = a; at = $1 " " $2 " (" $4 " m/s^2)" } }
                             END { printf "  %s ms, directions %s: largest change %.2f %% at %s\n", h, d, w, at }'
      done
    done
    ;;
  conv)
    echo "== conv: rmsi_peak [m/s^2], 3 s record; worst against 80 modes + residual over x, z of the four points"
    names=(rigid m10 m20 m40 m80 r10 r20 r40 r80)
    sets=("body.type=rigid" "body.modes=10 body.residual=false" "body.modes=20 body.residual=false"
      "body.modes=40 body.residual=false" "body.modes=80 body.residual=false"
      "body.modes=10" "body.modes=20" "body.modes=40" "body.modes=80")
    for i in "${!names[@]}"; do
      # shellcheck disable=SC2086
      run "${names[$i]}" ${sets[$i]} &
      if (((i + 1) % 2 == 0)); then wait; fi
    done
    wait
    printf "  %-8s %6s %8s %8s %8s %10s %8s %8s\n" basis coords driver_z rear_z floor_z steering_z driver_x worst
    for n in "${names[@]}"; do
      coords=$(jq -r '.body.modes // [] | length' "$tmp/$n/summary.json")
      worst=$(for p in driver_seat rear_seat steering_wheel floor; do
        for k in x z; do echo "$(rmsi "$n" $p $k) $(rmsi r80 $p $k)"; done
      done | awk '{ c = 100 * ($1 / $2 - 1); a = c < 0 ? -c : c; if (a > w) w = a } END { printf "%.2f %%", w }')
      printf "  %-8s %6s %8.4f %8.4f %8.4f %10.4f %8.4f %8s\n" "$n" "$coords" "$(rmsi "$n" driver_seat z)" \
        "$(rmsi "$n" rear_seat z)" "$(rmsi "$n" floor z)" "$(rmsi "$n" steering_wheel z)" \
        "$(rmsi "$n" driver_seat x)" "$worst"
    done
    ;;
  compare)
    echo "== compare: $scn, rigid against flexible (diff [%])"
    "$fr" -q compare "$scn" --set output.plots=false --out "$tmp/cmp" 2> /dev/null
    awk -F, 'NR > 1 && $3 == "peak" { a = $6 < 0 ? -$6 : $6; if (a > w) w = a }
             END { printf "  knuckle peaks: largest difference %.1f %%\n", w }' "$tmp/cmp/compare.csv"
    awk -F, 'NR > 1 && $1 ~ /seat|steering|floor/ && ($3 == "rmsi_peak" || $3 == "a_w") {
               d = $6 == "" ? "       - (below the noise floor)" : sprintf("%+8.1f %%", $6)
               printf "  %-16s %s %-10s %10.4f %10.4f %s\n", $1, $2, $3, $4, $5, d }' "$tmp/cmp/compare.csv"
    echo "  weighted PSD, mean square in a band, flexible against rigid:"
    for b in rigid flexible; do
      "$fr" -q metrics "$tmp/cmp/$b/channels.csv" --channel driver_seat_az --channel rear_seat_az \
        --channel driver_seat_ax --channel rear_seat_ax --no-plots --out "$tmp/psd_$b" 2> /dev/null
    done
    for c in driver_seat_az rear_seat_az driver_seat_ax rear_seat_ax; do
      for band in "0.5 10" "10 20" "20 25" "25 50"; do
        set -- $band
        r=$(awk -F, -v c="${c}_w_psd" -v lo="$1" -v hi="$2" 'NR == 1 { for (i = 1; i <= NF; i++) if (index($i, c "[") == 1) k = i; next }
                $1 >= lo && $1 < hi { s += $k } END { printf "%.17g", s }' "$tmp/psd_rigid/psd.csv")
        f=$(awk -F, -v c="${c}_w_psd" -v lo="$1" -v hi="$2" 'NR == 1 { for (i = 1; i <= NF; i++) if (index($i, c "[") == 1) k = i; next }
                $1 >= lo && $1 < hi { s += $k } END { printf "%.17g", s }' "$tmp/psd_flexible/psd.csv")
        awk -v c="$c" -v lo="$1" -v hi="$2" -v r="$r" -v f="$f" 'BEGIN { printf "    %-16s %4s-%-3s Hz %+7.1f %%\n", c, lo, hi, 100 * (f / r - 1) }'
      done
    done
    ;;
  twist)
    echo "== twist: scenarios/twist_cleat_45deg.yaml against $scn, flexible body (modes.csv)"
    "$fr" -q run scenarios/twist_cleat_45deg.yaml --set output.plots=false --out "$tmp/tw" 2> /dev/null
    run bar
    # per elastic mode of either run's top five at the driver seat: its peak |q| in the twist
    # run over the bar's, and its share of the driver and rear seats' elastic acceleration
    awk -F, 'FNR == 1 { next } NR == FNR { q[$1] = $4; sd[$1] = $5; sr[$1] = $6; next }
             $1 in q { printf "  mode %2d %6.2f Hz %-28s q_peak x%7.1f   driver share %.3f (bar %.3f)   rear %.3f (bar %.3f)\n",
                       $1, $2, $9, $4 / q[$1], $5, sd[$1], $6, sr[$1] }' \
      "$tmp/bar/modes.csv" "$tmp/tw/modes.csv" | head -8
    ;;
  strut)
    echo "== strut: flexride sweep scenarios/strut_mount_study.yaml (rmsi_peak [m/s^2])"
    "$fr" -q sweep scenarios/strut_mount_study.yaml --jobs 2 --out "$tmp/strut" > /dev/null 2>&1
    awk -F, 'NR > 1 { printf "  %-12s %8.4g  driver x %.4f  driver z %.4f  rear x %.4f  rear z %.4f\n", $1, $2, $4, $5, $6, $7 }' \
      "$tmp/strut/sweep.csv"
    for col in 4 5 6 7; do
      awk -F, -v c=$col 'NR > 2 { if (lo == "" || $c < lo) lo = $c; if ($c > hi) hi = $c }
                         END { printf "  variants (not RIGID), column %d: spread %.1f %%\n", c, 100 * (hi / lo - 1) }' "$tmp/strut/sweep.csv"
    done
    ;;
  rig)
    echo "== rig: test_modal_body_rig, with residual modes, largest frequency difference"
    "$build/tests/test_modal_body_rig" 2>&1 | awk '
      function flush() { if (on) printf "  %s: largest difference %.3f %% (mode %s)\n", body, w, at; on = 0 }
      /^body:/ { flush(); body = $2 " DOF" }
      /coordinates \(with residual/ { on = 1; w = 0; next }
      /coordinates \(without/ { flush() }
      on && /^mode/ { n = split($0, f, "("); v = f[n]; gsub(/[ %)+]/, "", v); a = v < 0 ? -v : v
                      if (a >= w) { w = a; at = $2 " " v " %" } }
      END { flush() }'
    ;;
  *) echo "readme_figures.sh: unknown section '$sec'" >&2; exit 2 ;;
  esac
done
