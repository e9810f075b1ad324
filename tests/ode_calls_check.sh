#!/usr/bin/env bash
# The library's calls into ODE's bodies, world, joints, geoms and masses stay in the files that
# are for it: the apply and world stages and the world's side (sim_world.c), the kinematics
# (the bodies between ODE and the data: vehicle_kinematics.c; the plugin flexible body's host
# side: flex_kinematics.c), the build (vehicle_build.c and the corner templates), the K&C rig's
# own world (kc.c). Every other stage, the run, the settle and the static solver read and
# write the vehicle's data only. Comments are not calls.
#   ode_calls_check.sh SOURCE_DIR
set -euo pipefail
cd "$1"
allowed='^src/(sim/sim_world\.c|vehicle/vehicle_kinematics\.c|flex/flex_kinematics\.c|vehicle/vehicle_build\.c|vehicle/corner_[a-z_]+\.c|kc/kc\.c):'
# each file with its /* */ and // comments blanked (line numbers kept), then the calls
calls=$(find src -name '*.[ch]' | sort | while read -r f; do
  awk -v f="$f" '{
      out = ""; s = $0
      while (length(s) > 0) {
        if (inc) { i = index(s, "*/"); if (i == 0) { s = ""; break }; s = substr(s, i + 2); inc = 0; continue }
        i = index(s, "/*"); j = index(s, "//")
        if (j > 0 && (i == 0 || j < i)) { out = out substr(s, 1, j - 1); s = ""; break }
        if (i == 0) { out = out s; s = ""; break }
        out = out substr(s, 1, i - 1); s = substr(s, i + 2); inc = 1
      }
      if (out ~ /(^|[^A-Za-z0-9_])(dBody|dWorld|dJoint|dGeom|dMass)[A-Za-z0-9_]*[ \t]*\(/)
        printf "%s:%d:%s\n", f, NR, out
    }' "$f"
done)
bad=$(printf '%s\n' "$calls" | grep -v '^$' | grep -Ev "$allowed" || true)
n=$(printf '%s\n' "$calls" | grep -c . || true)
if [ -n "$bad" ]; then
  echo "ode_calls_check: ODE calls outside the apply, world, kinematics and build files:" >&2
  printf '%s\n' "$bad" >&2
  exit 1
fi
echo "ode_calls_check: $n ODE calls, all in the apply, world, kinematics and build files"
printf '%s\n' "$calls" | cut -d: -f1 | sort | uniq -c
