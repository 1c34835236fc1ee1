#pragma once
// One YAML configuration laid over another: what a launcher does when it
// writes a service's config from its own settings plus a user's additions
// (farsight sim-test's --planner-yaml). Mappings merge key by key, at every
// depth; any other value in `extra` (a scalar, a list) replaces the base's.
// Appending the texts instead would give a key twice, which ConfigReader
// rejects (yaml-cpp would read only the first).

#include <string>

#include "common/core/result.hpp"

namespace farsight::config {

// `base` with `extra` laid over it, as YAML text. Errors name `extra_origin`
// ("--planner-yaml: ..."): invalid YAML, or a top level that is not a
// mapping. An empty or null `extra` gives `base` back as it is.
Result<std::string> overlayYaml(const std::string& base, const std::string& extra, const std::string& extra_origin);

// One command-line override "section.key=value" (any depth of dotted keys;
// the value is read as YAML: 3, 1e-4, true, [1, 2], text) as the YAML mapping
// it stands for ({section: {key: value}}), to lay over a config with
// overlayYaml. Errors name the item: no '=', an empty key or path part, a
// value that is not YAML.
Result<std::string> setItemToYaml(const std::string& item);

}  // namespace farsight::config
