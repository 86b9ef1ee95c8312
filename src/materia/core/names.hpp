// One name table per closed choice (shape, transfer, scheme, wall kind, ...): the scene reader,
// the writers, `materia list` and the tests all read the same table, kept next to its enum.
#pragma once
#include <algorithm>
#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace materia {

/// A value of a closed choice, its name in scenes and output, and the line `materia list` prints.
template <class E>
struct Named {
  E value;
  std::string_view name;
  std::string_view summary;
};

/// The name of v in table t ("?" if absent, which a complete table never is).
template <class E, std::size_t N>
constexpr std::string_view name_of(const std::array<Named<E>, N>& t, E v) {
  for (const auto& n : t)
    if (n.value == v) return n.name;
  return "?";
}

/// The value named `name`, if any.
template <class E, std::size_t N>
std::optional<E> value_of(const std::array<Named<E>, N>& t, std::string_view name) {
  for (const auto& n : t)
    if (n.name == name) return n.value;
  return std::nullopt;
}

/// Every name of the table, in its order.
template <class E, std::size_t N>
std::vector<std::string> names_of(const std::array<Named<E>, N>& t) {
  std::vector<std::string> v;
  for (const auto& n : t) v.emplace_back(n.name);
  return v;
}

}  // namespace materia
