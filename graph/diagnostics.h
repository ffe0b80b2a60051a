#pragma once
// Source locations survive from the XML parser to the last compile phase, so every error can say
// "file:line: error: ..." about the element the user wrote (MuJoCo/Drake style).
#include <stdexcept>
#include <string>
#include <vector>

namespace drillbond {

struct SourceLocation {
  std::string file;  // empty when the object was built from C++
  int line = 0;      // 0 when unknown

  bool known() const { return !file.empty() || line > 0; }
  std::string str() const;  // "file:line" or "file" or "<c++>"
};

// Error in a model a user wrote: bad attribute, causal conflict, algebraic loop, ... . The message
// is complete and starts with "file:line: error: ".
class ModelError : public std::runtime_error {
 public:
  ModelError(const SourceLocation& where, const std::string& message);
  const SourceLocation& where() const { return where_; }
  const std::string& detail() const { return detail_; }

 private:
  SourceLocation where_;
  std::string detail_;
};

// Error detected in the middle of a run (non-finite state, integrator failure).
class RunError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace drillbond
