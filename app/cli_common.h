#pragma once
// Shared pieces of the meshemd subcommands: common flags, JSON report, output-path checks.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <string>

#include "meshemd/io/mesh_io.h"
#include "meshemd/util/progress.h"

namespace meshemd::cli {

struct CommonOptions {
  bool json = false;   // machine-readable report on stdout
  bool quiet = false;  // no progress on stderr
  bool ascii = false;  // ASCII instead of binary PLY/STL output
};

void add_common_options(CLI::App* cmd, CommonOptions& common, bool writes_mesh);

// A report that every command fills in: command, input, sizes, parameters, timings.
nlohmann::json start_report(const std::string& command, const std::string& input, const MeshFile& file);
nlohmann::json read_report_json(const ReadReport& r);
void add_timings(nlohmann::json& report, const StageTimer& timer);
void emit(const nlohmann::json& report);  // pretty JSON on stdout

// Refuses to write over an input file, and checks the output extension.
void check_output(const std::string& output, const std::vector<std::string>& inputs, bool require_ply = false);

StageTimer make_timer(const CommonOptions& common);

}  // namespace meshemd::cli

#include "meshemd/decompose/emd.h"
#include "meshemd/reconstruct/reconstruct.h"

namespace meshemd::cli {

// EMD flags: --levels, --sd, --max-sift.
void add_emd_options(CLI::App* cmd, EmdOptions& emd);

// Reconstruction flags: --target, --mu, --nu, --boundary-rows.
struct ReconstructionFlags {
  std::string target = "delta";
  std::string boundary_rows = "normal-plane";
  ReconstructionOptions options;
  ReconstructionTarget parsed_target() const;
  ReconstructionOptions parsed_options() const;
  nlohmann::json json() const;
};
void add_reconstruction_options(CLI::App* cmd, ReconstructionFlags& flags);

nlohmann::json decomposition_json(const Decomposition& d);
EmdProgress emd_progress(const StageTimer& timer, const std::string& label = "");

// "dir/name.ext" -> "name"
std::string stem_of(const std::string& path);

}  // namespace meshemd::cli
