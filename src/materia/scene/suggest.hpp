// "Did you mean" suggestions for unknown names.
#pragma once
#include <string>
#include <vector>

namespace materia::scene {

/// The candidate closest to `word` by edit distance, or "" if none is close.
std::string closest(const std::string& word, const std::vector<std::string>& candidates);

/// ", did you mean 'x'?" or "", plus the list of valid names.
std::string suggestion(const std::string& word, const std::vector<std::string>& candidates);

}  // namespace materia::scene
