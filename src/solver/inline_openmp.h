#pragma once
// Inline OpenMP regions for CHOLMOD (inline_openmp.cpp): inside a ScopedNoOpenMP, the parallel
// regions the calling thread opens run their body directly on it, without libgomp's team
// start and barrier.
namespace meshemd::detail {

// Whether the calling thread runs its OpenMP regions inline (set by ScopedNoOpenMP).
bool inline_openmp_regions();
void set_inline_openmp_regions(bool on);

// Number of regions the calling thread has run inline (for the tests), and its increment.
long inline_openmp_region_count();
void count_inline_openmp_region();

}  // namespace meshemd::detail
