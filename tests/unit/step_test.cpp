// Step-level tests: one particle and one step through each scheme's verb list (what each scheme
// reads and writes, in order), and a particle sliding along a slip wall.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "materia/scene/build_simulation.hpp"
#include "materia/solver/step.hpp"
#include "test_files.hpp"

namespace {

using materia::Real;
namespace scene = materia::scene;
namespace solver = materia::solver;

/// A 2D scene of one particle (4 x 4 per cell; the box [lo, lo + h/4] holds one) moving at `velocity`.
std::string one_particle(const std::string& scheme, const std::string& shape, Real x, Real y,
                         const std::string& velocity, const std::string& gravity, const std::string& walls) {
  const std::string where = "[" + std::to_string(x) + ", " + std::to_string(y) + "]";
  const std::string to = "[" + std::to_string(x + 0.025) + ", " + std::to_string(y + 0.025) + "]";
  return "format = 1\n[simulation]\ndimension = 2\nend_time = 1.0\ntime_step = { fixed = 1e-3 }\n"
         "shape = \"" +
         shape + "\"\ntransfer = \"apic\"\nscheme = \"" + scheme + "\"\ngravity = " + gravity +
         "\n[grid]\norigin = [0.0, 0.0]\nsize = [1.0, 1.0]\ncell_size = 0.1\nboundary = " + walls +
         "\n[[material]]\nname = \"m\"\nmodel = \"linear_elastic\"\ndensity = 1000.0\n"
         "youngs_modulus = 1e6\npoisson_ratio = 0.3\n"
         "[[body]]\nname = \"b\"\nmaterial = \"m\"\nparticles_per_cell = 4\nvelocity = " +
         velocity + "\ngeometry = { box = { min = " + where + ", max = " + to + " } }\n";
}

/// Load the scene text, build the simulation and take `steps` steps of 1e-3 s.
std::unique_ptr<solver::Simulation<2>> run(const std::string& text, int steps = 1) {
  materia::test::TempDir dir;
  const auto s = scene::load_scene(dir.write("scene.toml", text), {});
  auto sim = scene::build_simulation<2>(s);
  scene::with_shape(s.shape, [&]<class S>() {
    for (int k = 0; k < steps; ++k) solver::step<2, S>(*sim, 1e-3);
  });
  return sim;
}

const char* open_walls = "{ x_min = \"open\", x_max = \"open\", y_min = \"open\", y_max = \"open\" }";

// A free particle translates: x += dt v, v and the stress unchanged, in every scheme and shape.
TEST(Step, OneParticleTranslatesInEveryScheme) {
  for (const char* scheme : {"usf", "usl", "musl"})
    for (const char* shape : {"linear", "bspline2", "cpdi"}) {
      SCOPED_TRACE(std::string(scheme) + " " + shape);
      auto sim = run(one_particle(scheme, shape, 0.4, 0.5, "[0.3, -0.2]", "[0.0, 0.0]", open_walls));
      const auto& p = sim->particles;
      ASSERT_EQ(p.size(), 1u);
      EXPECT_NEAR(p.velocity[0][0], 0.3, 1e-14);
      EXPECT_NEAR(p.velocity[0][1], -0.2, 1e-14);
      EXPECT_NEAR(p.position[0][0], p.position0[0][0] + 1e-3 * 0.3, 1e-15);
      EXPECT_NEAR(p.position[0][1], p.position0[0][1] - 1e-3 * 0.2, 1e-15);
      for (Real s : p.stress[0].c) EXPECT_NEAR(s, 0.0, 1e-9);
      EXPECT_EQ(sim->step, 1);
      EXPECT_DOUBLE_EQ(sim->time, 1e-3);
    }
}

// Under gravity a free particle falls: v = g dt and x += dt v_new (every scheme moves the
// particle with the updated grid velocity).
TEST(Step, OneParticleFallsWithTheUpdatedVelocity) {
  for (const char* scheme : {"usf", "usl", "musl"}) {
    SCOPED_TRACE(scheme);
    auto sim = run(one_particle(scheme, "bspline2", 0.4, 0.5, "[0.0, 0.0]", "[0.0, -10.0]", open_walls));
    const auto& p = sim->particles;
    EXPECT_NEAR(p.velocity[0][1], -1e-2, 1e-15);
    EXPECT_NEAR(p.position[0][1], p.position0[0][1] - 1e-5, 1e-16);
    EXPECT_NEAR(sim->external_work, 0.5 * p.mass[0] * 1e-4, 1e-12 * p.mass[0]);  // = the kinetic energy gained
  }
}

// The verb order: a particle at rest next to a fixed floor under gravity. USF takes the strain rate
// from the velocity mapped at the step's start (zero), so its first step leaves it unstressed; USL
// takes it from the updated velocity and MUSL from the remapped one, both of which the floor makes
// non-uniform, so they stress it.
TEST(Step, EachSchemeTakesItsStrainRateWhereItShould) {
  const char* floor = "{ x_min = \"open\", x_max = \"open\", y_min = \"fixed\", y_max = \"open\" }";
  for (const char* scheme : {"usf", "usl", "musl"}) {
    SCOPED_TRACE(scheme);
    auto sim = run(one_particle(scheme, "bspline2", 0.4, 0.0, "[0.0, 0.0]", "[0.0, -10.0]", floor));
    const Real syy = sim->particles.stress[0](1, 1);
    if (std::string(scheme) == "usf")
      EXPECT_EQ(syy, 0.0);
    else
      EXPECT_NE(syy, 0.0);
  }
}

// A particle inside the ghost band of a slip wall, sliding along it: the wall keeps its tangential
// velocity and holds the normal one at zero over several steps, in every scheme. (A lone particle
// gives every node its own velocity, so this does not see the ghost fold itself: the folds are
// tested node by node in walls_test.cpp, and through the stresses by V4.)
TEST(Step, SlidingAlongASlipWallKeepsTheTangentialVelocity) {
  const char* slip = "{ x_min = \"slip\", x_max = \"open\", y_min = \"open\", y_max = \"open\" }";
  for (const char* scheme : {"usf", "usl", "musl"})
    for (const char* shape : {"bspline2", "linear"}) {
      SCOPED_TRACE(std::string(scheme) + " " + shape);
      auto sim = run(one_particle(scheme, shape, 0.0, 0.5, "[0.0, 0.4]", "[0.0, 0.0]", slip), 5);
      const auto& p = sim->particles;
      EXPECT_NEAR(p.velocity[0][1], 0.4, 1e-13);
      EXPECT_NEAR(p.velocity[0][0], 0.0, 1e-13);
    }
}

}  // namespace
