// libFuzzer target: model text -> xml::parse_string -> xml::build. A ModelError or any other
// std::exception is the loader doing its job (a clean rejection); a crash, a sanitizer report, a
// hang (-timeout) or a blow-up past -rss_limit_mb is a finding.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "graph/diagnostics.h"
#include "xml/model_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  // The loader refuses more than 64 MiB itself; libFuzzer inputs stay far below (-max_len).
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const auto spec = drillbond::xml::parse_string(text, "fuzz.xml");
    drillbond::xml::BuildOptions options;
    const auto built = drillbond::xml::build(spec, options);
    // Touch the result so the optimiser keeps the build.
    if (built.probe_names.size() > (1u << 30)) std::abort();
    for (const auto& c : spec.cases) (void)drillbond::xml::case_overrides(spec, c, {});
  } catch (const drillbond::ModelError&) {
  } catch (const std::exception&) {
  }
  return 0;
}
