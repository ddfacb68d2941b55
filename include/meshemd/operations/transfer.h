#pragma once
/// \file operations/transfer.h
/// Detail transfer as one call (the front door: `meshemd transfer`, Python `transfer`): the
/// source's first `levels` IMFs added to the target's signal and the target rebuilt (Eq. 20-21,
/// transfer/transfer.h), with every parameter declared once (transfer_parameters()) and checked
/// here. docs/transfer.md describes the correspondence and the misfit check.
#include <string>
#include <utility>
#include <vector>

#include "meshemd/mesh.h"
#include "meshemd/operations/parameters.h"
#include "meshemd/transfer/transfer.h"

namespace meshemd {

/// The transfer's parameters: the source's decomposition (levels = k of Eq. 20, sd, max_sift),
/// the correspondence (mapping, max_misfit, max_opposed, detail_scaling) and the target's
/// reconstruction (laplacian_target, mu, nu, boundary_rows).
const std::vector<Parameter>& transfer_parameters();

struct TransferOutcome {
  TransferResult result;
  TransferOptions options;  ///< what ran
  /// The value of every parameter as it ran, by the names of transfer_parameters().
  std::vector<std::pair<std::string, std::string>> settings;
};

/// The closest-point correspondence found the target not aligned with the source: the argument
/// named is the threshold exceeded (max_misfit or max_opposed).
class TargetNotAligned : public InvalidArgument {
 public:
  TargetNotAligned(const std::string& parameter, const std::string& problem, MisfitReport report)
      : InvalidArgument(parameter, problem), report_(std::move(report)) {}
  const MisfitReport& report() const { return report_; }

 private:
  MisfitReport report_;
};

/// Transfers the detail of `source` onto `target` as `arguments` say (the rest default).
/// \throw InvalidArgument naming the parameter for a bad argument; TargetNotAligned when the
/// closest-point correspondence finds the target not aligned with the source; InvalidInput for
/// a bad mesh.
TransferOutcome transfer(const Mesh& source, const Mesh& target, const Arguments& arguments,
                         const TransferProgress& progress = {});

}  // namespace meshemd
