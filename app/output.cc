#include "app/output.h"

#include <charconv>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

namespace drillbond::app {

double now_seconds() {
  using namespace std::chrono;
  return duration<double>(steady_clock::now().time_since_epoch()).count();
}

std::string format_double(double v) {
  char buf[32];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

StreamingCsv::StreamingCsv(const std::string& final_path, const std::vector<std::string>& header)
    : final_(final_path), partial_(final_path + ".partial") {
  out_.open(partial_, std::ios::trunc);
  if (!out_) throw std::runtime_error("cannot write " + partial_);
  for (std::size_t k = 0; k < header.size(); ++k) out_ << (k ? "," : "") << header[k];
  out_ << "\n";
  last_flush_ = now_seconds();
}

StreamingCsv::~StreamingCsv() {
  if (open_) abandon("the program stopped before the run finished");
}

void StreamingCsv::row(const double* v, std::size_t n) {
  char buf[32];
  for (std::size_t k = 0; k < n; ++k) {
    if (k) out_.put(',');
    auto r = std::to_chars(buf, buf + sizeof buf, v[k]);
    out_.write(buf, r.ptr - buf);
  }
  out_.put('\n');
  if (++rows_since_flush_ >= 256) {
    rows_since_flush_ = 0;
    const double t = now_seconds();
    if (t - last_flush_ > 0.5) {
      out_.flush();
      last_flush_ = t;
    }
  }
}

void StreamingCsv::commit() {
  out_.flush();
  out_.close();
  open_ = false;
  std::error_code ec;
  std::filesystem::rename(partial_, final_, ec);
  if (ec) throw std::runtime_error("cannot rename " + partial_ + " to " + final_ + ": " + ec.message());
}

void StreamingCsv::abandon(const std::string& reason) {
  if (!open_) return;
  std::string one_line = reason;  // integrator messages span lines; the marker must stay one comment line
  for (char& c : one_line)
    if (c == '\n' || c == '\r') c = ' ';
  out_ << "# PARTIAL: " << one_line << "\n";
  out_.flush();
  out_.close();
  open_ = false;
}

void write_file_atomic(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::trunc);
    if (!out) throw std::runtime_error("cannot write " + tmp);
    out << text;
    if (!out.flush()) throw std::runtime_error("cannot write " + tmp);
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw std::runtime_error("cannot rename " + tmp + " to " + path + ": " + ec.message());
}

}  // namespace drillbond::app
