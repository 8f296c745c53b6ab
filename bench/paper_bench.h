#pragma once

#include <iosfwd>
#include <string>
#include <vector>

namespace fcgrasp::bench {

/// `fcgrasp bench paper [--out DIR] [--json FILE] [--quick] [--seed S] [--threads N]`: the
/// paper's experiments (Tables I-III, Figures 3-4) on the 762-point sphere, mu 0.5, m 3, ours
/// and the classic qhull method in the same run; writes CSV, PNG plots (gnuplot) and a Markdown
/// report to DIR, and the headline figures as JSON. Returns 0, or 2 on bad usage.
int RunBenchPaper(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

/// The usage text.
std::string BenchUsage();

}  // namespace fcgrasp::bench
