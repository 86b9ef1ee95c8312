// Dotted-path overrides of a parsed scene.
#include "materia/scene/overrides.hpp"

#include <sstream>
#include <vector>

#include "materia/core/error.hpp"
#include "materia/scene/suggest.hpp"

namespace materia::scene {

namespace {
std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> parts;
  std::string part;
  std::istringstream in(s);
  while (std::getline(in, part, sep)) parts.push_back(part);
  return parts;
}

/// The value as TOML, or as a bare string when it does not parse.
toml::node_view<toml::node> parse_value(toml::table& holder, const std::string& value) {
  try {
    holder = toml::parse("v = " + value);
  } catch (const toml::parse_error&) {
    holder = toml::table{};
    holder.insert("v", value);
  }
  return holder["v"];
}
}  // namespace

void apply_override(toml::table& root, const std::string& assignment) {
  const auto eq = assignment.find('=');
  const std::string bad = "--set " + assignment + ": ";
  if (eq == std::string::npos || eq == 0)
    throw InputError(bad + "expected key=value, e.g. --set simulation.end_time=0.2");
  const std::vector<std::string> path = split(assignment.substr(0, eq), '.');
  const std::string value = assignment.substr(eq + 1);
  toml::table* t = &root;
  for (std::size_t k = 0; k + 1 < path.size(); ++k) {
    toml::node* n = t->get(path[k]);
    if (!n) {
      t->insert(path[k], toml::table{});
      n = t->get(path[k]);
    }
    if (auto* arr = n->as_array()) {
      // An array of tables is addressed by the `name` of its element. A name may hold dots
      // (body.left.arm.velocity for the body "left.arm"): the longest run of segments that names
      // an element wins, and at least one segment must remain for the key.
      std::vector<std::pair<std::string, toml::table*>> elements;
      for (auto& e : *arr)
        if (auto* et = e.as_table())
          elements.emplace_back(et->get("name") ? et->get("name")->value_or(std::string{}) : std::string{}, et);
      toml::table* found = nullptr;
      std::string name;
      std::size_t last = k + 1;
      for (std::size_t j = path.size() - 1; j-- > k + 1 && !found;) {
        std::string candidate = path[k + 1];
        for (std::size_t q = k + 2; q <= j; ++q) candidate += "." + path[q];
        for (auto& [nm, et] : elements)
          if (nm == candidate) {
            found = et;
            name = candidate;
            last = j;
          }
      }
      if (!found) {
        std::vector<std::string> names;
        for (auto& el : elements) names.push_back(el.first);
        const std::string& first = path[k + 1];
        std::string all = first;  // the whole rest of the path: a name without a key
        for (std::size_t q = k + 2; q < path.size(); ++q) all += "." + path[q];
        bool names_one = k + 2 >= path.size();
        for (auto& el : elements) names_one = names_one || el.first == all;
        if (names_one) throw InputError(bad + "give a key inside " + path[k] + "." + all);
        throw InputError(bad + "no " + path[k] + " named '" + first + "'" + suggestion(first, names));
      }
      k = last;
      t = found;
      continue;
    }
    if (!n->is_table()) throw InputError(bad + "'" + path[k] + "' is a value, not a table");
    t = n->as_table();
  }
  toml::table holder;
  auto v = parse_value(holder, value);
  v.node()->visit([&](auto& x) { t->insert_or_assign(path.back(), x); });
}

}  // namespace materia::scene
