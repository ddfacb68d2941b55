#pragma once
/// \file memory.h
/// Process-wide allocator policy for long runs on large meshes.

namespace meshemd {

/// Keeps freed heap memory inside the process (glibc: large blocks come from the heap instead
/// of fresh mmap regions, and the heap is not trimmed). Every envelope and reconstruction
/// factorisation allocates and frees blocks of tens to hundreds of MB (CHOLMOD's factor,
/// transposed copies and update workspace, Eigen's sparse products); served from mmap, each
/// is faulted in and zeroed page by page by the kernel again. Measured (BENCHMARKS.md,
/// meshemd_table1, median of 3, same session): FPMD + reconstruction of armadillo Loop x1
/// (104k) 5.30-5.40 s -> 4.14-4.17 s, EMD of bunny00 Loop x1 (151k) 10.1-11.0 s -> 8.2-9.5 s,
/// for 18-25 % more peak RSS. The CLI and the benchmarks call it first; a library user may.
/// Returns false where the C library offers no such control (nothing changes then).
bool retain_freed_memory();

}  // namespace meshemd
