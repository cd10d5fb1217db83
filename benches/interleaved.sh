#!/bin/bash
# Two builds of the binary timed end to end, interleaved in one sitting (old, new, old, new, ...):
# the best wall time of each over REPS runs, and their ratio; where `perf` is there, also the
# median CPU time of each (task-clock: on a loaded or shared machine it varies less than the wall).
#   bash benches/interleaved.sh OLD_BINARY NEW_BINARY REPS ARGS...
# e.g. bash benches/interleaved.sh /tmp/twistcar-old target/release/twistcar 10 \
#        expand --order 24 --at alpha=3/11,beta=5/13,v0=7/4 --format json
set -u
old=$1; new=$2; reps=$3; shift 3
perf=; command -v perf > /dev/null 2>&1 && perf stat -e task-clock true > /dev/null 2>&1 && perf=yes
stat=$(mktemp)
best_old=; best_new=; cpu_old=(); cpu_new=()
for _ in $(seq "$reps"); do
  for which in old new; do
    bin=$old; [ "$which" = new ] && bin=$new
    start=$(date +%s%N)
    if [ -n "$perf" ]; then
      perf stat -x, -e task-clock -o "$stat" "$bin" "$@" > /dev/null 2>&1
    else
      "$bin" "$@" > /dev/null 2>&1
    fi
    end=$(date +%s%N)
    us=$(( (end - start) / 1000 ))
    cpu=; [ -n "$perf" ] && cpu=$(grep task-clock "$stat" | cut -d, -f1)
    if [ "$which" = old ]; then
      { [ -z "$best_old" ] || [ "$us" -lt "$best_old" ]; } && best_old=$us
      [ -n "$cpu" ] && cpu_old+=("$cpu")
    else
      { [ -z "$best_new" ] || [ "$us" -lt "$best_new" ]; } && best_new=$us
      [ -n "$cpu" ] && cpu_new+=("$cpu")
    fi
  done
done
rm -f "$stat"
median() { printf '%s\n' "$@" | sort -g | awk '{ v[NR] = $1 } END { print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2 }'; }
line="old ${best_old} us, new ${best_new} us, new/old $(awk -v a="$best_new" -v b="$best_old" 'BEGIN { printf "%.2f", a / b }')"
if [ -n "$perf" ]; then
  mo=$(median "${cpu_old[@]}"); mn=$(median "${cpu_new[@]}")
  line="$line; CPU median old $(printf '%.1f' "$mo") ms, new $(printf '%.1f' "$mn") ms, new/old $(awk -v a="$mn" -v b="$mo" 'BEGIN { printf "%.2f", a / b }')"
fi
echo "$line :: $*"
