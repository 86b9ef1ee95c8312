// Typed, located access to one TOML table: unknown keys, wrong types and bad values are errors
// that name the file, line and column.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include <toml++/toml.h>

#include "materia/core/types.hpp"
#include "materia/scene/expression.hpp"

namespace materia::scene {

/// Reads keys of one table. Construction rejects keys not in `valid`. Defaults that are used are
/// written into the table, so that it ends up as the fully resolved scene.
class TableReader {
 public:
  TableReader(toml::table& table, std::string file, std::string context, std::vector<std::string> valid);

  const toml::node* get(const std::string& key) const;
  bool has(const std::string& key) const { return get(key) != nullptr; }

  /// "file:line:col" of a node (or of the table for a missing key).
  std::string where(const toml::node* n) const;
  std::string where(const std::string& key) const { return where(get(key)); }
  [[noreturn]] void fail(const std::string& key, const std::string& message) const;
  [[noreturn]] void fail_at(const toml::node* n, const std::string& message) const;

  Real real(const std::string& key, const char* unit) const;  ///< required
  Real real(const std::string& key, const char* unit, Real fallback) const;
  long integer(const std::string& key, long fallback) const;
  bool boolean(const std::string& key, bool fallback) const;
  std::string string(const std::string& key) const;  ///< required
  /// A required name (body, material, obstacle): non-empty, at most 64 characters, no comma, quote,
  /// backslash or control character (names are written into CSV rows and terminal lines).
  std::string name(const std::string& key) const;
  std::string string(const std::string& key, const std::string& fallback) const;
  /// One of `choices` (required unless fallback non-empty).
  std::string choice(const std::string& key, const std::vector<std::string>& choices,
                     const std::string& fallback = "") const;
  /// Array of exactly n numbers.
  std::vector<Real> reals(const std::string& key, int n, const char* unit) const;
  /// Array of n numbers or expression strings.
  std::vector<Expression> expressions(const std::string& key, int n, const std::string& allowed) const;
  toml::table* table(const std::string& key) const;

  /// Range checks on a value read from `key`.
  void positive(const std::string& key, Real v) const;
  void non_negative(const std::string& key, Real v) const;

  const std::string& file() const { return file_; }
  const std::string& context() const { return context_; }
  toml::table& raw() const { return table_; }

 private:
  Real as_real(const toml::node* n, const std::string& key) const;
  toml::table& table_;
  std::string file_, context_;
};

/// Expression or number at node n (one array element).
Expression expression_at(const TableReader& r, const toml::node* n, const std::string& key, const std::string& allowed);

}  // namespace materia::scene
