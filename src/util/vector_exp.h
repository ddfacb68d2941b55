#pragma once
/// \file vector_exp.h
/// exp of many doubles at once. The feature detector's normal filter evaluates ~10^8 range
/// weights at 400k vertices, over half of its time in the C library's scalar exp; glibc's
/// vector math library (libmvec, shipped with the C library) does two per call (four where the
/// processor has AVX2, chosen at run time), within a few ulp of std::exp (docs/performance.md). Without libmvec
/// (another C library or processor): std::exp.
#include <cstddef>

namespace meshemd {

/// x[k] = exp(x[k]) for k < n.
void exp_in_place(double* x, std::size_t n);

/// True if exp_in_place uses libmvec (else std::exp).
bool vector_exp_available();

}  // namespace meshemd
