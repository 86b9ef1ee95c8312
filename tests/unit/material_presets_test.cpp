// Material presets ([[material]] preset = "NAME", scene/material_presets.cpp): each parses in every
// dimension, equals its explicit table, the scene's keys override it, and bad names are errors.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include <toml++/toml.h>

#include "materia/core/error.hpp"
#include "materia/materials/material.hpp"
#include "materia/materials/wave_speed.hpp"
#include "materia/scene/material_catalog.hpp"
#include "materia/scene/material_presets.hpp"

namespace {

namespace mm = materia::materials;
using MGJC = mm::Solid<mm::eos::MieGruneisen, mm::strength::JohnsonCook>;
using MGJ2 = mm::Solid<mm::eos::MieGruneisen, mm::strength::J2>;

mm::Material parse(const std::string& text, int dim = 3) {
  toml::table t = toml::parse(text);
  return materia::scene::parse_material(t, "scene.toml", dim, 1e-3);
}

std::string error_of(const std::string& text) {
  try {
    parse(text);
  } catch (const materia::InputError& e) {
    return e.what();
  }
  return "";
}

TEST(MaterialPresets, EveryPresetParsesInEveryDimension) {
  ASSERT_GE(materia::scene::material_presets().size(), 5u);
  for (const auto& p : materia::scene::material_presets()) {
    SCOPED_TRACE(p.name);
    EXPECT_FALSE(p.source.empty());
    for (int dim : {1, 2, 3}) {
      const mm::Material m = parse("name = \"m\"\npreset = \"" + p.name + "\"\n", dim);
      const double c = dim == 1   ? mm::rest_wave_speed<1>(m)
                       : dim == 2 ? mm::rest_wave_speed<2>(m)
                                  : mm::rest_wave_speed<3>(m);
      EXPECT_TRUE(std::isfinite(c) && c > 1000 && c < 10000) << c;
    }
  }
}

TEST(MaterialPresets, APresetEqualsItsExplicitTableAndTheScenesKeysWin) {
  const auto& a = std::get<MGJC::Params>(parse("name = \"cu\"\npreset = \"ofhc_copper\"\n").params);
  const auto& b = std::get<MGJC::Params>(
      parse("name = \"cu\"\nmodel = \"solid\"\ndensity = 8960.0\n"
            "eos = { model = \"mie_gruneisen\", sound_speed = 3940.0, slope = 1.489, gamma0 = 2.02 }\n"
            "strength = { model = \"johnson_cook\", shear_modulus = 46.0e9, a = 90.0e6, b = 292.0e6, n = 0.31, "
            "c = 0.025, m = 1.09, melt_temperature = 1356.0, specific_heat = 383.0 }\n")
          .params);
  EXPECT_EQ(a.density, b.density);
  EXPECT_EQ(a.eos.sound_speed, b.eos.sound_speed);
  EXPECT_EQ(a.eos.gamma0, b.eos.gamma0);
  EXPECT_EQ(a.strength.a, b.strength.a);
  EXPECT_EQ(a.strength.n, b.strength.n);
  EXPECT_EQ(a.strength.melt_temperature, b.strength.melt_temperature);
  // One key of a part, and a top-level key, override; the rest of the part stays the preset's.
  const auto& c = std::get<MGJC::Params>(
      parse("name = \"cu\"\npreset = \"ofhc_copper\"\ndensity = 9000.0\nstrength = { c = 0.0 }\nviscosity = {}\n")
          .params);
  EXPECT_EQ(c.density, 9000.0);
  EXPECT_EQ(c.strength.c, 0.0);
  EXPECT_EQ(c.strength.a, 90.0e6);
  EXPECT_TRUE(c.viscosity.on);
  // Another strength model replaces the preset's table.
  const auto& d =
      std::get<MGJ2::Params>(parse("name = \"cu\"\npreset = \"ofhc_copper\"\n"
                                   "strength = { model = \"j2\", shear_modulus = 46.0e9, yield_stress = 1.0e8 }\n")
                                 .params);
  EXPECT_EQ(d.strength.yield_stress, 1.0e8);
  EXPECT_EQ(d.eos.sound_speed, 3940.0);
}

TEST(MaterialPresets, BadPresetsAreErrors) {
  const std::string typo = error_of("name = \"cu\"\npreset = \"ofhc_coper\"\n");
  EXPECT_NE(typo.find("not a preset"), std::string::npos) << typo;
  EXPECT_NE(typo.find("ofhc_copper"), std::string::npos) << typo;
  const std::string model = error_of("name = \"cu\"\nmodel = \"neo_hookean\"\npreset = \"ofhc_copper\"\n");
  EXPECT_NE(model.find("preset"), std::string::npos) << model;
  EXPECT_NE(error_of("name = \"cu\"\npreset = 3\n").find("must be a string"), std::string::npos);
  // A preset's part with a key its model does not take is the scene's mistake, named as usual.
  EXPECT_NE(
      error_of("name = \"cu\"\npreset = \"ofhc_copper\"\nstrength = { yield_stress = 1e8 }\n").find("yield_stress"),
      std::string::npos);
}

}  // namespace
