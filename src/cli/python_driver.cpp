#include "cli/python_driver.h"

#include <fmt/format.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>

#include "common/error.h"

namespace topomatch::cli {

namespace {

namespace fs = std::filesystem;

// The folder holding topomatch/distributed.py, or empty.
std::string package_folder() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  std::vector<fs::path> candidates;
  const fs::path install_dir = TOPOMATCH_PYTHON_INSTALL_DIR;
  if (!ec && !install_dir.empty())
    candidates.push_back(install_dir.is_absolute() ? install_dir : exe.parent_path().parent_path() / install_dir);
  candidates.emplace_back(TOPOMATCH_PYTHON_BUILD_DIR);
  for (const fs::path& c : candidates)
    if (!c.empty() && fs::is_regular_file(c / "topomatch" / "distributed.py", ec)) return c.string();
  return {};
}

}  // namespace

void exec_python_driver(const std::vector<std::string>& args) {
  const char* chosen = std::getenv("TOPOMATCH_PYTHON");
  const std::string python = chosen && *chosen ? chosen : TOPOMATCH_PYTHON_EXECUTABLE;
  if (python.empty() || access(python.c_str(), X_OK) != 0)
    throw InputError(fmt::format("--dask needs a Python 3 interpreter with Dask ({}: not found; set TOPOMATCH_PYTHON)",
                                 python.empty() ? "none configured" : python));
  const std::string folder = package_folder();
  const char* old = std::getenv("PYTHONPATH");
  if (!folder.empty()) {
    const std::string path = old && *old ? folder + ":" + old : folder;
    setenv("PYTHONPATH", path.c_str(), 1);
  } else if (!(old && *old)) {
    throw InputError(
        "--dask needs the Python package topomatch (not found below this program's prefix nor in its build tree): "
        "build it (TOPOMATCH_BUILD_PYTHON), install it (cmake --install BUILD --component python) or set PYTHONPATH");
  }
  std::vector<std::string> argv_strings{python, "-m", "topomatch.distributed"};
  argv_strings.insert(argv_strings.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& s : argv_strings) argv.push_back(s.data());
  argv.push_back(nullptr);
  std::fflush(stdout);
  std::fflush(stderr);
  execv(python.c_str(), argv.data());
  throw InputError(fmt::format("--dask: cannot run {}: {}", python, std::strerror(errno)));
}

}  // namespace topomatch::cli
