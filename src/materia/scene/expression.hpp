// Scene expressions (muParser), compiled once when the scene loads, evaluated outside hot loops.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "materia/core/types.hpp"

namespace mu {
class Parser;
}

namespace materia::scene {

/// Values of the variables an expression may read: x y z (current position, m), X Y Z (initial
/// position, m), t (time, s). Always double (muParser's value type), in either precision's build.
struct ExprVars {
  double x = 0, y = 0, z = 0, X = 0, Y = 0, Z = 0, t = 0;
};

/// A compiled expression or a constant. Evaluation is not thread-safe: use one copy per thread
/// (copies recompile).
class Expression {
 public:
  Expression() = default;
  /// A constant value.
  explicit Expression(Real value);
  /// Compile `source`; `allowed` lists the variable names it may use (e.g. "XYZ", "t", "xyzXYZt").
  /// `where` names the key for error messages ("scene.toml:12:5: body.column.velocity[0]").
  Expression(const std::string& source, const std::string& allowed, const std::string& where);
  Expression(const Expression& other);
  Expression& operator=(const Expression& other);
  Expression(Expression&&) noexcept;
  Expression& operator=(Expression&&) noexcept;
  ~Expression();

  Real eval(const ExprVars& v) const;
  /// eval, and a RunError naming the key, the expression and the variables when the value is not
  /// finite (0/0, 1/0, sqrt(-1), an overflow).
  Real eval_finite(const ExprVars& v) const;
  /// The key it was read from ("scene.toml:12:5: [[body]] column: velocity[0]"), or empty.
  const std::string& where() const { return where_; }
  bool is_constant() const { return !parser_; }
  /// True if the value may change with t.
  bool depends_on_time() const { return uses_time_; }
  /// True if the value depends on the current position x, y, z.
  bool depends_on_position() const { return uses_position_; }
  const std::string& source() const { return source_; }

 private:
  void compile(const std::string& where);
  std::string source_, allowed_, where_;
  Real constant_ = 0;
  bool uses_time_ = false, uses_position_ = false;
  std::unique_ptr<ExprVars> vars_;
  std::unique_ptr<mu::Parser> parser_;
};

}  // namespace materia::scene
