#!/usr/bin/env bash
# Cores hold the algorithm and its config only (issue 37 part 2, STYLE.md
# "Pure core"): fails listing every offending CMake line where
#  - a CMakeLists.txt under services/<svc>/core links a library of another
#    service's core (farsight::<other>_core, its proto or pyramid libraries),
#    except services/appearance/core -> farsight::geometry_core (the geometry
#    MLP, shared through the geometry core's public classifier header);
#  - a CMakeLists.txt under services/*/core or common/ links a service core
#    library from common/, farsight::sim_core from anywhere but sim, or a tool
#    or test library (defined under tools/ or tests/), or a DDS adapter
#    (farsight::*_dds);
#  - a CMakeLists.txt under services/*/core or common/ builds an executable
#    (tools go to tools/, benchmarks to tests/bench/).
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
cd "$root"

# Library names defined in a set of CMakeLists (comments stripped).
defined_libraries() {
  find "$@" -name CMakeLists.txt -print0 | xargs -0 sed 's/#.*//' |
    grep -oE 'farsight_add_(proto_)?library\([A-Za-z0-9_]+' | sed -E 's/.*\(//' | sort -u
}

# "file:line:farsight::lib" for every farsight:: reference in a CMakeLists.
references() {
  local file="$1"
  sed 's/#.*//' "$file" | grep -noE 'farsight::[A-Za-z0-9_]+' | sed "s|^|$file:|" || true
}

declare -A owner  # library -> service whose core defines it
for core in services/*/core; do
  svc="$(basename "$(dirname "$core")")"
  for lib in $(defined_libraries "$core"); do owner[$lib]="$svc"; done
done
declare -A tool  # libraries of tools/ and tests/
for lib in $(defined_libraries tools tests); do tool[$lib]=1; done

failures=()
check_file() {
  local file="$1" svc="$2"  # svc: the service whose core this is, "" for common/
  local ref lib where other
  if sed 's/#.*//' "$file" | grep -qE '(farsight_)?add_executable\('; then
    failures+=("$file: builds an executable (tools go to tools/, benchmarks to tests/bench/)")
  fi
  while IFS= read -r ref; do
    [ -n "$ref" ] || continue
    lib="${ref##*farsight::}"
    where="${ref%:farsight::*}"
    if [[ "$lib" == *_dds ]]; then
      failures+=("$where: links DDS adapter farsight::$lib")
      continue
    fi
    if [ -n "${tool[$lib]:-}" ]; then
      failures+=("$where: links tool or test library farsight::$lib")
      continue
    fi
    other="${owner[$lib]:-}"
    [ -n "$other" ] || continue        # a common/ or third-party library
    [ "$other" = "$svc" ] && continue  # the core's own libraries
    if [ "$svc" = appearance ] && [ "$lib" = geometry_core ]; then continue; fi
    if [ -z "$svc" ]; then
      failures+=("$where: common/ links service core library farsight::$lib")
    else
      failures+=("$where: $svc core links $other core library farsight::$lib")
    fi
  done < <(references "$file")
}

for core in services/*/core; do
  svc="$(basename "$(dirname "$core")")"
  while IFS= read -r -d '' file; do check_file "$file" "$svc"; done < <(find "$core" -name CMakeLists.txt -print0)
done
while IFS= read -r -d '' file; do check_file "$file" ""; done < <(find common -name CMakeLists.txt -print0)

if [ "${#failures[@]}" -gt 0 ]; then
  echo "cores and common/ must not link other cores, the simulator or tools:"
  printf '  %s\n' "${failures[@]}"
  exit 1
fi
echo "services/*/core and common/ link no other service's core (but appearance -> geometry_core), no sim_core, no tool library, and build no executable"
