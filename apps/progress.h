#pragma once

#include <chrono>
#include <condition_variable>
#include <iosfwd>
#include <mutex>
#include <string>
#include <thread>

namespace fcgrasp::apps {

/// A one-line progress display on a terminal: once a step has run for more than `delay`, a
/// line "fcgrasp: <step> (2.3 s)" is drawn and refreshed in place on `out` until the next step;
/// the line is erased when the object is destroyed. Steps shorter than `delay` print nothing,
/// and a disabled display (standard error is not a terminal) never prints.
class ProgressLine {
 public:
  ProgressLine(std::ostream& out, bool enabled,
               std::chrono::milliseconds delay = std::chrono::milliseconds(1000));
  ~ProgressLine();
  ProgressLine(const ProgressLine&) = delete;
  ProgressLine& operator=(const ProgressLine&) = delete;

  /// Starts a step (thread-safe); an empty name ends the current one.
  void Step(const std::string& name);

  /// True when standard error is a terminal.
  static bool StderrIsTerminal();

 private:
  void Run();
  void Clear();  // with mutex_ held

  std::ostream& out_;
  const bool enabled_;
  const std::chrono::milliseconds delay_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::string step_;
  std::chrono::steady_clock::time_point started_;
  bool drawn_ = false;
  bool stop_ = false;
  std::thread thread_;
};

}  // namespace fcgrasp::apps
