// meshemd: multiscale analysis and processing of triangle meshes by Empirical Mode
// Decomposition of the mean-curvature signal (Hu, Wang, Qin 2014).
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <map>

#include "commands.h"
#include "environment.h"
#include "meshemd/execution_policy.h"
#include "meshemd/runtime/process_runtime.h"

int main(int argc, char** argv) {
  // The tool owns its process: the runtime's process-wide speed-ups (process_runtime.h) and a
  // policy that lets the library set the BLAS's and OpenMP's threads, for the whole run.
  meshemd::cli::ProcessSetup setup;
  try {
    setup = meshemd::cli::setup_from_environment();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "meshemd: error: %s\n", e.what());
    return 1;
  }
  meshemd::runtime::install(setup.runtime);
  const meshemd::ScopedExecutionPolicy policy(setup.policy);
  CLI::App app{"meshemd: Empirical Mode Decomposition of triangle meshes (Hu, Wang, Qin 2014)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "meshemd 0.1.0");
  std::map<std::string, meshemd::cli::Runner> runners;
  runners["info"] = meshemd::cli::register_info(app);
  runners["signal"] = meshemd::cli::register_signal(app);
  runners["reconstruct"] = meshemd::cli::register_reconstruct(app);
  runners["decompose"] = meshemd::cli::register_decompose(app);
  runners["filter"] = meshemd::cli::register_filter(app);
  runners["transfer"] = meshemd::cli::register_transfer(app);
  runners["features"] = meshemd::cli::register_features(app);
  runners["denoise"] = meshemd::cli::register_denoise(app);
  runners["noise"] = meshemd::cli::register_noise(app);
  runners["compare"] = meshemd::cli::register_compare(app);
  runners["generate"] = meshemd::cli::register_generate(app);
  runners["subdivide"] = meshemd::cli::register_subdivide(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    // One line, like every other error (CLI11's own message adds a second "Run with --help").
    std::fprintf(stderr, "meshemd: error: %s (see --help)\n", e.what());
    return e.get_exit_code();
  }
  try {
    for (auto* sub : app.get_subcommands()) return runners.at(sub->get_name())();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "meshemd: error: %s\n", e.what());
    return 1;
  }
  return 1;
}
