// A module that a host loads with dlopen (as a Python interpreter loads an extension): it links
// the library alone, and runs the same work as the host program (host_work.h).
#include "host_work.h"

extern "C" __attribute__((visibility("default"))) int meshemd_host_module_run(const char* mesh_path,
                                                                              meshemd_host::WorkResult* out) {
  try {
    *out = meshemd_host::run_work(mesh_path);
    return 0;
  } catch (...) {
    return 1;
  }
}
