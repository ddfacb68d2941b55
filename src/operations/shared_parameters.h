#pragma once
// Parameter groups that several operations declare alike (operations/*.h): the EMD's sifting and
// the reconstruction's weights, so that `levels`, `mu` or `laplacian_target` mean one thing with
// one default and one range in decompose, filter, transfer and reconstruct.
#include <string>
#include <utility>
#include <vector>

#include "meshemd/decompose/emd.h"
#include "meshemd/operations/parameters.h"
#include "meshemd/reconstruct/reconstruct.h"

namespace meshemd::detail {

/// levels, sd, max_sift (EmdOptions' defaults and limits); `levels_help` says what the levels are.
std::vector<Parameter> emd_parameters(const std::string& levels_help);
/// Sets the EmdOptions field that `p` names; false if `p` is none of emd_parameters().
bool apply_emd_argument(const Parameter& p, const Value& v, EmdOptions& emd);

/// laplacian_target, mu, nu, boundary_rows (ReconstructionOptions' defaults and limits).
std::vector<Parameter> reconstruction_parameters();
/// Sets what `p` names; false if `p` is none of reconstruction_parameters().
bool apply_reconstruction_argument(const Parameter& p, const Value& v, ReconstructionOptions& options,
                                   ReconstructionTarget& target);
/// The values of reconstruction_parameters() as they ran, by name.
std::vector<std::pair<std::string, std::string>> reconstruction_settings(const ReconstructionOptions& options,
                                                                         ReconstructionTarget target);

}  // namespace meshemd::detail
