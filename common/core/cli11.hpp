#pragma once
// CLI11, as every FarSight command line includes it (the farsight tool, the
// services' runtime, the benchmarks and training tools).
//
// GCC 12 reports a false -Wnull-dereference inside CLI11's inlined string
// splitting (CLI/StringTools.hpp); it is not our code. The warning fires
// where the inlined code lands, anywhere in the including file, so the
// suppression stays on for the rest of it rather than being popped here.
#pragma GCC diagnostic ignored "-Wnull-dereference"
#include <CLI/CLI.hpp>
