#include <cstdio>

#include "common/version.h"

int main() {
  std::printf("topomatch %s\n", topomatch::version_string());
  return 0;
}
