#pragma once
// Running the Python module's distributed driver (topomatch.distributed) for
// `topomatch index --dask` (docs/scale.md, "From the command line").

#include <string>
#include <vector>

namespace topomatch::cli {

/// Replaces this process with `PYTHON -m topomatch.distributed ARGS...`.
/// PYTHON is $TOPOMATCH_PYTHON, else the interpreter the module was built
/// for. The package is looked for, in this order, below this program's
/// prefix (../TOPOMATCH_PYTHON_INSTALL_DIR from the program's folder), in
/// the build tree the program was built in, and then on the interpreter's
/// own path (PYTHONPATH, site-packages); the folder found is put first on
/// PYTHONPATH. Throws InputError naming what is missing if the interpreter
/// is not there, or the package is nowhere and PYTHONPATH is not set.
[[noreturn]] void exec_python_driver(const std::vector<std::string>& args);

}  // namespace topomatch::cli
