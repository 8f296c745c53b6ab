#include "apps/progress.h"

#include <unistd.h>

#include <iomanip>
#include <ostream>

namespace fcgrasp::apps {

ProgressLine::ProgressLine(std::ostream& out, bool enabled, std::chrono::milliseconds delay)
    : out_(out), enabled_(enabled), delay_(delay) {
  if (enabled_) thread_ = std::thread([this] { Run(); });
}

ProgressLine::~ProgressLine() {
  if (!enabled_) return;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
    Clear();
  }
  wake_.notify_all();
  thread_.join();
}

void ProgressLine::Step(const std::string& name) {
  if (!enabled_) return;
  std::lock_guard<std::mutex> lock(mutex_);
  Clear();
  step_ = name;
  started_ = std::chrono::steady_clock::now();
  wake_.notify_all();
}

bool ProgressLine::StderrIsTerminal() { return isatty(STDERR_FILENO) == 1; }

void ProgressLine::Clear() {
  if (!drawn_) return;
  out_ << "\r\033[K" << std::flush;
  drawn_ = false;
}

void ProgressLine::Run() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (!stop_) {
    wake_.wait_for(lock, std::chrono::milliseconds(200));
    if (stop_ || step_.empty()) continue;
    const auto running = std::chrono::steady_clock::now() - started_;
    if (running < delay_) continue;
    const double s = std::chrono::duration<double>(running).count();
    out_ << "\r\033[Kfcgrasp: " << step_ << " (" << std::fixed << std::setprecision(1) << s
         << " s)" << std::flush;
    drawn_ = true;
  }
}

}  // namespace fcgrasp::apps
