// `materia list TOPIC`: what exists, with parameters, units and defaults.
#pragma once
#include <string>
#include <vector>

namespace materia::app {

/// Topics `materia list` knows.
const std::vector<std::string>& list_topics();
/// Print one topic to stdout; returns 2 for an unknown topic.
int list(const std::string& topic);

}  // namespace materia::app
