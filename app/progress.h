#pragma once
// Progress on stderr for work that takes more than a second: a bar with ETA on a terminal, a line
// every ~10 % otherwise; silent when quiet.
#include <string>

namespace drillbond::app {

class Progress {
 public:
  Progress(std::string label, double total, bool quiet);
  ~Progress();
  void update(double done);
  void finish();

 private:
  std::string label_;
  double total_;
  bool quiet_, tty_, shown_ = false, finished_ = false;
  double start_, last_ = 0;
  int last_decile_ = -1;
};

}  // namespace drillbond::app
