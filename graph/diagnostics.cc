#include "graph/diagnostics.h"

namespace drillbond {

std::string SourceLocation::str() const {
  if (file.empty() && line <= 0) return "<model>";
  if (line <= 0) return file;
  return (file.empty() ? std::string("<model>") : file) + ":" + std::to_string(line);
}

ModelError::ModelError(const SourceLocation& where, const std::string& message)
    : std::runtime_error(where.str() + ": error: " + message), where_(where), detail_(message) {}

}  // namespace drillbond
