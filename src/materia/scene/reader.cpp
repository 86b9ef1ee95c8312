// Located, typed reading of TOML tables.
#include "materia/scene/reader.hpp"

#include <algorithm>
#include <cmath>

#include "materia/core/error.hpp"
#include "materia/scene/suggest.hpp"

namespace materia::scene {

TableReader::TableReader(toml::table& table, std::string file, std::string context, std::vector<std::string> valid)
    : table_(table), file_(std::move(file)), context_(std::move(context)) {
  for (const auto& [k, v] : table) {
    const std::string key(k.str());
    if (std::find(valid.begin(), valid.end(), key) == valid.end())
      fail_at(&v, "unknown key '" + key + "'" + suggestion(key, valid));
  }
}

const toml::node* TableReader::get(const std::string& key) const {
  return table_.get(key);
}

std::string TableReader::where(const toml::node* n) const {
  const toml::source_region& s = n ? n->source() : table_.source();
  if (s.begin.line == 0) return file_ + " (--set)";
  return file_ + ":" + std::to_string(s.begin.line) + ":" + std::to_string(s.begin.column);
}

void TableReader::fail(const std::string& key, const std::string& message) const {
  const toml::node* n = get(key);
  throw InputError(where(n) + ": " + context_ + (context_.empty() ? "" : ": ") + "'" + key + "' " + message);
}

void TableReader::fail_at(const toml::node* n, const std::string& message) const {
  throw InputError(where(n) + ": " + context_ + (context_.empty() ? "" : ": ") + message);
}

Real TableReader::as_real(const toml::node* n, const std::string& key) const {
  if (auto f = n->value_exact<double>()) {
    if (!std::isfinite(*f)) fail(key, "must be a finite number");
    return *f;
  }
  if (auto i = n->value_exact<int64_t>()) return static_cast<Real>(*i);
  fail_at(n, "'" + key + "' must be a number, not " +
                 std::string(toml::impl::node_type_friendly_names[static_cast<int>(n->type())]));
}

Real TableReader::real(const std::string& key, const char* unit) const {
  const toml::node* n = get(key);
  if (!n) fail(key, std::string("is required (a number, ") + unit + ")");
  return as_real(n, key);
}

Real TableReader::real(const std::string& key, const char* /*unit*/, Real fallback) const {
  const toml::node* n = get(key);
  if (!n) table_.insert(key, fallback);
  return n ? as_real(n, key) : fallback;
}

long TableReader::integer(const std::string& key, long fallback) const {
  const toml::node* n = get(key);
  if (!n) {
    table_.insert(key, int64_t{fallback});
    return fallback;
  }
  if (auto i = n->value_exact<int64_t>()) return static_cast<long>(*i);
  fail(key, "must be an integer");
}

bool TableReader::boolean(const std::string& key, bool fallback) const {
  const toml::node* n = get(key);
  if (!n) {
    table_.insert(key, fallback);
    return fallback;
  }
  if (auto b = n->value_exact<bool>()) return *b;
  fail(key, "must be true or false");
}

std::string TableReader::string(const std::string& key) const {
  const toml::node* n = get(key);
  if (!n) fail(key, "is required (a string)");
  if (auto s = n->value_exact<std::string>()) return *s;
  fail(key, "must be a string");
}

std::string TableReader::name(const std::string& key) const {
  const std::string v = string(key);
  if (v.empty()) fail(key, "must not be empty");
  if (v.size() > 64) fail(key, "must be at most 64 characters long");
  for (char ch : v) {
    const auto c = static_cast<unsigned char>(ch);
    if (c < 0x20 || c == 0x7f || ch == ',' || ch == '"' || ch == '\\') {
      std::string m = "may not hold a comma, a quote, a backslash or a control character (it names columns of ";
      m += "contact.csv and lines of the log): ";
      m += excerpt(v);
      fail(key, m);
    }
  }
  return v;
}

std::string TableReader::string(const std::string& key, const std::string& fallback) const {
  if (!has(key)) table_.insert(key, fallback);
  return string(key);
}

std::string TableReader::choice(const std::string& key, const std::vector<std::string>& choices,
                                const std::string& fallback) const {
  if (!has(key) && !fallback.empty()) {
    table_.insert(key, fallback);
    return fallback;
  }
  std::string list;
  for (std::size_t i = 0; i < choices.size(); ++i) list += (i ? " | " : "") + choices[i];
  if (!has(key)) fail(key, "is required: one of " + list);
  const toml::node* n = get(key);
  if (!n->is_string()) fail(key, "must be a string: one of " + list);
  const std::string v = string(key);
  if (std::find(choices.begin(), choices.end(), v) == choices.end())
    fail(key, "has the unknown value \"" + v + "\"" + suggestion(v, choices));
  return v;
}

std::vector<Real> TableReader::reals(const std::string& key, int n, const char* unit) const {
  const toml::node* node = get(key);
  const std::string want = "an array of " + std::to_string(n) + " numbers (" + unit + ", one per dimension)";
  if (!node) fail(key, "is required: " + want);
  const toml::array* a = node->as_array();
  if (!a || static_cast<int>(a->size()) != n) fail(key, "must be " + want);
  std::vector<Real> v;
  for (const auto& e : *a) v.push_back(as_real(&e, key));
  return v;
}

Expression expression_at(const TableReader& r, const toml::node* n, const std::string& key,
                         const std::string& allowed) {
  if (n->is_number()) {
    if (auto f = n->value<double>()) {
      if (!std::isfinite(*f)) r.fail_at(n, "'" + key + "' entries must be finite numbers");
      return Expression(*f);
    }
  }
  if (auto s = n->value_exact<std::string>())
    return Expression(*s, allowed, r.where(n) + ": " + r.context() + ": " + key);
  r.fail_at(n, "'" + key + "' entries must be numbers or expression strings");
}

std::vector<Expression> TableReader::expressions(const std::string& key, int n, const std::string& allowed) const {
  const toml::node* node = get(key);
  const toml::array* a = node ? node->as_array() : nullptr;
  if (!a || static_cast<int>(a->size()) != n)
    fail(key, "must be an array of " + std::to_string(n) + " numbers or expressions (one per dimension)");
  std::vector<Expression> v;
  for (const auto& e : *a) v.push_back(expression_at(*this, &e, key, allowed));
  return v;
}

toml::table* TableReader::table(const std::string& key) const {
  const toml::node* n = get(key);
  if (!n) return nullptr;
  if (!n->is_table()) fail(key, "must be a table");
  return table_.get(key)->as_table();
}

void TableReader::positive(const std::string& key, Real v) const {
  if (!(v > 0)) fail(key, "must be positive (got " + std::to_string(v) + ")");
}

void TableReader::non_negative(const std::string& key, Real v) const {
  if (!(v >= 0)) fail(key, "must be zero or positive (got " + std::to_string(v) + ")");
}

}  // namespace materia::scene
