// Plain text point lists (.xyz, .txt, .pts): x y z or x y z nx ny nz per line.

#include "readers.h"

namespace fcgrasp::frontend::internal {

Surface ReadXyz(const std::string& path, std::string_view data) {
  constexpr std::string_view kSeparators = " \t\v\f\r,";
  constexpr std::string_view kByteOrderMark = "\xEF\xBB\xBF";
  if (data.substr(0, kByteOrderMark.size()) == kByteOrderMark) {
    data.remove_prefix(kByteOrderMark.size());
  }
  std::vector<double> values;
  std::vector<std::string_view> tokens;
  size_t columns = 0, first_line = 0;  // of the first data line, which every line must match
  size_t pos = 0, line_number = 0;
  std::string_view line;
  while (NextLine(data, &pos, &line)) {
    ++line_number;
    Split(line, kSeparators, &tokens);
    if (tokens.empty() || tokens[0][0] == '#') continue;
    if (tokens.size() != 3 && tokens.size() != 6) {
      Fail(path, Line(line_number) + " has " + std::to_string(tokens.size()) +
                     " columns, expected 3 or 6");
    }
    if (columns == 0) {
      columns = tokens.size();
      first_line = line_number;
    } else if (tokens.size() != columns) {
      Fail(path, Line(line_number) + " has " + std::to_string(tokens.size()) + " columns, " +
                     Line(first_line) + " has " + std::to_string(columns));
    }
    for (const std::string_view token : tokens) {
      double value = 0;
      if (!ParseDouble(token, &value)) {
        Fail(path, Line(line_number) + ": " + Quote(token) + " is not a number");
      }
      values.push_back(value);
    }
  }
  if (values.empty()) Fail(path, "no points (only blank or comment lines)");
  const auto count = static_cast<Eigen::Index>(values.size() / columns);
  const Eigen::Map<const Eigen::MatrixXd> rows(values.data(), static_cast<Eigen::Index>(columns),
                                               count);
  Surface out;
  out.points = rows.topRows(3);
  if (columns == 6) out.normals = rows.bottomRows(3);
  return out;
}

}  // namespace fcgrasp::frontend::internal
