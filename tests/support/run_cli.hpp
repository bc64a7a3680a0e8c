#pragma once
// Runs the morphfq executable built beside the tests and captures what it prints.
#include <string>

namespace morphfq::test {

struct CliRun {
  int exit_code = -1;
  std::string out;  ///< stdout
  std::string err;  ///< stderr
};

/// Runs `morphfq <arguments>` through /bin/sh (arguments are passed verbatim).
CliRun run_cli(const std::string& arguments);

/// The path of the morphfq executable under test.
std::string cli_path();

/// A fresh empty directory under the system temporary directory.
std::string make_temp_dir(const std::string& stem);

}  // namespace morphfq::test
