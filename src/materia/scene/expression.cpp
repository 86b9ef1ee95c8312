// muParser-backed scene expressions.
#include "materia/scene/expression.hpp"

#include <muParser.h>

#include <cmath>
#include <sstream>

#include "materia/core/error.hpp"

namespace materia::scene {

Expression::Expression(Real value) : source_(std::to_string(value)), constant_(value) {}

Expression::Expression(const std::string& source, const std::string& allowed, const std::string& where)
    : source_(source), allowed_(allowed), where_(where) {
  compile(where);
}

void Expression::compile(const std::string& where) {
  vars_ = std::make_unique<ExprVars>();
  parser_ = std::make_unique<mu::Parser>();
  try {
    auto define = [&](const char* name, double* ptr) {
      if (allowed_.find(name[0]) != std::string::npos) parser_->DefineVar(name, ptr);
    };
    define("x", &vars_->x);
    define("y", &vars_->y);
    define("z", &vars_->z);
    define("X", &vars_->X);
    define("Y", &vars_->Y);
    define("Z", &vars_->Z);
    define("t", &vars_->t);
    parser_->DefineConst("pi", 3.14159265358979323846);
    parser_->DefineConst("e", 2.71828182845904523536);
    parser_->SetExpr(source_);
    const auto used = parser_->GetUsedVar();  // also checks the syntax
    for (const auto& [name, ptr] : used) {
      // GetUsedVar also lists names that were never defined (it parses with undefined variables
      // allowed), so a variable not allowed here (or a typo) must be rejected now, not at Eval.
      if (name.size() != 1 || allowed_.find(name[0]) == std::string::npos)
        throw mu::Parser::exception_type("unknown variable '" + name + "'");
      if (name == "t") uses_time_ = true;
      if (name == "x" || name == "y" || name == "z") uses_position_ = true;
    }
    if (used.empty()) {
      const double value = parser_->Eval();
      if (!std::isfinite(value))
        throw InputError(where + ": the expression \"" + excerpt(source_) + "\" evaluates to " + std::to_string(value) +
                         ", not a finite number");
      constant_ = static_cast<Real>(value);
      parser_.reset();
      vars_.reset();
    }
  } catch (const mu::Parser::exception_type& e) {
    std::string allowed;
    for (char c : allowed_) allowed += std::string(allowed.empty() ? "" : ", ") + c;
    throw InputError(where + ": bad expression \"" + excerpt(source_) + "\": " + excerpt(e.GetMsg(), 200) +
                     " (variables allowed here: " + (allowed.empty() ? "none" : allowed) + "; constants pi, e)");
  }
}

Expression::Expression(const Expression& o)
    : source_(o.source_),
      allowed_(o.allowed_),
      where_(o.where_),
      constant_(o.constant_),
      uses_time_(o.uses_time_),
      uses_position_(o.uses_position_) {
  if (o.parser_) compile(where_.empty() ? "expression" : where_);
}

Expression& Expression::operator=(const Expression& o) {
  if (this != &o) *this = Expression(o);
  return *this;
}

Expression::Expression(Expression&&) noexcept = default;
Expression& Expression::operator=(Expression&&) noexcept = default;
Expression::~Expression() = default;

Real Expression::eval(const ExprVars& v) const {
  if (!parser_) return constant_;
  *vars_ = v;
  return static_cast<Real>(parser_->Eval());
}

}  // namespace materia::scene

namespace materia::scene {

Real Expression::eval_finite(const ExprVars& v) const {
  const Real value = eval(v);
  if (!std::isfinite(value)) {
    std::ostringstream m;
    m.precision(6);
    m << (where_.empty() ? std::string("expression") : where_) << ": \"" << excerpt(source_) << "\" gives " << value;
    if (uses_time_) m << " at t = " << v.t << " s";
    if (allowed_.find_first_of("XYZxyz") != std::string::npos)
      m << " at X = (" << v.X << ", " << v.Y << ", " << v.Z << "), x = (" << v.x << ", " << v.y << ", " << v.z << ")";
    m << ", not a finite number";
    throw RunError(m.str());
  }
  return value;
}

}  // namespace materia::scene
