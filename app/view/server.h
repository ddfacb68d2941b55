#pragma once
// The HTTP side of `meshemd view` (cpp-httplib): the page and its assets, and the endpoints
// that read and change a Session (docs/view.md). Bound to the loopback interface unless
// allow_remote; requests are served by a pool of threads, the session's calls one at a time.
#include <cstddef>
#include <memory>
#include <mutex>
#include <string>

#include "view/session.h"

namespace httplib {
class Server;
}

namespace meshemd::view {

struct ServerOptions {
  std::string host = "127.0.0.1";
  int port = 8080;                         // 0: a free port chosen by the system
  bool allow_remote = false;               // a host that is not a loopback address is refused without it
  std::string assets;                      // the viewer's folder: index.html, src/, node_modules/three
  std::string name = "mesh";               // stem of the downloaded file's name
  std::size_t max_body_bytes = 16u << 20;  // larger request bodies get 413
};

// 127.0.0.0/8, ::1, an IPv4-mapped 127.x address, or "localhost".
bool is_loopback_host(const std::string& host);

// "" if `dir` holds the page and three.js (node_modules/three), else what is missing.
std::string missing_assets(const std::string& dir);

class Server {
 public:
  // \throw InvalidInput for a host that is not loopback without allow_remote, or missing
  // assets (naming the folder).
  Server(Session& session, ServerOptions options);
  ~Server();
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;

  // Binds the listening socket; returns the port (the chosen one for port 0).
  // \throw IOError naming host and port when the address cannot be bound.
  int bind();
  // "http://HOST:PORT/" once bound.
  std::string url() const;
  // Serves until stop() (from any thread). Returns false if the server could not run.
  bool run();
  void stop();

 private:
  void add_routes();

  Session& session_;
  std::mutex session_mutex_;  // one session call at a time
  ServerOptions options_;
  int port_ = -1;
  std::unique_ptr<httplib::Server> http_;
};

}  // namespace meshemd::view
