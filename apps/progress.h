#pragma once
// A progress bar on stderr, shown only when stderr is a terminal and redrawn at most 10 times a
// second, so it neither pollutes redirected output nor slows short steps.

#include <chrono>

namespace backsub::cli {

class ProgressBar {
 public:
  explicit ProgressBar(double total);
  ~ProgressBar();  // erases the bar
  void update(double done);

 private:
  void draw(double done);
  double total_;
  bool enabled_;
  bool drawn_ = false;
  std::chrono::steady_clock::time_point last_;
};

}  // namespace backsub::cli
