#!/usr/bin/env bash
# Service and tool code must go through common/bus, never the Cyclone C API
# (issue 2: "No service code reaches around the layer"). Fails listing every
# offending line.
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
hits=$(grep -rnE '\bdds_[a-z_]+\s*\(|#include\s*[<"]dds/' "$root/services" "$root/tools" --include='*.cpp' --include='*.hpp' || true)
if [ -n "$hits" ]; then
  echo "direct Cyclone DDS use outside common/bus:"
  echo "$hits"
  exit 1
fi
echo "no direct dds_* calls in services/ or tools/"
