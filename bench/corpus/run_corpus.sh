#!/usr/bin/env bash
# Runs every mesh of a corpus built by build_corpus.sh through the steps a
# user takes, one mesh at a time (the maps are heavy: never two at once):
#
#   1. `vsdm prepare IN P --inner L... --report R.prepare.json` (every mesh,
#      with or without inner structures: vertex order, structure repairs,
#      the chords of the structures and of the outer boundary); a refusal
#      ends the mesh's run with prepare's reason;
#   2. `vsdm check P --inner L... --json` (sizes, the structures' share);
#   3. `vsdm map P --target T.json -o OUT --report R.json` under
#      /usr/bin/time -v, T the unit sphere holding one automatic ellipsoid
#      per inner structure;
# then writes OUT/table.md (table.py) from the reports.
#
#   bash bench/corpus/run_corpus.sh OUT [NAME...]
#
# NAME... runs only those meshes of OUT/manifest.tsv. A mesh whose map
# report exists is not run again (delete OUT/reports/NAME.map.json to redo
# it). MAP_TIMEOUT (seconds, default 1800) kills a map that runs longer; the
# table then says so. PREPARE_ARGS (words, default none) go to every
# prepare, e.g. PREPARE_ARGS=--keep-tips. VSDM as for build_corpus.sh.
set -uo pipefail

[ "$#" -ge 1 ] || { echo "usage: bash bench/corpus/run_corpus.sh OUT [NAME...]" >&2; exit 2; }
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
out=$(cd "$1" && pwd) || exit 2
shift
only=("$@")
vsdm=${VSDM:-$root/build/cli/vsdm}
timeout_s=${MAP_TIMEOUT:-1800}
read -r -a prepare_args <<<"${PREPARE_ARGS:-}"
manifest=$out/manifest.tsv
[ -f "$manifest" ] || { echo "run_corpus: no $manifest (run build_corpus.sh first)" >&2; exit 2; }
mkdir -p "$out/prepared" "$out/mapped" "$out/reports" "$out/targets" "$out/logs"

while IFS=$'\t' read -r name mesher file labels; do
  if [ "${#only[@]}" -gt 0 ]; then
    hit=0
    for n in "${only[@]}"; do [ "$n" = "$name" ] && hit=1; done
    [ "$hit" -eq 1 ] || continue
  fi
  [ -f "$out/reports/$name.map.json" ] && continue
  echo "== $(date +%T) $name ($mesher)"
  inner=()
  entries=()
  if [ "$labels" != "-" ]; then
    for l in ${labels//,/ }; do
      inner+=(--inner "$l")
      entries+=("{\"label\": $l, \"shape\": \"auto\"}")
    done
  fi
  prepared=$out/prepared/$name.mesh
  /usr/bin/time -v -o "$out/reports/$name.prepare.time" "$vsdm" prepare "$out/$file" "$prepared" ${inner[@]+"${inner[@]}"} \
    ${prepare_args[@]+"${prepare_args[@]}"} --report "$out/reports/$name.prepare.json" >"$out/logs/$name.prepare.log" 2>&1
  status=$?
  if [ "$status" -ne 0 ]; then
    echo "   prepare refused (exit $status): $(grep -m1 -E 'verdict|error' "$out/logs/$name.prepare.log")"
    printf '{"refused": "prepare", "exit_code": %d}\n' "$status" >"$out/reports/$name.map.json"
    continue
  fi
  "$vsdm" check "$prepared" ${inner[@]+"${inner[@]}"} --json "$out/reports/$name.check.json" >/dev/null 2>&1
  list=$(IFS=,; echo "${entries[*]:-}")
  printf '{"outer": {"type": "sphere", "center": [0, 0, 0], "radius": 1}, "inner": [%s]}\n' "$list" \
    >"$out/targets/$name.json"
  timeout "$timeout_s" /usr/bin/time -v -o "$out/reports/$name.time" "$vsdm" map "$prepared" \
    --target "$out/targets/$name.json" -o "$out/mapped/$name.mesh" --report "$out/reports/$name.map.json" \
    >"$out/logs/$name.map.log" 2>&1
  status=$?
  [ -f "$out/reports/$name.map.json" ] ||
    printf '{"killed": true, "timeout_s": %d, "exit_code": %d}\n' "$timeout_s" "$status" >"$out/reports/$name.map.json"
  echo "   map exit $status: $(grep -m1 'verdict' "$out/logs/$name.map.log" | cut -c1-150)"
done <"$manifest"

/usr/bin/python3 "$root/bench/corpus/table.py" "$out" >"$out/table.md" && echo "run_corpus: $out/table.md"
