#pragma once

// A verb's options, each declared once: the parser (CLI11, Debian's libcli11-dev), the --help
// text and the checks that name the flag all come from the same declaration. CLI11 itself is
// included by option_table.cc alone.

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "cli/arguments.h"

namespace fcgrasp::cli {

/// A value's check: `ok(value)`, else the UsageError "FLAG must be WHAT, got VALUE".
template <typename T>
struct Range {
  std::function<bool(T)> ok;
  std::string what;
};

/// The options of one verb. Declare them in --help's order (each Group starts a heading), then
/// Parse. Each option's action runs once per occurrence, in declaration order, after the whole
/// command line was read; a later occurrence of a scalar option wins over an earlier one.
class OptionTable {
 public:
  /// `usage` is --help's first line ("usage: fcgrasp plan [FILE...] [options]"), `about` the
  /// text under it and `footer` the text at its end (exit statuses).
  OptionTable(std::string usage, std::string about, std::string footer);
  ~OptionTable();
  OptionTable(OptionTable&&) noexcept;
  OptionTable& operator=(OptionTable&&) noexcept;

  /// The following options go under this heading of --help.
  void Group(const std::string& title);
  /// An option with a value, shown as "FLAG PLACEHOLDER"; `take` gets each occurrence's text
  /// and may throw UsageError.
  void Value(const std::string& flag, const std::string& placeholder, const std::string& help,
             std::function<void(const std::string&)> take);
  /// An option without a value.
  void Flag(const std::string& flag, const std::string& help, std::function<void()> take);
  /// The command line's arguments that are no option, each in turn, to `take`.
  void Positional(const std::string& name, const std::string& help,
                  std::function<void(const std::string&)> take);

  /// A number read whole (ParseNumber's errors) into `*target`, then checked by `range`.
  template <typename T>
  void Number(const std::string& flag, const std::string& placeholder, const std::string& help,
              T* target, Range<T> range = {}) {
    Value(flag, placeholder, help, [flag, target, range](const std::string& text) {
      const T value = ParseNumber<T>(flag, text);
      if (range.ok) Require(range.ok(value), flag, range.what, value);
      *target = value;
    });
  }

  /// Reads `args`, running the actions. False when --help (or -h) was given: nothing ran then.
  /// Throws UsageError: "unknown option '--x'", "--x needs a value", or an action's own.
  bool Parse(const std::vector<std::string>& args);
  /// The --help text.
  std::string Usage() const;

 private:
  void AddHelp() const;  // --help, last, under the last heading
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace fcgrasp::cli
