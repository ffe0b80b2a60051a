#pragma once
// drillbond upgrade: rewrites every legacy MultiSpanBha element of a model file (numbered sections and
// stabilizers) into the equivalent Bha tool list from the bit up, leaving the rest of the file as it is
// (docs/cli.md, "upgrade"; docs/components/MultiSpanBha.md, "Migrating to Bha").
#include <cstddef>
#include <string>
#include <vector>

namespace drillbond::app {

struct UpgradedBha {
  std::string id;
  int line = 0;  // of the old element
  std::size_t modes = 0;
  // Largest relative difference of the kept modes' frequencies, old against new, over the file's own
  // parameters and each of its cases; the mode and case where it occurs ("" = the file's parameters).
  double largest_difference = 0;
  std::size_t worst_mode = 0;
  std::string worst_case;
  std::size_t elements_before = 0, elements_after = 0;
  double element_length = 0;  // [m], written for elements_per_span
};

struct ModelUpgrade {
  std::string text;                   // the upgraded file
  std::vector<UpgradedBha> upgraded;  // one per MultiSpanBha rewritten, in file order
  std::vector<std::string> notes;     // what the user should know (included files, fixed parameters)
};

// `text` is the file read from `path` (used in messages and to evaluate its parameters). Throws
// ModelError "path:line: error: ..." for a model that does not load or a MultiSpanBha it cannot map.
ModelUpgrade upgrade_model(const std::string& text, const std::string& path);

}  // namespace drillbond::app
