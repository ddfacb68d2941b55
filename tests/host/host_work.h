#pragma once
// The work a host process hands the library in tests/host: a real mesh (CGAL's fandisk, Loop
// subdivided once: 25,894 vertices, above the size at which the nested dissection splits its
// graph), its signal, an EMD and an FPMD decomposition of it, and a reconstruction, all with
// the library's default ExecutionPolicy. Compiled into the host program and into the module
// it loads with dlopen.
#include <string>

namespace meshemd_host {

struct WorkResult {
  int vertices = 0;
  double emd_sum_error = 0;   // max |sum of IMFs + residue - signal| / max |signal|
  double fpmd_sum_error = 0;  // the same for FPMD
  double emd_checksum = 0;    // sum of i * imf_k(i) over IMFs and vertices (bitwise comparisons)
  double fpmd_checksum = 0;
  double reconstruction_checksum = 0;
};

WorkResult run_work(const std::string& mesh_path);

}  // namespace meshemd_host
