#pragma once
// Output files that survive failures: CSV rows are streamed to "<name>.partial" and flushed as the
// run goes; only a complete run renames it over the previous file, so a failed re-run never
// destroys the last complete results. Small summary files are written to a temporary name and
// renamed.
#include <fstream>
#include <string>
#include <vector>

namespace drillbond::app {

class StreamingCsv {
 public:
  StreamingCsv(const std::string& final_path, const std::vector<std::string>& header);
  ~StreamingCsv();
  void row(const double* values, std::size_t n);  // flushed every ~0.5 s of wall time
  void commit();                                  // complete: rename .partial -> final
  // Failed or interrupted: keep "<name>.partial" with a last comment line saying why.
  void abandon(const std::string& reason);
  const std::string& partial_path() const { return partial_; }

 private:
  std::string final_, partial_;
  std::ofstream out_;
  bool open_ = true;
  long rows_since_flush_ = 0;
  double last_flush_ = 0;
};

// Writes text to path atomically (temporary file + rename). Throws std::runtime_error.
void write_file_atomic(const std::string& path, const std::string& text);

std::string format_double(double v);  // shortest round-trip representation
double now_seconds();                 // monotonic clock, for flush intervals and timings

}  // namespace drillbond::app
