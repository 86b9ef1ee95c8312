// Options of `materia run` and `materia check` from the command line.
#pragma once
#include <string>
#include <vector>

namespace materia::app {

struct RunOptions {
  std::string scene;
  std::string output;                  ///< output directory (default: out/<scene name>)
  std::vector<std::string> overrides;  ///< --set key=value
  int threads = 0;                     ///< 0: app::choose_threads decides
  long max_steps = -1;                 ///< --steps N; -1: until end_time
  bool quiet = false;
  bool overwrite = false;
  std::string command_line;  ///< for run.json and log.txt
};

}  // namespace materia::app

namespace materia::scene {
struct Scene;
}

namespace materia::app {
/// Runs a loaded scene (per dimension: app/run_1d.cpp, run_2d.cpp, run_3d.cpp). Returns the exit code.
int run_scene_1d(const scene::Scene& s, const RunOptions& o);
int run_scene_2d(const scene::Scene& s, const RunOptions& o);
int run_scene_3d(const scene::Scene& s, const RunOptions& o);
/// `materia check`: prints the derived quantities of the scene.
int check_scene_1d(const scene::Scene& s);
int check_scene_2d(const scene::Scene& s);
int check_scene_3d(const scene::Scene& s);
}  // namespace materia::app
