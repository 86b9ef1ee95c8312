// The `materia` command line: run, check, list, bench, --version. Compiled in both precisions; the
// double build hands a single-precision scene or benchmark to the single build (core/types.hpp).
#include <omp.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>

#include "materia/app/bench.hpp"
#include "materia/app/cli.hpp"
#include "materia/app/console.hpp"
#include "materia/app/list.hpp"
#include "materia/app/memory.hpp"
#include "materia/app/options.hpp"
#include "materia/core/error.hpp"
#include "materia/io/output_directory.hpp"
#include "materia/scene/scene.hpp"

namespace {

using namespace materia;

int dispatch_run(const scene::Scene& s, const app::RunOptions& o) {
  switch (s.dimension) {
    case 1: return app::run_scene_1d(s, o);
    case 2: return app::run_scene_2d(s, o);
    default: return app::run_scene_3d(s, o);
  }
}

int dispatch_check(const scene::Scene& s) {
  switch (s.dimension) {
    case 1: return app::check_scene_1d(s);
    case 2: return app::check_scene_2d(s);
    default: return app::check_scene_3d(s);
  }
}

std::string default_output(const std::string& scene) {
  namespace fs = std::filesystem;
  const fs::path p(scene);
  const std::string stem =
      p.stem() == "scene" && p.has_parent_path() ? p.parent_path().filename().string() : p.stem().string();
  return "out/" + stem;
}

}  // namespace

namespace materia::app {

/// The other precision's command line, for a scene or benchmark that asks for it.
inline int other_precision(int argc, char** argv) {
#ifdef MATERIA_SINGLE
  return materia_cli_double(argc, argv);
#else
  return materia_cli_single(argc, argv);
#endif
}

int cli_main(int argc, char** argv) {
  CLI::App cli{"materia: explicit Material Point Method for large-deformation dynamics"};
  cli.require_subcommand(0, 1);
  bool show_version = false;
  cli.add_flag("--version", show_version, "print the version and exit");

  app::RunOptions ro;
  auto* run = cli.add_subcommand("run", "run a scene");
  run->add_option("scene", ro.scene, "scene file (TOML)")->required();
  run->add_option("-o,--output", ro.output, "output directory [default: out/<scene name>]");
  run->add_option("--set", ro.overrides, "override a scene value: key=value (dotted path)")->take_all();
  run->add_option("-t,--threads", ro.threads, "threads [default: one per 50000 particles, at most one per core]")
      ->check(CLI::Range(1, 1024));
  run->add_option("--steps", ro.max_steps, "stop after N steps (writing the final output)")
      ->check(CLI::NonNegativeNumber);
  run->add_flag("-q,--quiet", ro.quiet, "no progress line");
  run->add_flag("--overwrite", ro.overwrite, "replace the results in an existing output directory");

  std::string check_scene;
  std::vector<std::string> check_overrides;
  auto* check =
      cli.add_subcommand("check", "validate a scene and print its time step, wave speed, particles and memory");
  check->add_option("scene", check_scene, "scene file (TOML)")->required();
  check->add_option("--set", check_overrides, "override a scene value: key=value")->take_all();

  app::BenchOptions bo;
  auto* bench = cli.add_subcommand("bench", "measure throughput (particle-steps per second) on the benchmark decks");
  bench->add_option("--case", bo.case_name,
                    "block3d-bspline2-mls | block3d-linear-usl | block3d-gimp-usl | block3d-bspline2-usf | "
                    "block3d-bspline2-musl | dambreak2d | sweep3d [default: all but sweep3d]");
  bench->add_option("-t,--threads", bo.threads, "threads [default: all cores]")->check(CLI::Range(1, 1024));
  bench->add_option("--steps", bo.steps, "steps per case [default: 100]")->check(CLI::PositiveNumber);
  bench->add_option("--precision", bo.precision, "double or single [default: double]")
      ->check(CLI::IsMember({"double", "single"}));
  bench->add_flag("--json", bo.json, "one JSON object per line per result");
  bench->add_flag("--profile", bo.profile, "also print the wall time of each kernel of the step");

  std::string topic;
  auto* lst = cli.add_subcommand(
      "list", "list what exists: materials, shapes, transfers, schemes, boundaries, geometries, fields");
  lst->add_option("topic", topic, "what to list")->required();

  try {
    cli.parse(argc, argv);
  } catch (const CLI::Success& e) {
    return cli.exit(e);
  } catch (const CLI::ParseError& e) {
    cli.exit(e);
    return 2;
  }
  if (show_version) {
    std::printf("materia %s (git %s, %s build, double and single precision)\n", app::version().c_str(),
                app::git_commit().c_str(), app::build_type().c_str());
    return 0;
  }
  try {
    if (*lst) return app::list(topic);
    if (*bench) return bo.precision == precision_name ? app::bench(bo) : other_precision(argc, argv);
    if (*check) {
      const scene::Scene s = scene::load_scene(check_scene, check_overrides);
      if (s.precision != precision_name) return other_precision(argc, argv);
      app::check_memory(s);
      return dispatch_check(s);
    }
    if (*run) {
      for (int i = 0; i < argc; ++i) ro.command_line += (i ? " " : "") + std::string(argv[i]);
      const scene::Scene s = scene::load_scene(ro.scene, ro.overrides);
      if (s.precision != precision_name) return other_precision(argc, argv);
      app::check_memory(s);
      if (ro.output.empty()) ro.output = default_output(ro.scene);
      io::check_output_directory(
          ro.output, ro.overwrite ? io::OutputDirectory::Existing::overwrite : io::OutputDirectory::Existing::refuse);
      if (ro.threads > 0) omp_set_num_threads(ro.threads);
      app::install_signal_handlers();
      return dispatch_run(s, ro);
    }
    std::fputs(cli.help().c_str(), stderr);
    return 2;
  } catch (const InputError& e) {
    std::fprintf(stderr, "error: %s\n", printable(e.what()).c_str());
    return 2;
  } catch (const RunError& e) {
    std::fprintf(stderr, "error: %s\n", printable(e.what()).c_str());
    return 1;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "error: out of memory (see `materia check` for the memory estimate)\n");
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", printable(e.what()).c_str());
    return 1;
  }
}

}  // namespace materia::app

#ifdef MATERIA_SINGLE
int materia_cli_single(int argc, char** argv) {
  return materia::app::cli_main(argc, argv);
}
#else
int materia_cli_double(int argc, char** argv) {
  return materia::app::cli_main(argc, argv);
}
#endif
