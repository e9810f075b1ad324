#!/usr/bin/env bash
# libflexride is a plugin library: no object of it starts a thread, runs a program or reads
# the environment (so no home folder, no cache folder), and it names no cache folder; those
# are the host's (flexride/host.h frHostOps; flexride_app's fr_app_host). The check is shown
# to bite on flexride_app, which does all of them.
# usage: plugin_lib_check.sh LIBFLEXRIDE.a LIBFLEXRIDE_APP.a
set -u
lib=$1 app=$2
forbidden='pthread_create|thrd_create|clone|fork|vfork|posix_spawnp?|popen|system|exec[lv]p?e?|getenv|secure_getenv'
refs() { nm -A -u "$1" | awk -v re="^($forbidden)\$" '$NF ~ re {print $1, $NF}'; }
found=$(refs "$lib")
if [ -n "$found" ]; then
  echo "FAIL: $lib references:"
  echo "$found"
  exit 1
fi
names=$(strings "$lib" | grep -E '\.cache|XDG_CACHE_HOME|FLEXRIDE_CACHE|^HOME$|gnuplot' | sort -u)
if [ -n "$names" ]; then
  echo "FAIL: $lib names: $names"
  exit 1
fi
# the same check finds what the command line's library does
for s in pthread_create posix_spawnp getenv; do
  refs "$app" | grep -q " $s\$" || { echo "FAIL: the check does not see $s in $app"; exit 1; }
done
echo "libflexride: no thread, no process, no environment, no cache folder"
