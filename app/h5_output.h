#pragma once
// Results as one HDF5 file per run (`--format h5`, `<simulation format="h5">`; docs/cli.md):
//   /results/<column>  and  /energy/<column>   1-D float64 datasets, chunked (4096 rows) and
//                                              compressed (shuffle + deflate 4), attribute "unit"
//   /results, /energy  attribute "columns": the column names in CSV order
//   /                  attributes "run_json" (the run.json text), "status", "model", "case",
//                      "tool_version", "input_sha256"
// Written to "<name>.partial" like the CSV files and renamed by the caller's OutputSet; every
// HDF5 call is checked and a failure becomes OutputError.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace drillbond::app {

struct ColumnInfo {
  std::string name, unit;
};

class H5ResultsFile {
 public:
  H5ResultsFile(const std::string& final_path, const std::vector<ColumnInfo>& results,
                const std::vector<ColumnInfo>& energy);
  ~H5ResultsFile();
  H5ResultsFile(const H5ResultsFile&) = delete;
  H5ResultsFile& operator=(const H5ResultsFile&) = delete;

  // Return false once a write has failed (error() says why).
  bool results_row(const double* values);
  bool energy_row(const double* values);
  // Writes the buffered rows and the root attributes, closes and fsyncs. Throws OutputError.
  void finish(const std::string& status, const std::vector<std::pair<std::string, std::string>>& attributes);
  // Failed run: closes what can be closed, with status "partial" and the reason as attributes.
  void abandon(const std::string& reason, const std::vector<std::pair<std::string, std::string>>& attributes);

  bool failed() const { return !error_.empty(); }
  const std::string& error() const { return error_; }
  const std::string& partial_path() const { return partial_; }
  const std::string& final_path() const { return final_; }

 private:
  struct Group;
  bool append(Group& g, const double* values);
  void flush(Group& g);
  void write_root_attributes(const std::vector<std::pair<std::string, std::string>>& attributes);
  void close_all();
  void fail(const std::string& what);

  std::string final_, partial_, error_;
  std::int64_t file_ = -1;  // hid_t
  std::unique_ptr<Group> results_, energy_;
};

}  // namespace drillbond::app
