// The process runtime's allocator settings (runtime/memory.h), checked against the kernel's own account of the
// process's mappings (/proc/self/smaps). Each test runs in a process of its own (gtest_discover_tests), so the
// process-wide policy does not reach the other tests.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>

#include "meshemd/runtime/memory.h"

namespace {
// The VmFlags line of the mapping that contains address a, or "" if none does.
std::string vm_flags_at(std::uintptr_t a) {
  std::ifstream in("/proc/self/smaps");
  std::string line;
  bool inside = false;
  while (std::getline(in, line)) {
    std::uintptr_t lo = 0, hi = 0;
    char dash = 0;
    std::istringstream head(line);
    if (head >> std::hex >> lo >> dash >> hi && dash == '-' && line.find(':') > line.find(' ')) {
      inside = a >= lo && a < hi;
      continue;
    }
    if (inside && line.rfind("VmFlags:", 0) == 0) return line;
  }
  return "";
}
}  // namespace

TEST(Memory, LargeBlocksComeFromTheHeapMarkedForHugePagesAndStayMapped) {
  const std::size_t marked = meshemd::runtime::heap_on_huge_pages();
  if (marked == 0)
    GTEST_SKIP() << "no huge pages on request here (transparent_hugepage not 'madvise', strict "
                    "overcommit, or a C library other than glibc)";
  EXPECT_EQ(marked % (std::size_t{2} << 20), 0u);
  const std::size_t bytes = std::size_t{256} << 20;  // an envelope factor's size at 416k vertices
  auto* a = static_cast<char*>(std::malloc(bytes));
  ASSERT_NE(a, nullptr);
  std::memset(a, 1, bytes);
  const std::string flags = vm_flags_at(reinterpret_cast<std::uintptr_t>(a + bytes / 2));
  ASSERT_NE(flags, "") << "no mapping holds the block";
  EXPECT_NE(flags.find(" hg"), std::string::npos) << flags;  // MADV_HUGEPAGE
  const auto middle = reinterpret_cast<std::uintptr_t>(a + bytes / 2);
  std::free(a);
  // Freed, the block stays mapped in the heap (glibc's default maps such a block on its own
  // and unmaps it when freed), and the next one comes from the marked heap too.
  EXPECT_NE(vm_flags_at(middle), "") << "the freed block was unmapped";
  auto* b = static_cast<char*>(std::malloc(bytes));
  ASSERT_NE(b, nullptr);
  EXPECT_NE(vm_flags_at(reinterpret_cast<std::uintptr_t>(b + bytes / 2)).find(" hg"), std::string::npos);
  std::free(b);
}
