#!/usr/bin/env bash
# The READMEs are user documentation (issue 37, part 3): the top README fits
# in 350 lines, no README holds a dated log of past work (a "session N" or an
# ISO date), and the figures and decisions have their own files. History
# lives in git. Fails naming every offending file and line.
# usage: tests/lint/docs_are_user_docs.sh [ROOT]   (default: the repository)
set -euo pipefail
root="${1:-$(cd "$(dirname "$0")/../.." && pwd)}"
status=0

lines=$(wc -l < "$root/README.md")
if [ "$lines" -gt 350 ]; then
  echo "README.md: $lines lines, at most 350 (figures go to docs/results.md, decisions to docs/decisions.md)"
  status=1
fi

for f in docs/results.md docs/decisions.md; do
  if [ ! -f "$root/$f" ]; then
    echo "$f: missing"
    status=1
  fi
done

while IFS= read -r -d '' readme; do
  hits=$(grep -nE '[Ss]ession [0-9]+|20[0-9][0-9]-[0-9][0-9]-[0-9][0-9]' "$readme" || true)
  if [ -n "$hits" ]; then
    echo "${readme#"$root"/}: a dated log (history lives in git, figures in docs/results.md):"
    echo "$hits"
    status=1
  fi
done < <(find "$root" \( -path "$root/build" -o -path "$root/.git" \) -prune -o -name README.md -type f -print0)

if [ "$status" -eq 0 ]; then
  echo "READMEs are user docs: README.md $lines lines, no dated logs, docs/results.md and docs/decisions.md present"
fi
exit "$status"
