#include "meshemd/util/memory.h"

#include <cstdlib>  // defines __GLIBC__ on glibc systems
#include <limits>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace meshemd {

bool retain_freed_memory() {
#if defined(__GLIBC__)
  // No mmap for large blocks (they come from the heap, whose pages stay mapped), and no
  // trimming of the heap's top back to the kernel.
  const bool a = mallopt(M_MMAP_MAX, 0) == 1;
  const bool b = mallopt(M_TRIM_THRESHOLD, std::numeric_limits<int>::max()) == 1;
  return a && b;
#else
  return false;
#endif
}

}  // namespace meshemd
