// meshemd view IN [--port 8080]: a local web page for filter design (docs/view.md). The
// decomposition and the reconstruction's factorisation stay in memory (view/session.h); the
// page asks for new positions as the gains change (view/server.h).
#include <signal.h>

#include <atomic>
#include <cctype>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>

#include "cli_common.h"
#include "commands.h"
#include "front_door.h"
#include "meshemd/errors.h"
#include "meshemd/operations/filter.h"
#include "view/server.h"
#include "view/session.h"

namespace meshemd::cli {

namespace {

// SIGINT and SIGTERM while this lives: a handler (the executable's, not the library's) notes
// the signal, whichever thread it reaches (the BLAS's threads, started when the program loads,
// may take it), and a thread of this object's calls the stop action, repeatedly until this
// goes, so that a server that starts listening just after the signal is stopped too. That
// thread also puts the handler back when another one has replaced it: METIS's gk_sigtrap()
// installs its own for SIGTERM during each METIS_NodeND (the library restores the handlers
// found before its parallel orderings, src/linalg/ordering.cpp), and a signal that arrives
// meanwhile would go to METIS. The previous handlers come back afterwards.
std::atomic<int> received_signal{0};
void note_signal(int s) { received_signal = s; }

class StopOnSignal {
 public:
  StopOnSignal() {
    static_assert(std::atomic<int>::is_always_lock_free);
    received_signal = 0;
    action_of_ours_.sa_handler = note_signal;
    sigemptyset(&action_of_ours_.sa_mask);
    sigaction(SIGINT, &action_of_ours_, &previous_int_);
    sigaction(SIGTERM, &action_of_ours_, &previous_term_);
    thread_ = std::thread([this] { wait(); });
  }
  ~StopOnSignal() {
    done_ = true;
    thread_.join();
    sigaction(SIGINT, &previous_int_, nullptr);
    sigaction(SIGTERM, &previous_term_, nullptr);
  }
  StopOnSignal(const StopOnSignal&) = delete;
  StopOnSignal& operator=(const StopOnSignal&) = delete;
  void on_stop(std::function<void()> action) {
    const std::lock_guard lock(mutex_);
    action_ = std::move(action);
  }
  bool signalled() const { return received_signal != 0; }

 private:
  void wait() {
    while (!done_) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      for (const int s : {SIGINT, SIGTERM}) {
        struct sigaction current {};
        sigaction(s, nullptr, &current);
        if (current.sa_handler != note_signal) sigaction(s, &action_of_ours_, nullptr);
      }
      const std::lock_guard lock(mutex_);
      if (received_signal != 0 && action_) action_();
    }
  }
  struct sigaction action_of_ours_ {
  }, previous_int_{}, previous_term_{};
  std::atomic<bool> done_{false};
  std::mutex mutex_;
  std::function<void()> action_;
  std::thread thread_;
};

// The viewer's folder: --assets, else the installed one beside the executable
// (PREFIX/share/meshemd/viewer), else the source tree's.
std::string assets_folder(const std::string& given) {
  if (!given.empty()) return given;
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const std::filesystem::path installed = exe.parent_path().parent_path() / "share/meshemd/viewer";
    if (view::missing_assets(installed.string()).empty()) return installed.string();
  }
  return MESHEMD_VIEWER_SOURCE_DIR;
}

// The input's stem with only [A-Za-z0-9._-], for the download's file name.
std::string download_name(const std::string& input) {
  std::string name = stem_of(input);
  for (char& c : name)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '.' && c != '_' && c != '-') c = '_';
  return name.empty() ? "mesh" : name;
}

}  // namespace

Runner register_view(CLI::App& app) {
  struct Opts {
    std::string input, host = "127.0.0.1", assets;
    int port = 8080;
    bool allow_remote = false;
    std::shared_ptr<ParameterFlags> decomposition, filter;
    CommonOptions common;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* cmd = app.add_subcommand("view", kViewHelp);
  cmd->add_option("input", o->input, "Input mesh")->required();
  cmd->add_option("--port", o->port, "Port to listen on (0: a free port, printed)")->capture_default_str();
  cmd->add_option("--host", o->host, "Address to listen on (loopback only unless --allow-remote)")
      ->capture_default_str();
  cmd->add_flag("--allow-remote", o->allow_remote,
                "Allow a --host that other machines can reach (the page has no authentication)");
  cmd->add_option("--assets", o->assets, "The viewer's folder (index.html, src/, node_modules/three)");
  o->decomposition = add_parameters(cmd, decomposition_parameters());
  // A painted region's blend, unless the page gives one.
  static const std::vector<Parameter> region_defaults{find_parameter(filter_parameters(), "blend_width")};
  o->filter = add_parameters(cmd, region_defaults);
  add_common_options(cmd, o->common, false);
  return [o]() {
    // The options, before the mesh is read; then the input; then the page's files.
    if (o->port < 0 || o->port > 65535) throw InvalidInput("--port must be from 0 to 65535");
    if (!o->allow_remote && !view::is_loopback_host(o->host))
      throw InvalidInput("--host " + o->host +
                         " is not a loopback address: the viewer would be reachable from other machines (add "
                         "--allow-remote to allow that)");
    view::ServerOptions so;
    so.host = o->host;
    so.port = o->port;
    so.allow_remote = o->allow_remote;
    so.assets = assets_folder(o->assets);
    so.name = download_name(o->input);
    view::SessionOptions opts;
    opts.decomposition = arguments_of(*o->decomposition);
    opts.filter_defaults = arguments_of(*o->filter);
    check_arguments(decomposition_parameters(), opts.decomposition);
    check_arguments(filter_parameters(), opts.filter_defaults);
    opts.execution = run_context().policy;  // the HTTP threads run under the tool's policy too

    StageTimer timer = make_timer(o->common);
    timer.start("read");
    MeshFile file = read_input(o->input);
    if (const std::string missing = view::missing_assets(so.assets); !missing.empty())
      throw InvalidInput((o->assets.empty() ? "the viewer's assets: " : "--assets " + o->assets + ": ") + missing +
                         " is missing (scripts/setup.sh runs npm ci in viewer/ for three.js)");
    timer.start("decompose");
    view::Session session(std::move(file.mesh), opts);
    timer.stop();
    StopOnSignal signals;  // from here on SIGINT and SIGTERM stop the server (before: the default)
    view::Server server(session, so);
    const int port = server.bind();
    signals.on_stop([&server] { server.stop(); });
    std::fprintf(stderr, "meshemd view: %s\n", server.url().c_str());
    if (o->common.json) {
      const nlohmann::json line = {{"command", "view"},
                                   {"url", server.url()},
                                   {"host", o->host},
                                   {"port", port},
                                   {"input", o->input},
                                   {"vertices", session.input().num_vertices()},
                                   {"faces", session.input().num_faces()},
                                   {"levels", session.levels()}};
      std::printf("%s\n", line.dump().c_str());
      std::fflush(stdout);
    }
    if (!server.run() && !signals.signalled()) throw IOError("the server on " + server.url() + " stopped");
    signals.on_stop({});
    std::fprintf(stderr, "meshemd view: stopped\n");
    return 0;
  };
}

}  // namespace meshemd::cli
