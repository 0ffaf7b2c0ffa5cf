#!/bin/bash
# record.sh NAME... : Jason's trace of each NAME.asl here, with the oracle that the guide's
# tools/jason-oracle/build.sh builds (ORACLE=its output folder, default build.sh's own, ~/.cache/jason-oracle)
set -euo pipefail
cd "$(dirname "$0")"
oracle=${ORACLE:-$HOME/.cache/jason-oracle}/jason_debug
if [ ! -x "$oracle" ]; then
  echo "record.sh: no Jason oracle at $oracle: build it with tools/jason-oracle/build.sh JASON_GIT_DIR OUT, then ORACLE=OUT" >&2
  exit 2
fi
for n in "$@"; do
  n=$(basename "${n%.asl}")
  # not `yes | head`: under pipefail yes's SIGPIPE would end the script, silently
  [ -f "$n.percepts" ] || printf '\n%.0s' $(seq "${CYCLES:-40}") > "$n.percepts"
  [ -f "$n.inbox" ] || : > "$n.inbox"
  timeout 120 "$oracle" "$n.asl" "$n.percepts" --inbox "$n.inbox" --agent-name 0 > "$n.trace"
  echo "$n: $(wc -l < "$n.trace") trace lines"
done
