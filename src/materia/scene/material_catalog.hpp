// The material models a scene can name, derived from the registry (materials/registry.hpp): their
// parameters, units and defaults (`materia list materials`), and the parsing of a [[material]]
// table into model parameters.
#pragma once
#include <string>
#include <vector>

#include "materia/materials/material.hpp"
#include "materia/scene/reader.hpp"

namespace materia::scene {

struct ParamInfo {
  std::string key, unit, meaning, default_value;  ///< default_value "" = required (or one of a set)
};

/// A model, or a part of a composed solid (kind "eos" or "strength").
struct ModelInfo {
  std::string name, summary, dimensions, kind;
  std::vector<ParamInfo> params;
  std::vector<std::string> state;  ///< output fields of its history ("plastic_strain")
};

/// Every whole model, then the composed solid, then its parts, in the order `materia list
/// materials` prints them.
const std::vector<ModelInfo>& material_catalog();

/// Parse one [[material]] table for a scene of dimension dim whose grid has cells of cell_size (m;
/// the length of the artificial viscosity, which acts only where it is > 0).
materials::Material parse_material(toml::table& t, const std::string& file, int dim, Real cell_size = 0);

/// The history fields of the given materials' models, each name once (the particle columns of a run).
std::vector<materials::StateField> state_fields_of(const std::vector<materials::Material>& materials);
/// The grid node fields the scene's models need (materials::NodeField), each name once.
std::vector<materials::NodeField> node_fields_of(const std::vector<materials::Material>& materials);

/// Every history field that some registered model writes to output (what output.fields may name).
std::vector<std::string> state_output_names();

}  // namespace materia::scene
