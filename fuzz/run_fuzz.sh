#!/usr/bin/env bash
# One libFuzzer run of one target (docs/architecture.md, "Sanitizers and
# fuzzing"); ctest calls it for the short CI runs (fuzz/CMakeLists.txt), a
# person for the long ones:
#   run_fuzz.sh <binary> <name> <seeds folder> <work folder> <seconds> [runs]
# The corpus grows in <work>/corpus (kept between runs), crashing inputs go
# to <work>/. Exits non-zero on any crash, leak, sanitizer report, hang
# longer than 10 s (-timeout) or memory above 2 GiB: libFuzzer's own verdict.
# Where the real clips of ../shared/data/real exist, their small text files
# (index files, ground truth) seed the text targets; BFAR_FUZZ_REAL_SCANS=1
# adds one real scan per dataset to the scan targets too (long runs: a
# 0.5 MB seed slows each execution, so the CI runs leave them out). Those
# files are copied into <work>, never into the repository.
set -euo pipefail
binary=$1 name=$2 seeds=$3 work=$4 seconds=$5 runs=${6:--1}
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
real=$here/../../shared/data/real
oxford=$real/oxford-2019-01-10-14-36-48-clip
radiate=$real/radiate-fog_6_0-clip

mkdir -p "$work/corpus" "$work/real"
# A real file as a seed, after the target's selector byte (fuzz_support.hpp).
real_seed() {  # <selector octal or ""> <file> <seed name>
  [ -f "$2" ] || return 0
  { [ -n "$1" ] && printf "\\$1"; cat "$2"; } >"$work/real/$3"
}
first_png() { find "$1" -name '*.png' 2>/dev/null | sort | head -1; }
case $name in
  scan_index)
    real_seed 000 "$oxford/radar.timestamps" oxford
    real_seed 002 "$radiate/Navtech_Polar.txt" radiate ;;
  ground_truth)
    real_seed 000 "$oxford/gt/radar_odometry.csv" oxford ;;
esac
if [ "${BFAR_FUZZ_REAL_SCANS:-0}" = 1 ]; then
  ox=$(first_png "$oxford/radar") ra=$(first_png "$radiate/Navtech_Polar")
  case $name in
    oxford_png) real_seed "" "$ox" oxford ;;
    png_gray) real_seed "" "$ra" radiate ;;
    dataset_scan) real_seed 000 "$ox" oxford; real_seed 005 "$ra" radiate ;;
    scan_file) real_seed 000 "$ox" oxford ;;
    any_scan) real_seed 000 "$ox" oxford; real_seed 003 "$ra" radiate ;;
  esac
fi

args=(-max_total_time="$seconds" -runs="$runs" -timeout=10 -rss_limit_mb=2048
      -print_final_stats=1 -artifact_prefix="$work/")
# libFuzzer takes one dictionary: the target's own, the scan targets' PNG
# and .npy words.
case $name in
  oxford_png | png_gray | dataset_scan) dicts=(png) ;;
  scan_file | any_scan) dicts=(png npy) ;;
  *) dicts=("$name") ;;
esac
for dict in "${dicts[@]}"; do cat "$here/dict/$dict.dict"; done >"$work/target.dict"
args+=(-dict="$work/target.dict")
# fuzz/regressions/<name>: the inputs of past findings, run first every time.
corpora=("$work/corpus" "$seeds/$name" "$work/real")
[ -d "$here/regressions/$name" ] && corpora+=("$here/regressions/$name")
exec "$binary" "${args[@]}" "${corpora[@]}"
