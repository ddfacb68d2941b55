#pragma once
// Run-time lookups of functions in the process's other libraries (dlsym), for the optional
// pieces of OpenBLAS and libgomp the solver adjusts, and for the definitions that the
// library's own GOMP_parallel, rand and srand stand in front of. Callers keep the result in
// a function-local static: looked up once.
#include <dlfcn.h>

namespace meshemd::detail {

// The process's definition of `name` (the dynamic linker's global search); null if none.
template <class Fn>
Fn process_symbol(const char* name) {
  return reinterpret_cast<Fn>(dlsym(RTLD_DEFAULT, name));
}

// The next definition of `name` after the library's own (RTLD_NEXT: the one the library's
// definition hides, e.g. libgomp's GOMP_parallel, the C library's rand); null if none.
template <class Fn>
Fn next_symbol(const char* name) {
  return reinterpret_cast<Fn>(dlsym(RTLD_NEXT, name));
}

}  // namespace meshemd::detail
