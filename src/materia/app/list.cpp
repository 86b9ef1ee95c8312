// The catalogue printed by `materia list`. Keep it in agreement with docs/scene.md.
#include "materia/app/list.hpp"

#include <cstdio>
#include <string>

#include "materia/scene/material_catalog.hpp"
#include "materia/scene/material_presets.hpp"
#include "materia/scene/scene.hpp"
#include "materia/scene/suggest.hpp"

namespace materia::app {

const std::vector<std::string>& list_topics() {
  static const std::vector<std::string> t = {"materials", "shapes",  "transfers", "schemes", "boundaries", "geometries",
                                             "fields",    "contact", "obstacles", "loads",   "output",     "limits"};
  return t;
}

namespace {
void row(const char* name, const char* text) {
  std::printf("  %-14s %s\n", name, text);
}
/// One row per value of a closed choice, from its name table.
template <class E, std::size_t N>
void rows(const std::array<Named<E>, N>& table) {
  for (const auto& n : table)
    std::printf("  %-14s %.*s\n", n.name.data(), static_cast<int>(n.summary.size()), n.summary.data());
}
}  // namespace

int list(const std::string& topic) {
  if (topic == "materials") {
    std::printf("Material models ([[material]] model = NAME); every model needs name and density:\n");
    auto print_params = [](const scene::ModelInfo& m) {
      for (const auto& p : m.params)
        std::printf("    %-18s %-8s %s%s\n", p.key.c_str(), p.unit.c_str(), p.meaning.c_str(),
                    p.default_value.empty() ? "" : (" [default " + p.default_value + "]").c_str());
      for (const auto& f : m.state) std::printf("    (state: output field %s)\n", f.c_str());
    };
    std::string kind;
    for (const auto& m : scene::material_catalog()) {
      if (m.kind != kind) {
        kind = m.kind;
        std::printf("\n%s of model = \"solid\" ([material.%s] model = NAME):\n",
                    kind == "eos" ? "Equations of state" : "Strength models", kind.c_str());
      }
      if (m.kind.empty())
        std::printf("\n%s  (dimensions %s)\n  %s\n", m.name.c_str(), m.dimensions.c_str(), m.summary.c_str());
      else
        std::printf("\n  %s\n  %s\n", m.name.c_str(), m.summary.c_str());
      print_params(m);
    }
    std::printf(
        "\nElastic constants: exactly one pair of youngs_modulus + poisson_ratio, bulk_modulus + shear_modulus,\n"
        "or lame_lambda + shear_modulus.\n");
    std::printf("\nPresets ([[material]] preset = NAME; the table's own keys override the preset's):\n");
    for (const auto& p : scene::material_presets())
      std::printf("\n  %s\n  %s\n    source: %s\n", p.name.c_str(), p.summary.c_str(), p.source.c_str());
  } else if (topic == "shapes") {
    std::printf("Shape functions (simulation.shape) [default bspline2]:\n");
    rows(scene::shape_choices);
  } else if (topic == "transfers") {
    std::printf("Particle-grid transfers (simulation.transfer) [default apic]:\n");
    rows(transfer::transfer_choices);
  } else if (topic == "schemes") {
    std::printf("Stress-update orders (simulation.scheme) [default usl]:\n");
    rows(transfer::scheme_choices);
  } else if (topic == "boundaries") {
    std::printf("Grid face conditions ([grid] boundary = { x_min = ..., ... }) [default slip]:\n");
    rows(boundary::wall_choices);
  } else if (topic == "geometries") {
    std::printf("Body geometries ([[body]] geometry = { KIND = {...} }), lengths in m:\n");
    row("box", "{ min = [..], max = [..] }");
    row("sphere", "{ center = [..], radius = r } (a disk in 2D, a segment in 1D)");
    row("cylinder", "{ center = [..], radius = r, axis = [..], length = l } (3D; a disk in 2D)");
    row("union", "[g1, g2, ...]");
    row("difference", "[keep, remove]");
    row("intersection", "[g1, g2, ...]");
    row("file", "\"points.csv\": columns x, y[, z], volume (relative to the scene)");
  } else if (topic == "contact") {
    std::printf("Multi-field contact ([contact]; docs/scene.md, \"Contact and rigid bodies\"):\n");
    row("fields", "\"body\" (default), \"material\" or \"single\": what gets its own velocity field");
    row("friction", "Coulomb coefficient of every pair, or \"stick\" [default 0]");
    row("detection",
        "logistic (default), nodes, distance, extrapolated, penalty, smoothing: when a node is in contact");
    row("normal", "average (default), mass_gradient, volume_gradient, logistic: the contact normal");
    row("surface_offset", "cells: the cutoff of detection = \"distance\" [default 0.85 bspline2, 1.0 bspline3, 0.8]");
    row("compression", "true: also in contact while the normal traction is compressive [default false]");
    row("penalty_exponent", "gamma of detection = \"penalty\" [default 2]");
    row("smoothing_alpha", "alpha of detection = \"smoothing\" [default 1]");
    row("smoothing_beta", "beta of detection = \"smoothing\" [default 2]");
    row("pair", "[[contact.pair]] bodies = [\"a\", \"b\"] (materials = [...] by material), friction = mu: one pair");
  } else if (topic == "obstacles") {
    std::printf("Triangle-mesh obstacles ([[obstacle]], 3D; they do not move):\n");
    row("name", "names it in contact.csv and messages (required)");
    row("mesh", "ASCII or binary STL, relative to the scene (required): a closed surface or a height field");
    row("friction", "Coulomb coefficient or \"stick\" [default 0]");
    row("method", "\"penalty\" (default): springs on the particles; \"grid\": the grid collider");
    row("scale", "x -> scale x + translate [default 1]");
    row("translate", "m, [dx, dy, dz] [default 0]");
  } else if (topic == "loads") {
    std::printf("Body forces ([[load]], any number):\n");
    row("bodies", "the body names it acts on (required, non-empty)");
    row("body_force", "m/s^2, a D-array of numbers or expressions of x y z X Y Z t (required)");
  } else if (topic == "output") {
    std::printf("What is written ([output]):\n");
    row("every", "s between particle frames; 0 = the first and last only [default end_time / 10]");
    row("energy_every", "s between energy.csv rows; 0 = every step [default every / 10]");
    row("fields", "\"all\" (default) or a list of `materia list fields`");
    row("grid", "true: also grid frames (grid.pvd, .vti) at the particle frame times [default false]");
  } else if (topic == "limits") {
    std::printf("Bounds past which check and run refuse a scene ([limits]; raise them if you mean it):\n");
    row("steps", "time steps to end_time at the step of t = 0 [default 1e8]");
    row("frames", "particle files: end_time / output.every [default 1e4]");
    row("energy_rows", "energy.csv rows: end_time / output.energy_every [default 1e7]");
  } else if (topic == "fields") {
    std::printf("Particle output fields ([output] fields = \"all\" or a list):\n");
    for (const auto& f : scene::particle_field_names()) std::printf("  %s\n", f.c_str());
    for (const auto& f : scene::state_output_names())
      std::printf("  %-22s (the history of a material model; only with a model that has it)\n", f.c_str());
  } else {
    std::fprintf(stderr, "error: unknown topic '%s'%s\n", topic.c_str(),
                 scene::suggestion(topic, list_topics()).c_str());
    return 2;
  }
  return 0;
}

}  // namespace materia::app
