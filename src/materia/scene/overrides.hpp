// `--set key=value` overrides of scene values (SCENE.md "Overrides").
#pragma once
#include <string>

#include <toml++/toml.h>

namespace materia::scene {

/// Apply one "dotted.path=value" override to the scene table. Tables inside arrays are addressed
/// by their `name` (material.water.viscosity). The value is parsed as TOML, or taken as a bare string.
/// Throws InputError for a malformed override or a path that does not exist.
void apply_override(toml::table& root, const std::string& assignment);

}  // namespace materia::scene
