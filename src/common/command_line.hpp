#pragma once
// One command-line convention for every ius binary, on CLI11 (Debian's libcli11-dev):
//   --help prints the usage and exits 0; a bad or missing argument, an unknown option or a
//   value that does not parse (`--duration abc`) prints the reason and exits 2.
// Usage in a main:
//   CLI::App app{"ius-sim: the CAN bus simulator"};
//   app.add_option("--duration", o.duration_s, "...")->check(CLI::NonNegativeNumber);
//   if (const auto exit = ius::cli::parse(app, argc, argv)) return *exit;
#include <optional>

#include <CLI/CLI.hpp>

namespace ius::cli {

inline constexpr int kUsageExitCode = 2;

// Number checks whose message names the value ("--duration: 'abc' is not a number"), unlike
// CLI11's, which print the whole double range.
const CLI::Validator& nonNegativeNumber();
const CLI::Validator& positiveNumber();

// Parses argv into `app`. nullopt: go on; otherwise the process's exit code (0 after --help,
// kUsageExitCode after an error), with the text already printed.
std::optional<int> parse(CLI::App& app, int argc, char** argv);

}  // namespace ius::cli
