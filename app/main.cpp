// meshemd: multiscale analysis and processing of triangle meshes by Empirical Mode
// Decomposition of the mean-curvature signal (Hu, Wang, Qin 2014).
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <exception>
#include <map>
#include <new>
#include <string>
#include <vector>

#include "cli_common.h"
#include "commands.h"
#include "environment.h"
#include "front_door.h"
#include "meshemd/errors.h"
#include "meshemd/execution_policy.h"
#include "meshemd/runtime/process_runtime.h"

namespace {
// Levenshtein distance, for suggesting the command a typo meant.
std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}
}  // namespace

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
  CLI::App app{"meshemd: Empirical Mode Decomposition of triangle meshes (Hu, Wang, Qin 2014)"};
  app.require_subcommand(1);
  app.fallthrough();  // --max-memory also after the command's name
  std::string max_memory = meshemd::cli::default_max_memory();
  app.add_option("--max-memory", max_memory,
                 "Largest memory one factorisation may take (e.g. 8G, 500M; default 80% of the physical memory): "
                 "larger problems are refused before they are allocated")
      ->capture_default_str();
  app.set_version_flag("--version", "meshemd 0.1.0");
  std::map<std::string, meshemd::cli::Runner> runners;
#ifdef MESHEMD_CLI_VISUAL
  runners["render"] = meshemd::cli::register_render(app);
  runners["view"] = meshemd::cli::register_view(app);
#else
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
  // render and view load OSMesa (with LLVM) and cpp-httplib (with OpenSSL): 0.1 s of dynamic
  // loading that every other command would pay. They live in meshemd-visual, beside this
  // executable, which takes over the process with the same arguments.
  // The command is the first argument that is not an option (--max-memory takes a value).
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--max-memory") {
      ++i;
      continue;
    }
    if (!a.empty() && a[0] == '-') continue;
    for (const auto& [name, help] : meshemd::cli::visual_commands())
      if (a == name) return meshemd::cli::run_visual(argv);  // its arguments are meshemd-visual's to parse
    break;
  }
  for (const auto& [name, help] : meshemd::cli::visual_commands()) {  // listed in --help
    app.add_subcommand(name, help);
    runners[name] = [argv] { return meshemd::cli::run_visual(argv); };
  }
#endif
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    // One line, like every other error (CLI11's own message adds a second "Run with --help"),
    // and exit status 1 like every other error.
    if (argc > 1 && argv[1][0] != '-' && !runners.count(argv[1])) {
      std::string nearest;
      std::size_t best = 3;  // suggest only within two edits
      for (const auto& [name, runner] : runners)
        if (const std::size_t d = edit_distance(argv[1], name); d < best) best = d, nearest = name;
      std::fprintf(stderr, "meshemd: error: unknown command '%s'%s (see meshemd --help)\n", argv[1],
                   nearest.empty() ? "" : (" (did you mean '" + nearest + "'?)").c_str());
      return 1;
    }
    // A misspelt option: the command's nearest one, as for a misspelt command.
    if (dynamic_cast<const CLI::ExtrasError*>(&e) && argc > 1) {
      const CLI::App* sub = nullptr;
      for (const CLI::App* s : app.get_subcommands({}))
        if (s->get_name() == argv[1]) sub = s;
      for (int i = 2; sub && i < argc; ++i) {
        const std::string a = argv[i];
        if (a.rfind("--", 0) != 0) continue;
        const std::string flag = a.substr(0, a.find('='));
        bool known = false;
        std::string nearest;
        std::size_t best = 3;
        for (const CLI::Option* opt : sub->get_options())
          for (const std::string& name : opt->get_lnames()) {
            if ("--" + name == flag) known = true;
            if (const std::size_t d = edit_distance(flag, "--" + name); d < best) best = d, nearest = "--" + name;
          }
        if (known) continue;
        std::fprintf(stderr, "meshemd: error: %s: no such option%s (see meshemd %s --help)\n", flag.c_str(),
                     nearest.empty() ? "" : (" (did you mean " + nearest + "?)").c_str(), argv[1]);
        return 1;
      }
    }
    std::fprintf(stderr, "meshemd: error: %s (see --help)\n", e.what());
    return 1;
  }
  try {
    setup.policy.max_factor_bytes = meshemd::cli::parse_memory_size("--max-memory", max_memory);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "meshemd: error: %s\n", e.what());
    return 1;
  }
  meshemd::cli::RunContext& run = meshemd::cli::run_context();
  setup.policy.diagnostics = &run.diagnostics;
  run.policy = setup.policy;  // for the threads a command starts (view's HTTP threads)
  const meshemd::ScopedExecutionPolicy policy(setup.policy);
  // The library's numerical fallbacks, on stderr once the command is done (in --json reports too).
  struct PrintWarnings {
    const meshemd::Diagnostics& d;
    ~PrintWarnings() {
      for (const std::string& w : d.warnings()) std::fprintf(stderr, "meshemd: warning: %s\n", w.c_str());
    }
  } print_warnings{run.diagnostics};
  // Where the input and the step are known, errors that arise inside a computation say which.
  auto where = [&run]() {
    std::string w = run.input.empty() ? std::string() : run.input + ": ";
    if (!run.step.empty()) w += "during '" + run.step + "': ";
    return w;
  };
  for (auto* sub : app.get_subcommands())
    if (sub->get_name() != "view") meshemd::cli::remove_outputs_on_signal();
  // What a command printed must have reached its reader: a full device or a closed pipe is an
  // error, not a silent success.
  auto flushed = [](int status) {
    errno = 0;
    if (std::fflush(stdout) != 0 || std::ferror(stdout)) {
      std::fprintf(stderr, "meshemd: error: cannot write to standard output (%s)\n",
                   errno ? std::strerror(errno) : "write error");
      return 1;
    }
    return status;
  };
  try {
    for (auto* sub : app.get_subcommands()) return flushed(runners.at(sub->get_name())());
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr,
                 "meshemd: error: %sout of memory (the mesh is too large for this machine; a smaller mesh, fewer "
                 "levels, or a lower --max-memory to fail earlier)\n",
                 where().c_str());
    return 1;
  } catch (const meshemd::InvalidArgument& e) {  // a parameter of the front door, as its flag
    std::fprintf(stderr, "meshemd: error: %s\n", meshemd::cli::cli_message(e).c_str());
    return 1;
  } catch (const std::exception& e) {
    // A solver's or a memory limit's error arises inside a computation: say where. The library's
    // complaints about a mesh ("the mesh lies ...") name no file: the input's name goes first.
    const bool inside =
        dynamic_cast<const meshemd::SolverError*>(&e) || dynamic_cast<const meshemd::ResourceError*>(&e);
    const std::string what = e.what();
    const bool unnamed = dynamic_cast<const meshemd::InvalidInput*>(&e) && !dynamic_cast<const meshemd::IOError*>(&e) &&
                         !run.input.empty() && what.find(run.input) == std::string::npos && what.rfind("--", 0) != 0;
    std::fprintf(stderr, "meshemd: error: %s%s\n",
                 inside    ? where().c_str()
                 : unnamed ? (run.input + ": ").c_str()
                           : "",
                 what.c_str());
    return 1;
  }
  return 1;
}
