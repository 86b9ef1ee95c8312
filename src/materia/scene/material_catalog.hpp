// The material models a scene can name: their parameters, units and defaults (`materia list
// materials`), and the parsing of a [[material]] table into model parameters.
#pragma once
#include <string>
#include <vector>

#include "materia/materials/material.hpp"
#include "materia/scene/reader.hpp"

namespace materia::scene {

struct ParamInfo {
  std::string key, unit, meaning, default_value;  ///< default_value "" = required (or one of a set)
};

struct ModelInfo {
  std::string name, summary, dimensions;
  std::vector<ParamInfo> params;
};

/// Every model, in the order `materia list materials` prints them.
const std::vector<ModelInfo>& material_catalog();

/// Parse one [[material]] table (its name already read) for a scene of dimension dim.
materials::Material parse_material(toml::table& t, const std::string& file, int dim);

}  // namespace materia::scene
