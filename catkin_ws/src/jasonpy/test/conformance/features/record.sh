#!/bin/bash
# record.sh NAME... : Jason's trace of each NAME.asl here, with the oracle built by
# /work/shared/tools/jason-oracle/build.sh (ORACLE=its output folder, default /tmp/jason-oracle)
set -euo pipefail
cd "$(dirname "$0")"
oracle=${ORACLE:-/tmp/jason-oracle}/jason_debug
for n in "$@"; do
  n=$(basename "${n%.asl}")
  [ -f "$n.percepts" ] || yes '' | head -"${CYCLES:-40}" > "$n.percepts"
  [ -f "$n.inbox" ] || : > "$n.inbox"
  timeout 120 "$oracle" "$n.asl" "$n.percepts" --inbox "$n.inbox" --agent-name 0 > "$n.trace"
  echo "$n: $(wc -l < "$n.trace") trace lines"
done
