#!/bin/bash
# Two builds of the binary timed end to end, interleaved in one sitting (old, new, old, new, ...):
# the best wall time of each over REPS runs, and their ratio.
#   bash benches/interleaved.sh OLD_BINARY NEW_BINARY REPS ARGS...
# e.g. bash benches/interleaved.sh /tmp/twistcar-old target/release/twistcar 10 \
#        expand --order 24 --at alpha=3/11,beta=5/13,v0=7/4 --format json
set -u
old=$1; new=$2; reps=$3; shift 3
best_old=; best_new=
for _ in $(seq "$reps"); do
  for which in old new; do
    bin=$old; [ "$which" = new ] && bin=$new
    start=$(date +%s%N); "$bin" "$@" > /dev/null 2>&1; end=$(date +%s%N)
    us=$(( (end - start) / 1000 ))
    if [ "$which" = old ]; then
      { [ -z "$best_old" ] || [ "$us" -lt "$best_old" ]; } && best_old=$us
    else
      { [ -z "$best_new" ] || [ "$us" -lt "$best_new" ]; } && best_new=$us
    fi
  done
done
echo "old ${best_old} us, new ${best_new} us, new/old $(awk -v a="$best_new" -v b="$best_old" 'BEGIN { printf "%.2f", a / b }') :: $*"
