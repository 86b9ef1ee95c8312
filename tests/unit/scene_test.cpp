// Scene loading (SCENE.md): a valid scene becomes typed values; every kind of bad input is an
// InputError naming the file, the line and the key, with a suggestion for unknown names; --set
// overrides change the loaded values and cannot invent keys.
#include <gtest/gtest.h>

#include <algorithm>
#include <regex>
#include <sstream>
#include <variant>

#include "materia/core/error.hpp"
#include "materia/scene/build_simulation.hpp"
#include "materia/scene/scene.hpp"
#include "test_files.hpp"

namespace {

using materia::InputError;
namespace scene = materia::scene;
namespace mm = materia::materials;

const std::string minimal_scene = R"(format = 1
title = "unit test block"

[simulation]
dimension = 2
end_time = 0.1

[grid]
origin = [0.0, 0.0]
size = [1.0, 1.0]
cell_size = 0.1

[[material]]
name = "steel"
model = "linear_elastic"
density = 7800.0
youngs_modulus = 2.0e11
poisson_ratio = 0.3

[[body]]
name = "block"
material = "steel"
geometry = { box = { min = [0.2, 0.2], max = [0.5, 0.5] } }
)";

/// The scene with the first occurrence of `from` replaced by `to`.
std::string edit(const std::string& text, const std::string& from, const std::string& to) {
  const auto pos = text.find(from);
  if (pos == std::string::npos) throw std::logic_error("edit: '" + from + "' not in the scene");
  return text.substr(0, pos) + to + text.substr(pos + from.size());
}

/// 1-based line of the first occurrence of `what` in `text`.
int line_of(const std::string& text, const std::string& what) {
  const auto pos = text.find(what);
  if (pos == std::string::npos) throw std::logic_error("line_of: '" + what + "' not in the scene");
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(pos), '\n'));
}

class SceneLoad : public ::testing::Test {
 protected:
  materia::test::TempDir dir;

  /// The InputError message of loading `text` (fails the test if it loads).
  std::string error_of(const std::string& text, const std::vector<std::string>& overrides = {}) {
    const std::string path = dir.write("scene.toml", text);
    try {
      scene::load_scene(path, overrides);
    } catch (const InputError& e) {
      return e.what();
    } catch (const std::exception& e) {
      ADD_FAILURE() << "expected an InputError, got another exception: " << e.what();
      return e.what();
    }
    ADD_FAILURE() << "the scene loaded, but it should have been rejected";
    return "";
  }
  scene::Scene load(const std::string& text, const std::vector<std::string>& overrides = {}) {
    return scene::load_scene(dir.write("scene.toml", text), overrides);
  }
  /// "<dir>/scene.toml:LINE:" : the location prefix of an error on that line.
  std::string at_line(int line) const {
    return (dir.path() / "scene.toml").string() + ":" + std::to_string(line) + ":";
  }
};

TEST_F(SceneLoad, MinimalSceneLoadsWithDefaults) {
  const scene::Scene s = load(minimal_scene);
  EXPECT_EQ(s.title, "unit test block");
  EXPECT_EQ(s.dimension, 2);
  EXPECT_DOUBLE_EQ(s.settings.end_time, 0.1);
  EXPECT_EQ(s.settings.time_step.mode, materia::solver::TimeStepMode::cfl);
  EXPECT_DOUBLE_EQ(s.settings.time_step.value, 0.3);
  EXPECT_EQ(s.shape, scene::ShapeKind::bspline2);
  EXPECT_EQ(s.settings.transfer, materia::transfer::Transfer::apic);
  EXPECT_EQ(s.settings.scheme, materia::transfer::Scheme::usl);
  EXPECT_DOUBLE_EQ(s.cell_size, 0.1);
  EXPECT_EQ(s.cells()[0], 10);
  EXPECT_EQ(s.cells()[1], 10);
  for (int f = 0; f < 4; ++f) EXPECT_EQ(s.walls[static_cast<std::size_t>(f)].kind, materia::boundary::WallKind::slip);
  ASSERT_EQ(s.materials.size(), 1u);
  EXPECT_EQ(s.materials[0].name, "steel");
  ASSERT_TRUE(std::holds_alternative<mm::LinearElastic::Params>(s.materials[0].params));
  const auto& le = std::get<mm::LinearElastic::Params>(s.materials[0].params);
  const double E = 2.0e11, nu = 0.3;
  EXPECT_DOUBLE_EQ(le.density, 7800.0);
  EXPECT_NEAR(le.lambda, E * nu / ((1 + nu) * (1 - 2 * nu)), 1e-6 * E);
  EXPECT_NEAR(le.mu, E / (2 * (1 + nu)), 1e-6 * E);
  ASSERT_EQ(s.bodies.size(), 1u);
  EXPECT_EQ(s.bodies[0].name, "block");
  EXPECT_EQ(s.bodies[0].material, 0);
  EXPECT_EQ(s.bodies[0].particles_per_cell, 2);
  ASSERT_EQ(s.bodies[0].velocity.size(), 2u);
  EXPECT_EQ(s.bodies[0].velocity[1].eval({}), 0.0);
  EXPECT_EQ(s.output.fields.size(), scene::particle_field_names().size());
  // The resolved scene records the defaults it used.
  EXPECT_NE(s.resolved_json.find("\"shape\""), std::string::npos);
  EXPECT_NE(s.resolved_json.find("bspline2"), std::string::npos);
}

TEST_F(SceneLoad, OtherElasticConstantsAndModels) {
  std::string t = edit(minimal_scene, "youngs_modulus = 2.0e11\npoisson_ratio = 0.3",
                       "bulk_modulus = 1.0e9\nshear_modulus = 3.0e8");
  t = edit(t, "model = \"linear_elastic\"", "model = \"neo_hookean\"");
  const auto s = load(t);
  ASSERT_TRUE(std::holds_alternative<mm::NeoHookean::Params>(s.materials[0].params));
  const auto& nh = std::get<mm::NeoHookean::Params>(s.materials[0].params);
  EXPECT_NEAR(nh.mu, 3.0e8, 1.0);
  EXPECT_NEAR(nh.lambda, 1.0e9 - 2.0 * 3.0e8 / 3, 1.0);
  // Tait fluid with its defaults.
  const auto f =
      load(edit(edit(t, "model = \"neo_hookean\"", "model = \"tait_fluid\""), "shear_modulus = 3.0e8\n", ""));
  ASSERT_TRUE(std::holds_alternative<mm::TaitFluid::Params>(f.materials[0].params));
  EXPECT_DOUBLE_EQ(std::get<mm::TaitFluid::Params>(f.materials[0].params).gamma, 7.0);
  EXPECT_DOUBLE_EQ(std::get<mm::TaitFluid::Params>(f.materials[0].params).viscosity, 0.0);
}

TEST_F(SceneLoad, UnknownKeyNamesTheLineAndSuggestsTheClosest) {
  const std::string t = edit(minimal_scene, "density = 7800.0", "densty = 7800.0");
  const std::string msg = error_of(t);
  EXPECT_NE(msg.find(at_line(line_of(t, "densty"))), std::string::npos) << msg;
  EXPECT_NE(msg.find("unknown key 'densty'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("did you mean 'density'"), std::string::npos) << msg;
}

TEST_F(SceneLoad, UnknownKeyInSimulation) {
  const std::string t = edit(minimal_scene, "end_time = 0.1", "end_time = 0.1\nshpe = \"linear\"");
  const std::string msg = error_of(t);
  EXPECT_NE(msg.find(at_line(line_of(t, "shpe"))), std::string::npos) << msg;
  EXPECT_NE(msg.find("did you mean 'shape'"), std::string::npos) << msg;
}

TEST_F(SceneLoad, WrongTypeNamesKeyAndLine) {
  const std::string t = edit(minimal_scene, "end_time = 0.1", "end_time = \"soon\"");
  const std::string msg = error_of(t);
  EXPECT_NE(msg.find(at_line(line_of(t, "end_time"))), std::string::npos) << msg;
  EXPECT_NE(msg.find("'end_time'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("number"), std::string::npos) << msg;
}

TEST_F(SceneLoad, WrongTypeForDimension) {
  const std::string t = edit(minimal_scene, "dimension = 2", "dimension = 2.5");
  const std::string msg = error_of(t);
  EXPECT_NE(msg.find(at_line(line_of(t, "dimension"))), std::string::npos) << msg;
  EXPECT_NE(msg.find("'dimension'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("integer"), std::string::npos) << msg;
}

TEST_F(SceneLoad, NegativeDensityNamesDensity) {
  const std::string t = edit(minimal_scene, "density = 7800.0", "density = -7800.0");
  const std::string msg = error_of(t);
  EXPECT_NE(msg.find(at_line(line_of(t, "density"))), std::string::npos) << msg;
  EXPECT_NE(msg.find("'density'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("positive"), std::string::npos) << msg;
}

TEST_F(SceneLoad, MissingSimulationTable) {
  const std::string t = edit(minimal_scene, "[simulation]\ndimension = 2\nend_time = 0.1\n", "");
  const std::string msg = error_of(t);
  EXPECT_NE(msg.find("simulation"), std::string::npos) << msg;
  EXPECT_NE(msg.find("required"), std::string::npos) << msg;
  EXPECT_NE(msg.find((dir.path() / "scene.toml").string()), std::string::npos) << msg;
}

TEST_F(SceneLoad, MissingRequiredKeyNamesIt) {
  const std::string msg = error_of(edit(minimal_scene, "cell_size = 0.1\n", ""));
  EXPECT_NE(msg.find("'cell_size'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("required"), std::string::npos) << msg;
}

TEST_F(SceneLoad, TomlSyntaxErrorNamesTheLine) {
  const std::string t = edit(minimal_scene, "end_time = 0.1", "end_time = = 0.1");
  const std::string msg = error_of(t);
  EXPECT_NE(msg.find(at_line(line_of(t, "end_time = ="))), std::string::npos) << msg;
  EXPECT_NE(msg.find("TOML syntax error"), std::string::npos) << msg;
}

TEST_F(SceneLoad, BadExpressionNamesTheLine) {
  const std::string t = edit(minimal_scene, "geometry = {", "velocity = [\"2 * X +\", \"0\"]\ngeometry = {");
  const std::string msg = error_of(t);
  EXPECT_NE(msg.find(at_line(line_of(t, "velocity"))), std::string::npos) << msg;
  EXPECT_NE(msg.find("bad expression"), std::string::npos) << msg;
  EXPECT_NE(msg.find("2 * X +"), std::string::npos) << msg;
}

TEST_F(SceneLoad, ExpressionWithAVariableNotAllowedHere) {
  // A body's initial velocity may read X, Y, Z but not t.
  const std::string t = edit(minimal_scene, "geometry = {", "velocity = [\"sin(t)\", \"0\"]\ngeometry = {");
  const std::string msg = error_of(t);
  EXPECT_NE(msg.find("bad expression"), std::string::npos) << msg;
  EXPECT_NE(msg.find(at_line(line_of(t, "velocity"))), std::string::npos) << msg;
  EXPECT_NE(msg.find("'t'"), std::string::npos) << msg;
  // A misspelt variable is as bad.
  const std::string typo =
      error_of(edit(minimal_scene, "geometry = {", "velocity = [\"0\", \"2 * Xx\"]\ngeometry = {"));
  EXPECT_NE(typo.find("bad expression"), std::string::npos) << typo;
  EXPECT_NE(typo.find("Xx"), std::string::npos) << typo;
}

TEST_F(SceneLoad, ValidExpressionIsEvaluated) {
  const auto s = load(edit(minimal_scene, "geometry = {", "velocity = [\"2 * X + pi\", \"-Y\"]\ngeometry = {"));
  materia::scene::ExprVars v;
  v.X = 0.5;
  v.Y = 0.25;
  EXPECT_NEAR(s.bodies[0].velocity[0].eval(v), 1.0 + 3.14159265358979323846, 1e-14);
  EXPECT_NEAR(s.bodies[0].velocity[1].eval(v), -0.25, 1e-15);
}

TEST_F(SceneLoad, UnknownMaterialInBodySuggestsTheClosest) {
  const std::string t = edit(minimal_scene, "material = \"steel\"", "material = \"steal\"");
  const std::string msg = error_of(t);
  EXPECT_NE(msg.find(at_line(line_of(t, "\"steal\""))), std::string::npos) << msg;
  EXPECT_NE(msg.find("'steal'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("did you mean 'steel'"), std::string::npos) << msg;
}

TEST_F(SceneLoad, UnknownModelSuggestsTheClosest) {
  const std::string msg = error_of(edit(minimal_scene, "model = \"linear_elastic\"", "model = \"neo_hooken\""));
  EXPECT_NE(msg.find("did you mean 'neo_hookean'"), std::string::npos) << msg;
}

TEST_F(SceneLoad, UnknownShapeValueSuggestsTheClosest) {
  const std::string msg = error_of(edit(minimal_scene, "end_time = 0.1", "end_time = 0.1\nshape = \"bspline\""));
  EXPECT_NE(msg.find("'shape'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("did you mean 'bspline"), std::string::npos) << msg;
}

TEST_F(SceneLoad, GridNotAWholeNumberOfCells) {
  const std::string msg = error_of(edit(minimal_scene, "cell_size = 0.1", "cell_size = 0.3"));
  EXPECT_NE(msg.find("'size'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("whole number of cells"), std::string::npos) << msg;
}

TEST_F(SceneLoad, SeedingFollowsTheLattice) {
  // Box [0.2, 0.5]^2, h = 0.1, 2 particles per cell and direction: 6 x 6 particles of volume 0.05^2.
  const auto s = load(minimal_scene);
  const auto sim = scene::build_simulation<2>(s);
  ASSERT_EQ(sim->particles.size(), 36u);
  // Every id once (the arrays are stored by block and stencil base, solver::sort_particles).
  std::vector<materia::Index> ids(sim->particles.id.begin(), sim->particles.id.end());
  std::sort(ids.begin(), ids.end());
  for (std::size_t i = 0; i < ids.size(); ++i) EXPECT_EQ(ids[i], static_cast<materia::Index>(i));
  for (std::size_t i = 0; i < sim->particles.size(); ++i) {
    EXPECT_NEAR(sim->particles.volume0[i], 0.0025, 1e-15);
    EXPECT_NEAR(sim->particles.mass[i], 7800.0 * 0.0025, 1e-12);
    for (int a = 0; a < 2; ++a) {
      EXPECT_GT(sim->particles.position[i][a], 0.2);
      EXPECT_LT(sim->particles.position[i][a], 0.5);
    }
  }
}

TEST_F(SceneLoad, BodyOutsideTheGridIsRejectedWhenBuilt) {
  const auto s = load(edit(minimal_scene, "min = [0.2, 0.2], max = [0.5, 0.5]", "min = [2.0, 2.0], max = [3.0, 3.0]"));
  try {
    scene::build_simulation<2>(s);
    FAIL() << "a body outside the grid was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'block'"), std::string::npos) << e.what();
  }
}

TEST_F(SceneLoad, MissingFormatIsRejected) {
  const std::string msg = error_of(edit(minimal_scene, "format = 1\n", ""));
  EXPECT_NE(msg.find("'format'"), std::string::npos) << msg;
}

TEST_F(SceneLoad, MissingSceneFileNamesIt) {
  const std::string path = (dir.path() / "no_such_scene.toml").string();
  try {
    scene::load_scene(path, {});
    FAIL() << "a missing file loaded";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

// ---- --set overrides ------------------------------------------------------------------------

TEST_F(SceneLoad, OverridesChangeTheLoadedValues) {
  const auto s =
      load(minimal_scene, {"simulation.end_time=0.2", "material.steel.density=8000", "grid.boundary.y_max=open",
                           "grid.boundary.x_min=fixed", "body.block.velocity=[0,-1]", "simulation.shape=gimp"});
  EXPECT_DOUBLE_EQ(s.settings.end_time, 0.2);
  EXPECT_DOUBLE_EQ(s.materials[0].density(), 8000.0);
  EXPECT_EQ(s.walls[3].kind, materia::boundary::WallKind::open);
  EXPECT_EQ(s.walls[0].kind, materia::boundary::WallKind::fixed);
  EXPECT_EQ(s.walls[1].kind, materia::boundary::WallKind::slip);
  ASSERT_EQ(s.bodies[0].velocity.size(), 2u);
  EXPECT_DOUBLE_EQ(s.bodies[0].velocity[0].eval({}), 0.0);
  EXPECT_DOUBLE_EQ(s.bodies[0].velocity[1].eval({}), -1.0);
  EXPECT_EQ(s.shape, scene::ShapeKind::gimp);
  // The resolved scene records the overridden values.
  EXPECT_NE(s.resolved_json.find("0.2"), std::string::npos);
  EXPECT_NE(s.resolved_json.find("gimp"), std::string::npos);
}

TEST_F(SceneLoad, OverrideBackToSlip) {
  const std::string t = edit(minimal_scene, "cell_size = 0.1", "cell_size = 0.1\nboundary = { y_max = \"open\" }");
  EXPECT_EQ(load(t).walls[3].kind, materia::boundary::WallKind::open);
  EXPECT_EQ(load(t, {"grid.boundary.y_max=slip"}).walls[3].kind, materia::boundary::WallKind::slip);
}

TEST_F(SceneLoad, OverrideOfUnknownKeyIsRejected) {
  const std::string msg = error_of(minimal_scene, {"simulation.end_tme=0.2"});
  EXPECT_NE(msg.find("end_tme"), std::string::npos) << msg;
  EXPECT_NE(msg.find("did you mean 'end_time'"), std::string::npos) << msg;
}

TEST_F(SceneLoad, OverrideOfUnknownTableIsRejected) {
  const std::string msg = error_of(minimal_scene, {"simulaton.end_time=0.2"});
  EXPECT_NE(msg.find("simulaton"), std::string::npos) << msg;
  EXPECT_NE(msg.find("did you mean 'simulation'"), std::string::npos) << msg;
}

TEST_F(SceneLoad, OverrideOfUnknownMaterialNameSuggestsTheClosest) {
  const std::string msg = error_of(minimal_scene, {"material.stel.density=1"});
  EXPECT_NE(msg.find("stel"), std::string::npos) << msg;
  EXPECT_NE(msg.find("did you mean 'steel'"), std::string::npos) << msg;
}

TEST_F(SceneLoad, OverrideReachesANameWithDots) {
  // Issue 27: a body named "block.left" is reached by body.block.left.KEY (the longest name wins).
  const std::string t = edit(minimal_scene, "name = \"block\"", "name = \"block.left\"");
  const auto s = load(t, {"body.block.left.velocity=[0,-2]"});
  ASSERT_EQ(s.bodies[0].velocity.size(), 2u);
  EXPECT_DOUBLE_EQ(s.bodies[0].velocity[1].eval({}), -2.0);
  const std::string msg = error_of(t, {"body.block.right.velocity=[0,-2]"});
  EXPECT_NE(msg.find("no body named 'block'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("block.left"), std::string::npos) << msg;  // the names there are
  const std::string key = error_of(t, {"body.block.left=3"});
  EXPECT_NE(key.find("give a key inside body.block.left"), std::string::npos) << key;
}

TEST_F(SceneLoad, MalformedOverrideIsRejected) {
  const std::string msg = error_of(minimal_scene, {"simulation.end_time"});
  EXPECT_NE(msg.find("key=value"), std::string::npos) << msg;
}

TEST_F(SceneLoad, OverrideWithBadValueIsRejectedByValidation) {
  const std::string msg = error_of(minimal_scene, {"material.steel.density=-5"});
  EXPECT_NE(msg.find("'density'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("--set"), std::string::npos) << msg;  // the location says the value came from --set
}

}  // namespace
