#pragma once
/// \file memory.h
/// Process-wide allocator settings for long runs on large meshes (part of meshemd::runtime;
/// install() calls them as its options say).
#include <cstddef>

namespace meshemd::runtime {

/// Keeps freed heap memory inside the process (glibc: large blocks come from the heap instead
/// of fresh mmap regions, and the heap is not trimmed), one heap for all threads. Every
/// envelope and reconstruction factorisation allocates and frees blocks of tens to hundreds of
/// MB (CHOLMOD's factor, transposed copies and update workspace, Eigen's sparse products);
/// served from mmap, each is faulted in and zeroed page by page by the kernel again (the gain
/// and the peak memory it costs: docs/performance.md, "What bounds each stage"). Returns false where the C library
/// offers no such control (nothing changes then).
bool retain_freed_memory();

/// retain_freed_memory(), and the heap's next half of the physical memory marked for
/// transparent huge pages (a block of that size allocated, madvise(MADV_HUGEPAGE), freed back
/// to the heap's top untouched: address space, not memory), so that what the factorisations
/// allocate from it is faulted in 2 MB at a time instead of 4 kB. Where page faults are dear
/// this is most of the difference (a fault costs several microseconds on the project's virtual
/// machines, and FPMD of armadillo-416k makes 0.75M of them). Only where the kernel gives huge
/// pages on request (transparent_hugepage "madvise") and does not charge reserved memory
/// (overcommit_memory != 2). Returns the bytes marked (0 if none; retain_freed_memory()
/// applies in every case). Call it before starting threads.
std::size_t heap_on_huge_pages();

}  // namespace meshemd::runtime
