#!/bin/bash
# Instructions per control tick under callgrind, with start-up cancelled:
#   Ir/tick = (Ir(N2 ticks) - Ir(N1 ticks)) / (N2 - N1)
# for each scenario of bench_tick_callgrind (steady / transient x sim / loopback), and the same
# per predictPath of the 100-command queue (1 and 3 predictions). Prints a markdown table; keeps
# the callgrind files and a callgrind_annotate profile of the larger runs in OUT_DIR.
#
#   bench/callgrind_ticks.sh PATH_TO_bench_tick_callgrind OUT_DIR [N1 N2]
set -euo pipefail
program="$1"
out="$2"
n1="${3:-2000}"
n2="${4:-12000}"
mkdir -p "$out"

ir() {  # ir N scenario driver -> total Ir of the run
  local file="$out/callgrind.$2.$3.$1.out"
  valgrind --tool=callgrind --callgrind-out-file="$file" "$program" "$1" "$2" "$3" \
    >/dev/null 2>"$file.log"
  awk '/^summary:/ {print $2}' "$file"
}

echo "| scenario | driver | Ir (N1) | Ir (N2) | instructions per tick (N1 = $n1, N2 = $n2) |"
echo "| --- | --- | ---: | ---: | ---: |"
for scenario in steady transient; do
  for driver in sim loopback; do
    a=$(ir "$n1" "$scenario" "$driver")
    b=$(ir "$n2" "$scenario" "$driver")
    per=$(( (b - a) / (n2 - n1) ))
    echo "| $scenario | $driver | $a | $b | $per |"
    callgrind_annotate --inclusive=yes --threshold=99 \
      "$out/callgrind.$scenario.$driver.$n2.out" >"$out/profile.$scenario.$driver.txt" 2>/dev/null
  done
done
a=$(ir 1 predict sim)
b=$(ir 3 predict sim)
echo "| predictPath, 100 commands | (ideal, internal) | $a | $b | $(( (b - a) / 2 )) per prediction (N1 = 1, N2 = 3) |"
callgrind_annotate --inclusive=yes --threshold=99 "$out/callgrind.predict.sim.3.out" \
  >"$out/profile.predict.txt" 2>/dev/null
