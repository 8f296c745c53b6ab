#include "fcgrasp/classic_closure_test.h"

#include <cstdio>
#include <cstdlib>
#include <limits>
#include <regex>
#include <vector>

extern "C" {
#include <libqhull_r/qhull_ra.h>
}

namespace fcgrasp {
namespace {

// qhull writes its messages to a FILE*; a memory stream keeps them out of the user's terminal
// and lets us turn them into a result.
class MemoryStream {
 public:
  MemoryStream() : file_(open_memstream(&buffer_, &size_)) {}
  ~MemoryStream() {
    if (file_) std::fclose(file_);
    std::free(buffer_);
  }
  MemoryStream(const MemoryStream&) = delete;
  MemoryStream& operator=(const MemoryStream&) = delete;
  FILE* file() const { return file_; }
  std::string Text() {
    if (!file_) return "";
    std::fflush(file_);
    return std::string(buffer_, size_);
  }

 private:
  char* buffer_ = nullptr;
  size_t size_ = 0;
  FILE* file_;
};

void Classify(const std::string& text, ClassicTestResult* r) {
  static const std::regex code("QH([0-9]{4})");
  std::smatch m;
  if (std::regex_search(text, m, code)) r->qhull_code = std::stoi(m[1]);
  r->message = text.substr(0, text.find('\n'));
  // Flat input (QH6154 "initial simplex is flat", QH6214 "not enough points") means rank < 6:
  // a verdict (not force closure). Other precision errors leave the question open.
  if (r->qhull_code == 6154 || r->qhull_code == 6214 || text.find("is flat") != std::string::npos ||
      text.find("not enough points") != std::string::npos) {
    r->status = QhullStatus::kFlat;
  } else if (text.find("precision error") != std::string::npos) {
    r->status = QhullStatus::kPrecision;
  } else {
    r->status = QhullStatus::kError;
  }
}

}  // namespace

ClassicTestResult ClassicClosureTest(const WrenchMatrix& wrenches) {
  ClassicTestResult result;
  const int k = static_cast<int>(wrenches.cols());
  if (!wrenches.allFinite()) {
    result.message = "non-finite wrench entry";
    return result;
  }
  if (k < 7) {
    result.status = QhullStatus::kFlat;
    result.qhull_code = 6214;
    result.message = std::to_string(k) + " wrenches, fewer than the 7 a 6D hull needs";
    return result;
  }
  if (k > kMaxHullWrenches) {
    result.message = std::to_string(k) + " wrenches, more than the " +
                     std::to_string(kMaxHullWrenches) + " a hull is built from";
    return result;
  }
  std::vector<coordT> points(wrenches.data(), wrenches.data() + 6 * k);
  MemoryStream errors;
  qhT qh_storage;
  qhT* qh = &qh_storage;
  qh_zero(qh, errors.file());
  char command[] = "qhull Qt";
  const int exit_code =
      qh_new_qhull(qh, 6, k, points.data(), False, command, nullptr, errors.file());
  if (exit_code == 0) {
    result.status = QhullStatus::kOk;
    double eps = std::numeric_limits<double>::infinity();
    facetT* facet;
    FORALLfacets { eps = std::min(eps, -facet->offset); }
    if (std::abs(eps) <= qh->DISTround) {
      // The origin is within qhull's own round-off bound of a facet: inside or outside cannot be
      // told in double precision (the boundary cases of DESIGN.md), so no verdict.
      result.status = QhullStatus::kPrecision;
      result.message = "origin within qhull's round-off (" + std::to_string(qh->DISTround) +
                       ") of a facet: distance " + std::to_string(eps);
    } else {
      result.force_closure = eps > 0.0;
      result.epsilon = result.force_closure ? eps : 0.0;
    }
  } else {
    Classify(errors.Text(), &result);
  }
  qh_freeqhull(qh, !qh_ALL);
  int curlong = 0, totlong = 0;
  qh_memfreeshort(qh, &curlong, &totlong);
  return result;
}

}  // namespace fcgrasp
