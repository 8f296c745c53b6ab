#include "cli/option_table.h"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <sstream>
#include <utility>

namespace fcgrasp::cli {
namespace {

// --help's layout: the option column, and the width the descriptions are wrapped to.
constexpr std::size_t kOptionColumn = 23;
constexpr std::size_t kLineWidth = 96;

// `text` broken at spaces into lines of at most `width` characters (a longer word stands alone).
std::string Wrap(const std::string& text, std::size_t width) {
  std::istringstream words(text);
  std::string word, out, line;
  while (words >> word) {
    if (!line.empty() && line.size() + 1 + word.size() > width) {
      out += line + "\n";
      line.clear();
    }
    line += (line.empty() ? "" : " ") + word;
  }
  return out + line;
}

// CLI11's help, laid out as fcgrasp's verbs have always been: the usage line, what the verb
// does, the options under their headings in declaration order (the arguments that are no
// option among them), the exit statuses.
class VerbFormatter : public CLI::Formatter {
 public:
  VerbFormatter(std::string usage, std::string about, std::string footer)
      : usage_(std::move(usage)), about_(std::move(about)), footer_(std::move(footer)) {
    column_width(kOptionColumn);
  }
  std::string make_help(const CLI::App* app, std::string, CLI::AppFormatMode) const override {
    std::string out = usage_ + "\n" + about_ + "\n";
    std::vector<std::string> groups;
    for (const CLI::Option* opt : app->get_options()) {
      if (std::find(groups.begin(), groups.end(), opt->get_group()) == groups.end()) {
        groups.push_back(opt->get_group());
      }
    }
    for (const std::string& group : groups) {
      out += group + ":\n";
      for (const CLI::Option* opt : app->get_options()) {
        if (opt->get_group() == group) out += make_option(opt, opt->get_positional());
      }
    }
    return out + footer_;
  }
  std::string make_option_opts(const CLI::Option* opt) const override {
    return opt->get_positional() || opt->get_option_text().empty() ? ""
                                                                  : " " + opt->get_option_text();
  }
  std::string make_option_desc(const CLI::Option* opt) const override {
    return Wrap(opt->get_description(), kLineWidth - kOptionColumn);
  }

 private:
  std::string usage_, about_, footer_;
};

// Every occurrence's text to `take`, in order.
CLI::callback_t EachResult(std::function<void(const std::string&)> take) {
  return [take = std::move(take)](const CLI::results_t& results) {
    for (const std::string& r : results) take(r);
    return true;
  };
}

}  // namespace

struct OptionTable::Impl {
  CLI::App app;
  std::string group = "options";
};

OptionTable::OptionTable(std::string usage, std::string about, std::string footer)
    : impl_(std::make_unique<Impl>()) {
  CLI::App& app = impl_->app;
  app.formatter(std::make_shared<VerbFormatter>(std::move(usage), std::move(about),
                                                std::move(footer)));
  app.set_help_flag();  // declared last, under the last heading (Parse, Usage)
  app.allow_extras();   // reported as "unknown option" by Parse, in fcgrasp's words
}

OptionTable::~OptionTable() = default;
OptionTable::OptionTable(OptionTable&&) noexcept = default;
OptionTable& OptionTable::operator=(OptionTable&&) noexcept = default;

void OptionTable::Group(const std::string& title) { impl_->group = title; }

void OptionTable::Value(const std::string& flag, const std::string& placeholder,
                        const std::string& help, std::function<void(const std::string&)> take) {
  impl_->app.add_option(flag, EachResult(std::move(take)), help)
      ->group(impl_->group)
      ->option_text(placeholder)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
}

void OptionTable::Flag(const std::string& flag, const std::string& help,
                       std::function<void()> take) {
  impl_->app.add_flag_callback(flag, std::move(take), help)->group(impl_->group);
}

void OptionTable::Positional(const std::string& name, const std::string& help,
                             std::function<void(const std::string&)> take) {
  impl_->app.add_option(name, EachResult(std::move(take)), help)
      ->group(impl_->group)
      ->expected(CLI::detail::expected_max_vector_size)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
}

void OptionTable::AddHelp() const {
  if (!impl_->app.get_help_ptr()) {
    impl_->app.set_help_flag("-h,--help", "this text")->group(impl_->group);
  }
}

bool OptionTable::Parse(const std::vector<std::string>& args) {
  CLI::App& app = impl_->app;
  AddHelp();
  std::vector<std::string> reversed(args.rbegin(), args.rend());  // CLI11 reads from the back
  try {
    app.parse(reversed);
  } catch (const CLI::CallForHelp&) {
    return false;
  } catch (const CLI::ArgumentMismatch& e) {
    // CLI11 names the option first ("--seed: 1 required S missing").
    const std::string what = e.what();
    throw UsageError(what.substr(0, what.find(':')) + " needs a value");
  } catch (const CLI::ParseError& e) {
    throw UsageError(e.what());
  }
  const std::vector<std::string> unknown = app.remaining();
  if (!unknown.empty()) throw UsageError("unknown option '" + unknown.front() + "'");
  return true;
}

std::string OptionTable::Usage() const {
  AddHelp();
  return impl_->app.help();
}

}  // namespace fcgrasp::cli
