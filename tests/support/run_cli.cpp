#include "support/run_cli.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

namespace morphfq::test {

namespace fs = std::filesystem;

namespace {
std::string read_all(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}
}  // namespace

std::string make_temp_dir(const std::string& stem) {
  std::random_device device;
  const fs::path dir = fs::temp_directory_path() /
                       (stem + "-" + std::to_string(::getpid()) + "-" + std::to_string(device()));
  fs::create_directories(dir);
  return dir.string();
}

CliRun run_cli(const std::string& arguments) {
  const fs::path dir = make_temp_dir("morphfq-cli");
  const fs::path out = dir / "stdout", err = dir / "stderr";
  const std::string command = std::string("'") + MORPHFQ_CLI + "' " + arguments + " > '" +
                              out.string() + "' 2> '" + err.string() + "' < /dev/null";
  const int status = std::system(command.c_str());
  CliRun run;
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  run.out = read_all(out);
  run.err = read_all(err);
  std::error_code error;
  fs::remove_all(dir, error);
  return run;
}

std::string cli_path() { return MORPHFQ_CLI; }

}  // namespace morphfq::test
