// cpu_isa() reports what the CPU has, capped by TOPOMATCH_MAX_CPU_ISA.

#include <gtest/gtest.h>

#include <cstdlib>

#include "common/cpu.h"

namespace topomatch {
namespace {

TEST(CpuIsa, TheEnvironmentCapsTheDetectedLevel) {
  ASSERT_EQ(unsetenv("TOPOMATCH_MAX_CPU_ISA"), 0);
  const CpuIsa detected = cpu_isa();
  setenv("TOPOMATCH_MAX_CPU_ISA", "baseline", 1);
  EXPECT_EQ(cpu_isa(), CpuIsa::baseline);
  setenv("TOPOMATCH_MAX_CPU_ISA", "avx2", 1);
  EXPECT_EQ(cpu_isa(), detected < CpuIsa::avx2 ? detected : CpuIsa::avx2);
  setenv("TOPOMATCH_MAX_CPU_ISA", "avx512", 1);
  EXPECT_EQ(cpu_isa(), detected);
  setenv("TOPOMATCH_MAX_CPU_ISA", "sse9", 1);  // unknown: caps nothing
  EXPECT_EQ(cpu_isa(), detected);
  ASSERT_EQ(unsetenv("TOPOMATCH_MAX_CPU_ISA"), 0);
  EXPECT_EQ(cpu_isa(), detected);
}

}  // namespace
}  // namespace topomatch
