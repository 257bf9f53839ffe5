// A terminal progress line for long work: "label [=====>    ] 12/40 3.1/s ETA 9s".
//
// Draws on stderr only when stderr is a terminal and `quiet` is false;
// otherwise it is silent (logs and pipes stay clean).
//
// Thread-safety: Update() may be called from any thread (internally locked).
#pragma once

#include <chrono>
#include <mutex>
#include <string>

namespace screener {

class ProgressBar {
 public:
  ProgressBar(std::string label, bool quiet);
  ~ProgressBar();  // ends the line if anything was drawn

  // Records `done` of `total`; redraws at most ten times a second.
  void Update(long long done, long long total);
  // Text drawn after the counts from the next redraw on (e.g. a mean return).
  void SetSuffix(std::string suffix);

 private:
  std::string label_, suffix_;
  bool enabled_;
  bool drawn_ = false;
  std::mutex mu_;
  std::chrono::steady_clock::time_point start_, last_;
};

}  // namespace screener
