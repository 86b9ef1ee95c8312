// The material presets: parameter sets of the verification and application materials of the
// high-rate issue, with their sources (docs/scene.md, "Material presets").
#include "materia/scene/material_presets.hpp"

#include "materia/core/error.hpp"
#include "materia/scene/reader.hpp"
#include "materia/scene/suggest.hpp"

namespace materia::scene {

namespace {

// Johnson-Cook and Mie-Gruneisen sets as Uintah ships them (inputs/MPM/MaterialData) and as
// Johnson & Cook (1983, 1985) and Steinberg (1991) give them; the survey in
// ../shared/reference/high-rate-physics-brief.md, sections 2.5 and 3.2, lists each file.
const std::vector<MaterialPreset> presets = {
    {"ofhc_copper", "OFHC copper: Mie-Gruneisen + Johnson-Cook",
     "Johnson & Cook 1985 (A, B, n, C, m); Uintah OFHCCopper.xml (G, T_m, C_p); Mie-Gruneisen: Uintah "
     "MieGruneisenEOSAnnCopper.xml (Marsh 1980)",
     R"(model = "solid"
density = 8960.0
eos = { model = "mie_gruneisen", sound_speed = 3940.0, slope = 1.489, gamma0 = 2.02 }
strength = { model = "johnson_cook", shear_modulus = 46.0e9, a = 90.0e6, b = 292.0e6, n = 0.31, c = 0.025, m = 1.09, melt_temperature = 1356.0, specific_heat = 383.0 }
)"},
    {"annealed_copper", "annealed copper: Mie-Gruneisen + Johnson-Cook",
     "Uintah AnnCopper.xml (rho, G, A, B, n, C, m, T_m, C_p); Mie-Gruneisen: Uintah MieGruneisenEOSAnnCopper.xml",
     R"(model = "solid"
density = 8930.0
eos = { model = "mie_gruneisen", sound_speed = 3940.0, slope = 1.489, gamma0 = 2.02 }
strength = { model = "johnson_cook", shear_modulus = 45.45e9, a = 89.6e6, b = 292.0e6, n = 0.31, c = 0.025, m = 1.09, melt_temperature = 1356.0, specific_heat = 383.0 }
)"},
    {"wilkins_guinan_copper", "the copper of the Taylor-bar benchmark: linear EOS + J2 with linear hardening",
     "Wilkins & Guinan 1973 as used by Simo 1992 and Zienkiewicz et al. 1998 (verification I1): E = 117 GPa, "
     "nu = 0.35, sigma_y = 400 MPa, H = 100 MPa",
     R"(model = "solid"
density = 8930.0
eos = { model = "linear", bulk_modulus = 130.0e9 }
strength = { model = "j2", shear_modulus = 43.333333333e9, yield_stress = 400.0e6, hardening_modulus = 100.0e6 }
)"},
    {"steel_4340", "4340 steel: Mie-Gruneisen + Johnson-Cook",
     "Johnson & Cook 1985 via Uintah 4340Steel.xml (rho, G, A, B, n, C, m, T_m, C_p); Mie-Gruneisen: Steinberg "
     "1991 (c0 4578 m/s, s 1.33, Gamma0 1.67; Uintah's 4340 file holds an iron Hugoniot)",
     R"(model = "solid"
density = 7830.0
eos = { model = "mie_gruneisen", sound_speed = 4578.0, slope = 1.33, gamma0 = 1.67 }
strength = { model = "johnson_cook", shear_modulus = 80.0e9, a = 792.0e6, b = 510.0e6, n = 0.26, c = 0.014, m = 1.03, melt_temperature = 1793.0, specific_heat = 477.0 }
)"},
    {"aluminium_6061_t6", "aluminium 6061-T6: Mie-Gruneisen + Johnson-Cook",
     "Uintah 6061T6Al.xml (rho, G, A, B, n, C, m, T_m, C_p); Mie-Gruneisen: Uintah MieGrunEOS6061T6Al.xml",
     R"(model = "solid"
density = 2700.0
eos = { model = "mie_gruneisen", sound_speed = 5386.0, slope = 1.339, gamma0 = 1.99 }
strength = { model = "johnson_cook", shear_modulus = 26.0e9, a = 324.0e6, b = 114.0e6, n = 0.42, c = 0.002, m = 1.34, melt_temperature = 925.0, specific_heat = 896.0 }
)"},
    {"tungsten_alloy", "tungsten heavy alloy: Mie-Gruneisen + Johnson-Cook",
     "Uintah JetPenetration/cold_tungsten.xml (rho, G, A, B, n, C, m, T_m, C_p and the Mie-Gruneisen c0 3992 m/s, "
     "s 1.230, Gamma0 1.43); T_m is pure tungsten's (the alloy of Johnson & Cook 1983 melts near 1723 K)",
     R"(model = "solid"
density = 17600.0
eos = { model = "mie_gruneisen", sound_speed = 3992.0, slope = 1.230, gamma0 = 1.43 }
strength = { model = "johnson_cook", shear_modulus = 147.0e9, a = 1506.0e6, b = 176.5e6, n = 0.12, c = 0.016, m = 1.0, melt_temperature = 3695.0, specific_heat = 135.0 }
)"},
};

std::vector<std::string> names() {
  std::vector<std::string> n;
  for (const auto& p : presets) n.push_back(p.name);
  return n;
}

}  // namespace

const std::vector<MaterialPreset>& material_presets() {
  return presets;
}

void apply_material_preset(toml::table& t, const std::string& file) {
  const toml::node* node = t.get("preset");
  if (!node) return;
  std::vector<std::string> keys;  // the table's own keys, all valid here (parse_material checks them)
  for (const auto& [k, v] : t) keys.emplace_back(k.str());
  TableReader r(t, file, "[[material]]", keys);
  const auto name = node->value<std::string>();
  if (!name) r.fail("preset", "must be a string: the name of a preset (materia list materials)");
  const MaterialPreset* found = nullptr;
  for (const auto& p : presets)
    if (p.name == *name) found = &p;
  if (!found) r.fail("preset", "'" + *name + "' is not a preset" + suggestion(*name, names()));
  toml::table preset = toml::parse(found->toml);
  if (const toml::node* own = t.get("model"); own && own->value<std::string>() != preset["model"].value<std::string>())
    r.fail("model", "differs from the model of preset '" + *name + "' (" + *preset["model"].value<std::string>() +
                        "): leave model out, or leave the preset out");
  for (auto&& [key, value] : preset) {
    toml::node* own = t.get(key.str());
    if (!own) {
      t.insert(key, value);
      continue;
    }
    toml::table* own_table = own->as_table();
    const toml::table* preset_table = value.as_table();
    if (!own_table || !preset_table) continue;  // the scene's own value wins
    const toml::node* own_model = own_table->get("model");
    const toml::node* preset_model = preset_table->get("model");
    if (own_model && preset_model && own_model->value<std::string>() != preset_model->value<std::string>())
      continue;  // another model: the scene's table replaces the preset's
    for (auto&& [k, v] : *preset_table)
      if (!own_table->contains(k.str())) own_table->insert(k, v);
  }
  t.erase("preset");
}

}  // namespace materia::scene
