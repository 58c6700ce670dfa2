#include "common/command_line.hpp"

#include <cmath>
#include <cstdio>
#include <exception>
#include <string>

namespace ius::cli {

namespace {

CLI::Validator numberCheck(bool allow_zero) {
  return CLI::Validator(
      [allow_zero](std::string& text) -> std::string {
        double value = 0.0;
        std::size_t used = 0;
        try {
          value = std::stod(text, &used);
        } catch (const std::exception&) {
          used = 0;
        }
        if (used == 0 || used != text.size() || !std::isfinite(value)) {
          return "'" + text + "' is not a number";
        }
        if (allow_zero ? value < 0.0 : value <= 0.0) {
          return "'" + text + "' is not " + (allow_zero ? ">= 0" : "> 0");
        }
        return "";
      },
      allow_zero ? "NUMBER >= 0" : "NUMBER > 0");
}

}  // namespace

const CLI::Validator& nonNegativeNumber() {
  static const CLI::Validator check = numberCheck(true);
  return check;
}

const CLI::Validator& positiveNumber() {
  static const CLI::Validator check = numberCheck(false);
  return check;
}

std::optional<int> parse(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
    return std::nullopt;
  } catch (const CLI::CallForHelp&) {
    std::fputs(app.help().c_str(), stdout);
    return 0;
  } catch (const CLI::CallForAllHelp&) {
    std::fputs(app.help("", CLI::AppFormatMode::All).c_str(), stdout);
    return 0;
  } catch (const CLI::ParseError& error) {
    std::fprintf(stderr, "%s: %s\nRun with --help for the usage.\n", app.get_name().c_str(),
                 error.what());
    return kUsageExitCode;
  }
}

}  // namespace ius::cli
