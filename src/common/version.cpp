#include "common/version.h"

namespace topomatch {

const char* version_string() { return "0.1.0"; }

}  // namespace topomatch
