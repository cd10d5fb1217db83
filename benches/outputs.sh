#!/bin/bash
# Outputs of a fixed set of commands, one file each, to hold a change's outputs byte-identical:
#   bash benches/outputs.sh BINARY DIR          # writes DIR/NNN.out (stdout + stderr, exit code last)
#   diff -r OLD_DIR NEW_DIR                     # nothing printed: identical
# Every command takes at most a few seconds; the set covers each input, mode, format and model.
set -u
bin=$1; out=$2
mkdir -p "$out"
p='alpha=3/11,beta=5/13,v0=7/4'
ti_c='alpha=1/4,beta=2/3,ib=1/2,mu=1/2,jf=1/3,v0=2'
ti_r='alpha=1/5,beta=1/2,ib=1/20,mu=1/10,jf=1/200,v0=1'
sl='ib=1/12,mp=1/4,b=1/2,r=1/4,vx0=1'
n=0
run() {
  n=$((n + 1))
  f=$(printf '%s/%03d.out' "$out" "$n")
  { echo "# $*"; "$bin" "$@" 2>&1; echo "# exit $?"; } > "$f"
}
# codegen writes into a directory: its files, each after its name
gen() {
  dir=/tmp/twistcar-outputs-codegen   # one fixed path: the generated files name it
  rm -rf "$dir"; mkdir -p "$dir"
  run codegen "$@" --out "$dir"
  for g in $(cd "$dir" && find . -type f | sort); do { echo "## $g"; cat "$dir/$g"; } >> "$f"; done
  rm -rf "$dir"
}
for fmt in text latex markdown json; do
  run expand --order 4 --format "$fmt"
  run expand --input torque --order 3 --format "$fmt"
  run expand --input torque --mode full --order 2 --format "$fmt"
  run reduce --format "$fmt"
  run reduce --model sleigh-oscillator --format "$fmt"
  run expand --model twistcar-inertia --input torque --mode full --order 3 --at "$ti_c" --format "$fmt"
  run expand --model twistcar-inertia --input torque --mode full --order 3 --at "$ti_r" --format "$fmt"
done
for o in 1 6 12 24; do
  run expand --order "$o" --at "$p" --format json
  run expand --order "$o" --at "$p" --phi0 0 --format text
done
run expand --order 12 --format json
run expand --order 6 --phi0 pi --format json
run expand --order 4 --phi0 'atan2(4, 3)' --format json
run expand --order 3 --phi0 symbolic --format json
run expand --input torque --order 8 --at "$p" --format json
run expand --input torque --mode full --order 6 --at "$p" --format json
run expand --input torque --order 5 --format json
run expand --input torque --mode full --order 4 --format json
for m in twistcar twistcar-inertia twistcar-dissipative sleigh-oscillator sleigh-drag snakeboard wheeled-snake; do
  run reduce --model "$m" --format json
  run expand --model "$m" --order 3 --format json
done
run expand --model twistcar-inertia --order 12 --at "$ti_c" --format json
run expand --model twistcar-inertia --order 12 --at "$ti_r" --format json
run expand --model twistcar-inertia --input torque --order 2 --format json
run expand --model twistcar-inertia --input torque --mode full --order 6 --at "$ti_c" --format json
run expand --model twistcar-inertia --input torque --mode full --order 6 --at "$ti_r" --format json
run expand --model twistcar-inertia --input torque --order 6 --at "$ti_r" --format json
run expand --model sleigh-oscillator --order 12 --at "$sl" --format json
run expand --model sleigh-oscillator --order 3 --format json
run expand --model sleigh-oscillator --order 4 --at ib=1/12 --format json
run expand --model sleigh-oscillator --input torque --order 3 --format json
run expand --model sleigh-oscillator --input torque --order 8 --at "$sl" --format json
run expand --model sleigh-oscillator --input torque --mode full --order 4 --at "$sl" --format json
run expand --model sleigh-drag --input torque --order 2 --at vx0=0 --format json
run expand --model twistcar --gait 'phi = sin(t) + 1/3*sin(3*t)' --order 4 --at "alpha=3/11,beta=5/13,vx0=7/4" --format json
run expand --model twistcar --torque 'phi = square(5)' --input torque --order 3 --at "alpha=3/11,beta=5/13,vx0=7/4" --format json
run expand --model sleigh-oscillator --initial thetadot=eps/3 --order 4 --at "$sl" --format json
run expand --model wheeled-snake --s0 s1=pi/2 --gait "s1 = cos(t)" --gait "s2 = sin(t)" --order 4 --format json
run expand --model snakeboard --order 6 --format json
for lang in rust c python latex markdown; do
  gen --lang "$lang" --order 4
  gen --model sleigh-oscillator --order 3 --lang "$lang"
done
gen --model twistcar-inertia --input torque --mode full --order 4 --at "$ti_r" --lang rust
gen --model twistcar-inertia --input torque --mode full --order 4 --at "$ti_c" --lang c
run analyze --order 6 --format json
run gait --harmonics 3 --format json
run average --format json
run average --model twistcar-inertia --at "$ti_r" --format json
run simplify '(x^2 - 1)/(x - 1)' --format json
run geometry --model wheeled-snake --s0 s1=pi/2 --gait "s1 = cos(t)" --gait "s2 = sin(t)" --format json
run verify --orders 1,2,3 --format json
run verify --model sleigh-oscillator --at "$sl" --orders 1,2,3 --format json
run paper-check
run sweep --model sleigh-oscillator --axis vx0=1,2 --eps 0.1 --t 0:2:3 --order 3 --format csv
echo "$n commands, outputs in $out"
