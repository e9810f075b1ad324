#!/bin/bash
# Regenerates docs/validation.md, the validation report: every figure in it is printed by a run
# of this script, from
#   - the tests that check flexride against an independent solution (ctest -V of each: the
#     figures each test prints, under the test's name),
#   - the K&C rig on the bundled vehicles (flexride kc: the rig reports and the E90 table
#     against its published values),
#   - the commands behind the flexible body's figures (tools/scripts/readme_figures.sh: the step, the
#     convergence of the modal basis, the rigid against the flexible body, the strut-mount
#     study, the modal body on a rig) and the beam model's mode table (flexride beam),
# with the date of the run, the commit and the machine in the report's head.
# usage: tools/scripts/validation_report.sh [--quick] [BUILD_DIR [OUT_FILE]]
#   defaults: build, docs/validation.md; --quick leaves out tools/scripts/readme_figures.sh (about
#   4 minutes of the whole on two cores) and says so in the report.
# Needs a built tree (cmake --build BUILD_DIR) and jq. OPENBLAS_NUM_THREADS=1, as the golden
# files are made. Exit 1 where a test fails or a command does not run (the report is then not
# written).
set -eu
cd "$(dirname "$0")/../.."
quick=0
if [ "${1:-}" = "--quick" ]; then
  quick=1
  shift
fi
build=${1:-build}
out=${2:-docs/validation.md}
fr=$build/tools/flexride
[ -x "$fr" ] || {
  echo "validation_report.sh: $fr: not built (cmake --build $build)" >&2
  exit 1
}
command -v jq > /dev/null || {
  echo "validation_report.sh: jq is needed" >&2
  exit 1
}
export OPENBLAS_NUM_THREADS=1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
start=$(date +%s)

# The tests whose printed figures the report holds, in the report's order.
tests=(test_vehicle_build test_vehicle_static test_vehicle_step test_sim_run test_sim_step_stability test_tire_cam
  test_kc test_kc_reference
  test_flex_vehicle test_flex_attach test_flex_body example_flexbody test_cmd_compare
  test_modes_solve test_modes_krylov test_fe_assemble test_fe_bush test_fe_section test_fe_shell
  test_sedan_body test_modes_cb test_frf test_fe_static test_punch test_modes_sparse
  test_resvec_sparse
  test_modal_body test_modal_body_cvode test_modal_body_rig
  test_metrics_weighting test_metrics test_spectrum test_output_number test_beam_newmark)
re=$(
  IFS='|'
  echo "${tests[*]}"
)
echo "validation_report.sh: ctest -V of ${#tests[@]} tests" >&2
if ! ctest --test-dir "$build" -V -R "^($re)\$" > "$tmp/ctest.log" 2>&1; then
  grep -E 'Failed|\*\*\*' "$tmp/ctest.log" >&2 || true
  echo "validation_report.sh: a test failed (above); no report written" >&2
  exit 1
fi
mkdir "$tmp/t"
# One file per test: its printed lines, each cmocka test's name before its own lines; the
# status line (passed, seconds) in NAME.status.
awk -v dir="$tmp/t" '
  /^ *Start +[0-9]+: / { n = $2; sub(":", "", n); name[n] = $3; next }
  /^ *[0-9]+\/[0-9]+ Test +#[0-9]+: / {
    split($0, a, "#"); split(a[2], b, ":"); n = b[1]
    s = $0; sub(/.* +Passed +/, "", s); print "passed in " s > (dir "/" name[n] ".status"); next }
  /^[0-9]+: / {
    n = $1; sub(":", "", n); if (!(n in name)) next
    line = $0; sub(/^[0-9]+: /, "", line)
    f = dir "/" name[n] ".txt"
    if (line ~ /^\[ RUN +\] /) { sub(/^\[ RUN +\] /, "", line); sub_[n] = line; shown[n] = ""; next }
    if (line ~ /^\[/ || line ~ /^(Test command|Working Directory|Environment variables|Test timeout computed)/ ||
        line ~ /^ CMOCKA_/ || line ~ /^ *$/) next
    if (shown[n] != sub_[n]) { print "[" sub_[n] "]" > f; shown[n] = sub_[n] }
    print "  " line > f
  }' "$tmp/ctest.log"

# K&C: the sedan with bushings and with rigid joints, the E90 corner with rigid joints.
echo "validation_report.sh: flexride kc" >&2
"$fr" -q kc vehicles/sedan.yaml --no-plots --out "$tmp/kc_b" 2> "$tmp/kc.err"
"$fr" -q kc vehicles/sedan.yaml --rigid-joints --no-plots --out "$tmp/kc_r" 2>> "$tmp/kc.err"
"$fr" -q kc vehicles/e90_front_kc.yaml --rigid-joints --test parallel --no-plots \
  --out "$tmp/kc_e90" 2>> "$tmp/kc.err"

# The beam model of the paper's Table 1.
echo "validation_report.sh: flexride beam" >&2
"$fr" beam scenarios/paper_table1.yaml --out "$tmp/beam" > "$tmp/beam.txt" 2> /dev/null

# The flexible body's studies (about 4 minutes).
if [ $quick = 0 ]; then
  echo "validation_report.sh: tools/scripts/readme_figures.sh" >&2
  bash tools/scripts/readme_figures.sh "$build" > "$tmp/figures.txt"
fi
wall=$(($(date +%s) - start))

# ---- the report ----
figure() { # SECTION: the lines of tools/scripts/readme_figures.sh's section, as a block
  if [ $quick = 1 ]; then
    echo "(left out of this run: \`tools/scripts/validation_report.sh\` without \`--quick\`, or"
    echo "\`tools/scripts/readme_figures.sh $build $1\`, prints it.)"
    return
  fi
  echo '```'
  awk -v s="== $1:" 'index($0, s) == 1 { on = 1 } on && /^== / && index($0, s) != 1 { on = 0 } on' "$tmp/figures.txt"
  echo '```'
}
test_out() { # NAME TEXT: a test's heading, what it checks, its printed figures
  echo "### \`$1\`"
  echo
  echo "$2"
  echo
  echo "\`ctest --test-dir build -V -R '^$1\$'\`: $(cat "$tmp/t/$1.status" 2> /dev/null || echo "not run")."
  echo
  if [ -s "$tmp/t/$1.txt" ]; then
    echo '```'
    cat "$tmp/t/$1.txt"
    echo '```'
  else
    echo "(its checks print no figures)"
  fi
  echo
}
kcv() { # DIR AXLE KEY FORMAT: a rig report value, '-' where null
  jq -r --arg a "$2" --arg k "$3" '.axles[$a][$k] // "-"' "$1/summary.json" |
    awk -v f="$4" '$0 == "-" { print "–"; next } { s = sprintf(f, $0); if (s ~ /^-0\.0*$/) s = substr(s, 2); print s }'
}
kcrow() { # DIR WHEEL TRAVEL COLUMN FORMAT: a kc.csv parallel-travel value
  awk -F, -v w="$2" -v t="$3" -v c="$4" -v f="$5" '
    NR == 1 { for (i = 1; i <= NF; i++) { h = $i; sub(/\[.*/, "", h); col[h] = i }; next }
    $1 == "parallel" && $2 == w { d = $3 - t; if (d < 0) d = -d; if (d < 1e-6) { s = sprintf(f, $(col[c])); if (s ~ /^-0\.0*$/) s = substr(s, 2); print s; exit } }' "$1/kc.csv"
}
kc_table() {
  echo "| figure | front, bushings | front, rigid joints | rear, bushings | rear, rigid joints |"
  echo "|---|---|---|---|---|"
  local row
  for row in "camber at −80 / 0 / +80 mm [deg]|camber|%.3f" "caster at −80 / 0 / +80 mm [deg]|caster|%.3f"; do
    IFS='|' read -r label col fmt <<< "$row"
    printf "| %s |" "$label"
    for ax in "front FL" "rear RL"; do
      set -- $ax
      for d in "$tmp/kc_b" "$tmp/kc_r"; do
        printf " %s / %s / %s |" "$(kcrow "$d" "$2" -80 "$col" "$fmt")" "$(kcrow "$d" "$2" 0 "$col" "$fmt")" \
          "$(kcrow "$d" "$2" 80 "$col" "$fmt")"
      done
    done
    echo
  done
  for row in "camber change, max − min [deg]|camber_range_deg|%.3f" "caster change, max − min [deg]|caster_range_deg|%.3f" \
    "bump steer [deg/m]|bump_steer_deg_per_m|%.2f" "bump camber [deg/m]|bump_camber_deg_per_m|%.2f" \
    "caster change at design [deg/m]|caster_change_deg_per_m|%.3f" "wheel rate at design [N/mm]|wheel_rate_N_per_mm|%.3f" \
    "spring's share k·MR² + F·dMR/dz [N/mm]|spring_wheel_rate_N_per_mm|%.3f" "ride rate [N/mm]|ride_rate_N_per_mm|%.3f" \
    "roll centre height [mm]|rch_mm|%.1f" "roll centre migration [mm/mm]|rch_migration_mm_per_mm|%.3f" \
    "roll stiffness [N m/deg]|roll_stiffness_Nm_per_deg|%.1f" "roll stiffness without anti-roll bar [N m/deg]|roll_stiffness_no_arb_Nm_per_deg|%.1f" \
    "anti-dive [%]|anti_dive_pct|%.1f" "anti-lift [%]|anti_lift_pct|%.1f" "anti-squat [%]|anti_squat_pct|%.1f" \
    "lateral: toe [deg/kN]|lateral_toe_deg_per_kN|%.4f" "lateral: camber [deg/kN]|lateral_camber_deg_per_kN|%.4f" \
    "lateral: wheel centre dy [mm/kN]|lateral_wc_dy_mm_per_kN|%.3f" "forward force at contact: toe [deg/kN]|braking_toe_deg_per_kN|%.4f" \
    "forward force at contact: caster [deg/kN]|braking_caster_deg_per_kN|%.4f" "forward force at contact: wc dx [mm/kN]|braking_wc_dx_mm_per_kN|%.3f" \
    "traction: toe [deg/kN]|traction_toe_deg_per_kN|%.4f" "traction: wc dx [mm/kN]|traction_wc_dx_mm_per_kN|%.3f" \
    "aligning: toe [deg/100 N m]|aligning_toe_deg_per_100Nm|%.4f" "steer: toe per mm of rack [deg/mm]|steer_toe_deg_per_mm_rack|%.4f"; do
    IFS='|' read -r label key fmt <<< "$row"
    printf "| %s | %s | %s | %s | %s |\n" "$label" "$(kcv "$tmp/kc_b" front "$key" "$fmt")" \
      "$(kcv "$tmp/kc_r" front "$key" "$fmt")" "$(kcv "$tmp/kc_b" rear "$key" "$fmt")" "$(kcv "$tmp/kc_r" rear "$key" "$fmt")"
  done
  for d in "$tmp/kc_b" "$tmp/kc_r"; do
    jq -r '.tolerance | "\(.force_reached_N) \(.moment_reached_Nm) \(.joint_reached)"' "$d/summary.json"
  done | awk '{ r[NR] = sprintf("%.2g N, %.2g N m, %.2g", $1, $2, $3) }
    END { printf "| largest residual reached (both axles): force, moment, joints | %s | %s | %s | %s |\n", r[1], r[2], r[1], r[2] }'
}
e90_table() {
  # The published values (docs/kc-reference.md), rounded to the digits it prints.
  local ref="-80 -0.5063 2.0812 11.0744 9.8460 19.01 -5.39 0.9221 248.3
-40 -1.4165 0.9330 11.0806 11.1041 9.55 -0.33 0.9524 130.2
0 -2.0000 0.0000 11.0409 12.0167 0 0 0.9915 2.8
40 -2.1445 -0.8638 10.9432 12.5044 -9.95 -4.41 1.0423 -144.1
80 -1.6422 -1.8564 10.7657 12.4075 -20.77 -13.91 1.1112 -328.7"
  echo "| travel [mm] | camber [°] | toe [°] | caster [°] | KPI [°] | dx_wc [mm] | dy_wc [mm] | MR | RCH [mm] |"
  echo "|---|---|---|---|---|---|---|---|---|"
  local cols=(camber toe caster kpi wc_dx wc_dy motion_ratio rch) digits=(4 4 4 4 2 2 4 1)
  while read -r t r1 r2 r3 r4 r5 r6 r7 r8; do
    local refs=("$r1" "$r2" "$r3" "$r4" "$r5" "$r6" "$r7" "$r8") line="| $t |" i v rv
    for i in "${!cols[@]}"; do
      v=$(kcrow "$tmp/kc_e90" FL "$t" "${cols[$i]}" "%.6f")
      rv=$(awk -v v="$v" -v d="${digits[$i]}" 'BEGIN { printf "%." d "f", v }')
      if awk -v a="$rv" -v b="${refs[$i]}" 'BEGIN { exit !(a + 0 == b + 0) }'; then
        line="$line $v |"
      else
        line="$line $v (${refs[$i]}) |"
      fi
    done
    echo "$line"
  done <<< "$ref"
}

{
  cat << EOF
# Validation

Generated by \`tools/scripts/validation_report.sh\` on $(date -u '+%Y-%m-%d %H:%M UTC'), commit
$(git rev-parse --short HEAD 2> /dev/null || echo unknown)$(git diff --quiet HEAD 2> /dev/null || echo " (with local changes)"), on $(nproc) cores of
$(awk -F': ' '/^model name/ { print $2; exit }' /proc/cpuinfo), in ${wall} s$([ $quick = 1 ] && echo " (\`--quick\`)").
Every figure on this page is printed by the test or the command named above it; rerun the
script to regenerate the page (\`bash tools/scripts/validation_report.sh\` after \`cmake --build build\`).
A test's own bounds are asserted in its source (\`tests/\`); the figures are what the
run measured. Figures of one machine: the rigid vehicle, the K&C rig and the beam give the
same bits under every OpenBLAS kernel of a CPU; the flexible body's modes differ between
kernels by up to 3e-11 of their scale ([Tests and fuzzing](testing.md)).

## The rigid vehicle

The vehicle's static equilibrium, its free decay against a linear estimate from the vehicle
data alone, the static solve against the dynamic settle, the hold kinematics, the step and
the tire. The methods are in [Model and methods](physics.md).

EOF
  test_out test_vehicle_build "Static equilibrium of the sedan (the wheel loads against the weight, the front share against the one the centre of mass gives); free decay with the dampers off against a linear estimate from the vehicle data alone (wheel rate k MR² + F dMR/dz from a rigid-joint kinematics solve of the hard points, the spring in series with the top mount's axial rate, the tire's lateral scrub; ride rate with the tire in series; heave and pitch of the sprung body as a 2-DOF eigenproblem, the free-rolling wheels' fore-aft motion in its mass matrix; hop on the unsprung mass with the path slopes; the lower-arm bushings' torsion left out)."
  test_out test_vehicle_static "The static solve against the dynamic settle (\`solver.settle: dynamic\`, run to a tight \`settle_tol\`) on every bundled vehicle scenario: settle time, iterations, ride heights and wheel loads. The dynamic settle damps the wheels' spin, which holds the contacts like brakes while the body sinks, where the static solve has free-rolling wheels: the two differ by the contacts' longitudinal forces acting through the anti-dive and anti-squat geometry."
  test_out test_vehicle_step "The hold kinematics (one wheel centre held at a height, the body fixed) against the rigid-joint table on a copy of the corners without their \`lca_bushings\`, and with the bushings."
  test_out test_sim_run "Whole runs: the symmetric bar's left and right responses, the ISO road at the scenario's 0.5 ms against 1/16 ms, the tire's pulse over the bar at walking speed, one case run by hand and twice at once in two threads against the command line's files."
  test_out test_sim_step_stability "The explicit elements' measure against the stability bound of ODE's semi-implicit step (an oscillator of the sedan's front strut rod stepped that way stays bounded below it and grows above it); the sedan's largest step and a step that works."
  test_out test_tire_cam "The tire cam's effective road: the pruned search against the full scan of every segment (bit for bit) and the envelope's shape."
  cat << EOF
## Suspension K&C

With rigid joints the ODE corners of \`flexride kc\` match the independent loop-closure solver
of \`tests/kc_reference.c\` (Newton on the closure equations, no ODE); the E90 table at every
travel and on both wheels to its printed digits; left against right; an ODE step from the
solved equilibrium with the stage list's forces; every compliance and gradient of the rig
report against the central difference of the static solutions one load step or 1 mm either
side; the wheel rate against k·MR² + F·dMR/dz. Definitions and the E90 data:
[K&C definitions and reference data](kc-reference.md).

EOF
  test_out test_kc "The rig against the loop-closure solver, left against right, the ODE step from equilibrium, the report against central differences, the wheel rate's shares, the lock checks."
  test_out test_kc_reference "The loop-closure solver itself against the published E90 table."
  cat << EOF
### The bundled sedan's rig report

\`flexride kc vehicles/sedan.yaml\` with bushings and with \`--rigid-joints\` (every test, both
axles; the defaults: travel −80…80 mm in 1 mm, ±2 kN and ±200 N m in 10 steps, rack ±30 mm),
left wheel (the right reports the same). With rigid joints the held wheel leaves the mechanism
no freedom, so the compliances are 0 to round-off.

EOF
  kc_table
  cat << EOF

The wheel rate rises where the bump stop engages (its clearance in the corner files): at
+80 mm it is $(kcrow "$tmp/kc_b" FL 80 wheel_rate %.1f) N/mm at the front and $(kcrow "$tmp/kc_b" RL 80 wheel_rate %.1f) N/mm at the rear
(bushings). The negative anti-dive is the geometry's: the carried contact point moves back in
bump, as the wheel centre does ($(kcrow "$tmp/kc_r" FL 80 wc_dx %.1f) mm at +80 mm, rigid joints).

The paper's MacPherson front shows a caster change of 0.7–0.8° and a camber change of 1.8°
over its travel (its Figures 5 and 6, SPMD test and quasi-static simulation; it does not say
which travel, so the table takes −80…80 mm). The bundled front carries the E90 hard points,
not the paper's vehicle.

### The E90 table

\`flexride kc vehicles/e90_front_kc.yaml --rigid-joints --test parallel\`, left wheel; the
published value ([K&C definitions and reference data](kc-reference.md)) in brackets where it
differs from this run's value rounded to the published digits (the published RCH is a central
difference over ±1 mm, the rig's the exact derivative).

EOF
  e90_table
  cat << EOF

## The flexible body in the vehicle

The sedan (\`vehicles/sedan_flex.yaml\`) over the bump bar at 40 km/h. The coupling is in
[Model and methods](physics.md#the-flexible-body).

EOF
  test_out test_flex_vehicle "After the settle, the elastic deflection of the four points and the four mounts against an inertia-relief static solve of the whole deck under the four settled top-mount loads, both in the mean axes, with and without residual modes; the rigid limit (\`body.stiffness_scale: 1000\` against \`body.type: rigid\`: every \`rmsi_peak\` and \`a_w\`); the flexible against the rigid body at the driver seat; a flexible run saved mid-run continues bit for bit."
  test_out test_flex_attach "The lower-arm pivots attached to the body (\`vehicles/sedan_flex_pivots.yaml\`): a fore-aft push on the FL lower arm reaches the modes with the pivots attached and not without; the modal body's load at the pivots is the bushings' load on the chassis."
  test_out test_flex_body "The sedan body as an ODE body plus its modal body on four bushings to the world, free decay: the spectrum of the nodes' motion against the same body and bushings in modal coordinates alone (LAPACK; no ODE, no partition)."
  test_out example_flexbody "\`tools/examples/example_flexbody.c\`, a host program of the [Plugin API](plugin-api.md): the sedan body on a four-post rig of kinematic pads in its own ODE world, settled under gravity (the sag against the weight over the four vertical rates), the front pads shaken at 12 Hz."
  cat << EOF
### Convergence of the modal basis

\`rmsi_peak\` [m/s²] of \`scenarios/rigid_vs_flex_40kph.yaml\` (3 s record at the scenario's
step) per basis, and the worst difference against 80 modes with residual modes over the x and
z directions of the four points:

EOF
  figure conv
  cat << EOF

### The step

Halving the comparison scenario's step: the largest change of every \`rmsi_peak\` of the
flexible run.

EOF
  figure step
  cat << EOF

## The rigid against the flexible body

\`flexride compare scenarios/rigid_vs_flex_40kph.yaml\`: metrics at the seats and the steering
wheel, rigid and flexible, their difference, the knuckle peaks, and the weighted PSD's mean
square in bands, flexible against rigid.

EOF
  figure compare
  echo
  test_out test_cmd_compare "The rigid run of a compare against \`flexride run --set body.type=rigid\`: channels.csv byte for byte, the summary's metrics."
  cat << EOF
## The strut-mount study

\`flexride sweep scenarios/strut_mount_study.yaml\`: the wall thickness of the four strut
towers scaled by one factor, the rigid body as the reference row; \`rmsi_peak\` [m/s²] per case
and the spread of the variants.

EOF
  figure strut
  cat << EOF

The paper found its stiffer variant best at both seats; in this body model the front and rear
mounts want opposite changes (each flexible case's \`summary.json\` gives the modes' participation
at the seats, \`body.modes\`, and the mounts' inertance, \`body.ipi_z_m_s2_per_N\`), so a study
with the front and rear factors apart is the next step.
EOF
  cat << EOF

## Bodies: modes and FRF

The FE model, the eigensolvers and the reduced bases against closed forms, MSC Nastran's
reference deck and the direct solve.

EOF
  test_out test_modes_solve "MSC Nastran's reference deck (\`tests/nastran_beam_modes/\`): its ten eigenvalues and its grid point weight generator's mass properties; the free-free beam against the closed form."
  test_out test_modes_krylov "The block Krylov eigensolver: spring-mass chains (fixed-fixed, and free-free through the shift with its rigid mode) against their closed-form eigenvalues; a random SPD pair against LAPACK's \`dsygv\`."
  test_out test_fe_assemble "A cantilever of CBARs against the analytic bending, torsion and axial frequencies; a frame with an RBE2, a CELAS2 and a CONM2 against K and M assembled by hand."
  test_out test_fe_bush "CBUSH against the CELAS2 set it equals, in a turned system and skewed."
  test_out test_fe_section "PBARL/PBEAML sections and the section scaling of \`body.scale_section\` against the exact sections."
  test_out test_fe_shell "CQUAD4 and CTRIA3 against Leissa's simply supported and clamped plates with mesh convergence, NAFEMS FV12 and FV16, thin and thick strips against beam theory, the ring modes of a free cylinder."
  test_out test_sedan_body "The sedan's beam deck: its mass properties against the vehicle's and its mount nodes at the vehicle's strut-top hard points."
  test_out test_modes_cb "The sedan, Craig-Bampton at the four mounts against the free-free modes; the input point inertance at 9001 z of each basis (free modes, free modes with static correction, Craig-Bampton) against the direct solve."
  test_out test_frf "A free-free beam's FRF against the direct solve: all modes, truncated bases, the residual flexibility and the residual modes per block; residual modes against the full eigensolution."
  test_out test_fe_static "The inertia-relief static solve (\`fb_fe_inertia_relief\`): a free-free beam against the closed form; the sedan under mount loads, the modal static deflection of normal modes alone and with the residual modes at the mounts against it."
  test_out test_punch "NASTRAN punch output written and read back: frequencies and shapes."
  test_out test_modes_sparse "The sparse (SLEPc) eigensolver against the dense one on the test decks."
  test_out test_resvec_sparse "The residual modes of the sparse path against the dense path's."
  cat << EOF
## The modal body

\`fbModalBody\` (\`flexbody/modal_body.h\`, [Plugin API](plugin-api.md#the-modal-body-in-time-flexbodymodal_bodyh))
against closed forms, CVODE and the FE model.

EOF
  test_out test_modal_body "One mode on a bushing against the closed-form damped oscillator (free decay, ramp force, ramp other-end motion); the on-demand step against the regular one; the static solve against the direct one; the rigid limit."
  test_out test_modal_body_cvode "CVODE BDF against the exact method: the residual modes on four stiff bushings with moving strut tops; the explicit partitioned coupling's energy growth against the exact method's."
  test_out test_modal_body_rig "Bodies on a rig (a ladder frame, the sedan body) held by bushings to fixed points, free decay: the frequencies of the response against the FE model with the bushings as grounded springs, with and without residual modes."
  figure rig
  cat << EOF

## Ride metrics

EOF
  test_out test_metrics_weighting "The ISO 2631-1 weightings against the analog definition: the z-domain transfer function and filtered sines at rates from 500 Hz to 50 kHz, phase, a broadband transient against the exact weighting in the frequency domain."
  test_out test_metrics "The metrics of a channel (a_w, VDV, MTVV, crest factor, RMSI, the total value) against closed forms on sines and records."
  test_out test_spectrum "The amplitude spectrum and the Welch PSD (Parseval, Hann window, the paired transform of two real signals against two transforms)."
  test_out test_output_number "The number formatter against printf's \`%.17g\` and the exact decimal parser against strtod."
  cat << EOF
## The beam model

\`flexride beam scenarios/paper_table1.yaml\`: the coupled system's natural frequencies by the
exact dynamic-stiffness method and by FE, beside the paper's Table 1, then the forced response
by modal superposition against Newmark on the full FE model.

\`\`\`
EOF
  cat "$tmp/beam.txt"
  echo '```'
  echo
  test_out test_beam_newmark "Newmark integration of the full FE model: its energy drift and its agreement with the modal superposition at the output points."
} > "$tmp/report.md"
# One blank line at the end, none doubled.
cat -s "$tmp/report.md" > "$out"
echo "validation_report.sh: wrote $out in ${wall} s" >&2
