// Named material parameter sets ([[material]] preset = "NAME"), each with its source; the scene's
// own keys override the preset's.
#pragma once
#include <string>
#include <vector>

#include <toml++/toml.h>

namespace materia::scene {

/// One preset: its name, what it is, where its values come from, and its [[material]] keys as TOML.
struct MaterialPreset {
  std::string name, summary, source, toml;
};

/// Every preset, in the order `materia list materials` prints them.
const std::vector<MaterialPreset>& material_presets();

/// If t has a `preset` key, merge the preset's keys into t (t's own keys win; a part table, such as
/// `strength`, is merged key by key unless t's names another `model`, which replaces it) and remove
/// `preset`. An unknown name is an InputError naming the file's line and the known presets.
void apply_material_preset(toml::table& t, const std::string& file);

}  // namespace materia::scene
