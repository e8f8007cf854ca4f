#!/usr/bin/env bash
# The bad-input matrix of the hardening issue, run the way a user's files would arrive:
# truncations at every 1/T of a valid small PLY (binary and ASCII), OBJ, glTF and GLB, and
# F byte-flip mutants of each, through `ao bake`, `ao render`, `ao eval` and `render` (and
# of an EXR and an RGBE environment through `env`, `render --environment`, `ao eval
# --environment` and `tonemap`), each
# run under a 60 s limit and an 8 GB address-space cap. A run passes when it exits 0, 1 or 2,
# and on failure prints one line and leaves no output. Prints the counts; exits 1 on any
# crash, hang, partial output or multi-line error.
#
#   scripts/bad-input-matrix.sh [BUILD=build/release] [T=64] [F=100]
set -uo pipefail
build=${1:-build/release}
T=${2:-64}
F=${3:-100}
chiaro=$(realpath "$build/apps/chiaro/chiaro")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"

# Seeds, made by chiaro itself (and an OBJ by hand).
"$chiaro" -q ao bake builtin:demo --samples 1 -o seed_bin.ply
"$chiaro" -q ao bake builtin:demo --samples 1 --ascii -o seed_ascii.ply
"$chiaro" -q ao bake builtin:demo --samples 1 -o seed.glb
"$chiaro" -q ao bake builtin:demo --samples 1 -o seed.gltf
{
  for v in "-1 0 -1" "1 0 -1" "1 0 1" "-1 0 1" "-0.5 0 -0.5" "0.5 0 -0.5" "0.5 1 -0.5" \
    "-0.5 1 -0.5"; do
    echo "v $v"
  done
  echo "f 1 2 3 4"; echo "f 5 6 7 8"; echo "f 1 2 6 5"
} > seed.obj
# An environment (EXR, and the same as Radiance RGBE) for `env`, `render --environment` and
# `ao eval --environment`.
"$chiaro" -q env sky --size 64x32 -o seed_env.exr
"$chiaro" -q tonemap seed_env.exr seed_env.hdr --op linear

declare -A count=([ok]=0 [refused]=0 [crash]=0 [hang]=0 [partial]=0 [multiline]=0)
failures=()

run_case() { # mutant file, command label, args…
  local file=$1 label=$2; shift 2
  rm -rf out.ply out.png evaldir err.txt
  (ulimit -v 8000000; timeout 60 "$chiaro" "$@" 2> err.txt > /dev/null)
  local rc=$?
  if ((rc == 0)); then
    count[ok]=$((count[ok] + 1))
  elif ((rc == 124)); then
    count[hang]=$((count[hang] + 1)); failures+=("hang: $label on $file")
  elif ((rc == 1 || rc == 2)); then
    count[refused]=$((count[refused] + 1))
    if [[ -e out.ply || -e out.png || -e evaldir ]]; then
      count[partial]=$((count[partial] + 1)); failures+=("partial output: $label on $file")
    fi
    if (($(wc -l < err.txt) != 1)); then
      count[multiline]=$((count[multiline] + 1)); failures+=("not one line: $label on $file")
    fi
  else
    count[crash]=$((count[crash] + 1)); failures+=("exit $rc: $label on $file")
    cp "$file" "$OLDPWD/crash-$(basename "$file")" 2>/dev/null
  fi
}

env_commands() { # mutant environment: the four commands that read one
  run_case "$1" "env" -q env "$1" -o evaldir --size 8 --levels 2 --samples 4
  run_case "$1" "render --environment" -q render builtin:spheres --environment "$1" --size 48x27 -o out.png
  run_case "$1" "ao eval --environment" -q ao eval builtin:demo --environment "$1" --views 1 \
    --size 48x27 --edge 4 --gt-samples 4 --no-timing --methods crytek -o evaldir
  run_case "$1" "tonemap" -q tonemap "$1" out.png
}

commands() { # mutant: the four commands on it
  run_case "$1" "ao bake" -q ao bake "$1" --samples 2 -o out.ply
  run_case "$1" "ao render" -q ao render "$1" --samples 1 --size 48x48 -o out.png
  run_case "$1" "render" -q render "$1" --size 48x27 -o out.png
  run_case "$1" "ao eval" -q ao eval "$1" --ground --views 1 --size 48x27 --edge 4 \
    --gt-samples 4 --no-timing --methods crytek -o evaldir
}

mutants=0
for seed in seed_bin.ply seed_ascii.ply seed.obj seed.gltf seed.glb seed_env.exr seed_env.hdr; do
  ext=${seed##*.}
  size=$(stat -c %s "$seed")
  run=commands
  [[ $seed == seed_env.* ]] && run=env_commands
  # The command lines must work on the valid file, or every mutant would be "refused".
  before=${count[ok]}
  $run "$seed"
  if ((count[ok] - before != 4)); then
    echo "bad-input matrix: a command fails on the valid $seed: $(cat err.txt)" >&2
    exit 1
  fi
  count[ok]=$before
  for ((k = 1; k <= T + F; k++)); do
    m="m$k.$ext"
    if ((k <= T)); then
      head -c $((size * k / (T + 1))) "$seed" > "$m"
    else
      cp "$seed" "$m"
      for ((f = 0; f < 1 + k % 4; f++)); do
        off=$(((RANDOM << 15 | RANDOM) % size))
        printf "\\x$(printf %02x $((RANDOM % 256)))" | dd of="$m" bs=1 seek=$off conv=notrunc status=none
      done
    fi
    mutants=$((mutants + 1))
    $run "$m"
    rm -f "$m"
  done
done
echo "bad-input matrix: $mutants mutants x 4 commands: ${count[ok]} read, ${count[refused]} refused;" \
  "${count[crash]} crashes, ${count[hang]} hangs, ${count[partial]} partial outputs," \
  "${count[multiline]} multi-line errors"
for f in "${failures[@]}"; do echo "  $f"; done
((count[crash] + count[hang] + count[partial] + count[multiline] == 0))
