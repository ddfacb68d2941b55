#include "meshemd/runtime/memory.h"

#include <cstdint>
#include <cstdlib>  // defines __GLIBC__ on glibc systems
#include <fstream>
#include <string>

#if defined(__GLIBC__)
#include <malloc.h>
#endif
#if defined(__linux__)
#include <sys/mman.h>
#include <unistd.h>
#endif

namespace meshemd::runtime {

bool retain_freed_memory() {
#if defined(__GLIBC__)
  // No mmap for large blocks (they come from the heap, whose pages stay mapped), no trimming
  // of the heap's top back to the kernel (-1: never), and one heap for every thread: glibc's
  // per-thread arenas grow in heaps of at most 64 MB, so a larger block allocated by a worker
  // thread (an envelope's factor) was mapped afresh and unmapped when freed whatever the
  // settings, and each of them faulted in again.
  const bool a = mallopt(M_MMAP_MAX, 0) == 1;
  const bool b = mallopt(M_TRIM_THRESHOLD, -1) == 1;
  const bool c = mallopt(M_ARENA_MAX, 1) == 1;
  return a && b && c;
#else
  return false;
#endif
}

namespace {
#if defined(__linux__)
std::string first_line(const char* path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  return line;
}
#endif
}  // namespace

std::size_t heap_on_huge_pages() {
#if defined(__GLIBC__) && defined(__linux__) && defined(MADV_HUGEPAGE)
  if (!retain_freed_memory()) return 0;
  // Only where huge pages are given on request: with "[always]" the heap has them anyway,
  // with "[never]" not at all; under strict overcommit the reservation would be charged.
  if (first_line("/sys/kernel/mm/transparent_hugepage/enabled").find("[madvise]") == std::string::npos) return 0;
  if (first_line("/proc/sys/vm/overcommit_memory") == "2") return 0;
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGESIZE);
  if (pages <= 0 || page <= 0) return 0;
  const std::size_t bytes = static_cast<std::size_t>(pages) * static_cast<std::size_t>(page) / 2;
  // The block comes from the heap's top (retain_freed_memory: no mmap) and returns to it when
  // freed (no trimming); none of its pages is touched, so it costs address space only.
  void* p = std::malloc(bytes);
  if (!p) return 0;
  constexpr std::uintptr_t huge = std::uintptr_t{2} << 20;
  const auto begin = (reinterpret_cast<std::uintptr_t>(p) + huge - 1) & ~(huge - 1);
  const auto end = (reinterpret_cast<std::uintptr_t>(p) + bytes) & ~(huge - 1);
  const bool ok = end > begin && madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE) == 0;
  std::free(p);
  return ok ? end - begin : 0;
#else
  retain_freed_memory();
  return 0;
#endif
}

}  // namespace meshemd::runtime
