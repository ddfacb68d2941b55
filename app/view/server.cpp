#include "view/server.h"  // first: Eigen before <resolv.h> (httplib.h), which defines _res

#include <arpa/inet.h>
#include <httplib.h>
#include <netdb.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <new>
#include <nlohmann/json.hpp>
#include <sstream>

#include "meshemd/errors.h"
#include "meshemd/io/mesh_io.h"
#include "meshemd/operations/denoise.h"
#include "meshemd/render/render.h"
#include "meshemd/util/colormap.h"

namespace meshemd::view {

namespace fs = std::filesystem;

bool is_loopback_host(const std::string& host) {
  if (host == "localhost") return true;
  in_addr a4{};
  if (inet_pton(AF_INET, host.c_str(), &a4) == 1) return (ntohl(a4.s_addr) >> 24) == 127;
  in6_addr a6{};
  if (inet_pton(AF_INET6, host.c_str(), &a6) == 1)
    return IN6_IS_ADDR_LOOPBACK(&a6) || (IN6_IS_ADDR_V4MAPPED(&a6) && a6.s6_addr[12] == 127);
  return false;
}

std::string missing_assets(const std::string& dir) {
  for (const char* f : {"index.html", "src/main.js", "node_modules/three/build/three.module.js",
                        "node_modules/three/examples/jsm/controls/OrbitControls.js"})
    if (!fs::is_regular_file(fs::path(dir) / f)) return (fs::path(dir) / f).string();
  return "";
}

namespace {

// The part of a Host header before the port, without IPv6 brackets.
std::string host_of_header(const std::string& value) {
  if (!value.empty() && value[0] == '[') {
    const std::size_t end = value.find(']');
    return end == std::string::npos ? value : value.substr(1, end - 1);
  }
  return value.substr(0, value.find(':'));
}

std::string float32_bytes(const Eigen::MatrixXd& V) {  // row by row: x0 y0 z0 x1 ...
  std::string out(static_cast<std::size_t>(V.size()) * sizeof(float), '\0');
  std::size_t at = 0;
  for (Eigen::Index i = 0; i < V.rows(); ++i)
    for (Eigen::Index c = 0; c < V.cols(); ++c, at += sizeof(float)) {
      const float x = static_cast<float>(V(i, c));
      std::memcpy(out.data() + at, &x, sizeof(float));
    }
  return out;
}

std::string uint32_bytes(const Eigen::MatrixXi& F) {
  std::string out(static_cast<std::size_t>(F.size()) * sizeof(std::uint32_t), '\0');
  std::size_t at = 0;
  for (Eigen::Index i = 0; i < F.rows(); ++i)
    for (Eigen::Index c = 0; c < F.cols(); ++c, at += sizeof(std::uint32_t)) {
      const auto x = static_cast<std::uint32_t>(F(i, c));
      std::memcpy(out.data() + at, &x, sizeof(x));
    }
  return out;
}

void error(httplib::Response& res, int status, const std::string& message) {
  std::string line = message;
  for (char& c : line)
    if (c == '\n' || c == '\r') c = ' ';
  res.status = status;
  res.set_content(line + "\n", "text/plain; charset=utf-8");
}

// Whether a listening socket could be made on host:port now (false: the port is in use there).
bool port_is_free(const std::string& host, int port) {
  addrinfo hints{}, *found = nullptr;
  hints.ai_socktype = SOCK_STREAM;
  hints.ai_flags = AI_NUMERICSERV;
  if (getaddrinfo(host.c_str(), std::to_string(port).c_str(), &hints, &found) != 0 || !found) return true;
  bool in_use = false;
  for (addrinfo* a = found; a && !in_use; a = a->ai_next) {
    const int s = socket(a->ai_family, a->ai_socktype | SOCK_CLOEXEC, a->ai_protocol);
    if (s < 0) continue;
    const int yes = 1;
    setsockopt(s, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof(yes));
    if (::bind(s, a->ai_addr, a->ai_addrlen) != 0 && errno == EADDRINUSE) in_use = true;
    close(s);
  }
  freeaddrinfo(found);
  return !in_use;
}

std::string read_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// The current mesh in a format, through the library's writer and a scratch file.
std::string mesh_bytes(const Mesh& mesh, const std::string& extension) {
  static std::atomic<int> counter{0};
  const fs::path path = fs::temp_directory_path() / ("meshemd-view-" + std::to_string(getpid()) + "-" +
                                                     std::to_string(counter++) + "." + extension);
  WriteOptions wo;
  wo.binary = true;
  write_mesh(path.string(), mesh, wo);
  std::string bytes = read_file(path);
  std::error_code ignored;
  fs::remove(path, ignored);
  return bytes;
}

}  // namespace

Server::Server(Session& session, ServerOptions options)
    : session_(session), options_(std::move(options)), http_(std::make_unique<httplib::Server>()) {
  if (!options_.allow_remote && !is_loopback_host(options_.host))
    throw InvalidInput("--host " + options_.host +
                       " is not a loopback address: the viewer would be reachable from other machines (add "
                       "--allow-remote to allow that)");
  if (const std::string missing = missing_assets(options_.assets); !missing.empty())
    throw InvalidInput("--assets " + options_.assets + ": " + missing +
                       " is missing (scripts/setup.sh runs npm ci in viewer/ for three.js)");
  add_routes();
}

Server::~Server() = default;

int Server::bind() {
  http_->set_payload_max_length(options_.max_body_bytes);
  http_->set_keep_alive_max_count(1000);
  http_->set_tcp_nodelay(true);
  // SO_REUSEADDR only: cpp-httplib's default adds SO_REUSEPORT, with which a second server on a
  // port in use binds too and the kernel splits the connections between the two.
  http_->set_socket_options([](socket_t sock) {
    const int yes = 1;
    setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof(yes));
  });
  if (options_.port == 0) {
    port_ = http_->bind_to_any_port(options_.host);
  } else {
    port_ = http_->bind_to_port(options_.host, options_.port) ? options_.port : -1;
  }
  if (port_ < 0) {
    if (options_.port != 0 && !port_is_free(options_.host, options_.port))
      throw IOError("--port " + std::to_string(options_.port) + ": the port is in use on " + options_.host +
                    " (another server listens there; --port 0 picks a free one)");
    throw IOError("--host " + options_.host + ": cannot listen on " + options_.host + ":" +
                  std::to_string(options_.port) + " (not an address of this machine?)");
  }
  return port_;
}

std::string Server::url() const {
  const bool v6 = options_.host.find(':') != std::string::npos;
  return "http://" + (v6 ? "[" + options_.host + "]" : options_.host) + ":" + std::to_string(port_) + "/";
}

bool Server::run() { return http_->listen_after_bind(); }

void Server::stop() { http_->stop(); }

void Server::add_routes() {
  httplib::Server& h = *http_;
  const fs::path assets(options_.assets);
  const httplib::Headers no_cache{{"Cache-Control", "no-cache"}};
  h.set_file_extension_and_mimetype_mapping("js", "text/javascript");
  h.set_file_extension_and_mimetype_mapping("css", "text/css");
  h.set_mount_point("/static", (assets / "src").string(), no_cache);
  h.set_mount_point("/vendor/three", (assets / "node_modules/three").string(), no_cache);

  // Replies that cpp-httplib makes itself (413 for a body above max_body_bytes, 404, ...) get a
  // one-line body too.
  h.set_error_handler([this](const httplib::Request& req, httplib::Response& res) {
    if (!res.body.empty()) return;
    if (res.status == 413)
      error(res, 413,
            "the request body is larger than " + std::to_string(options_.max_body_bytes) + " bytes, the largest taken");
    else if (res.status == 404)
      error(res, 404, "no such page: " + req.path);
    else
      error(res, res.status, "HTTP status " + std::to_string(res.status) + " for " + req.method + " " + req.path);
  });

  // Before any route: a Host header that names another machine is a page of another site
  // that resolved its name to this address (DNS rebinding); a POST without a JSON body type
  // could be another site's form. Both are refused before the body is read.
  h.set_pre_routing_handler([this](const httplib::Request& req, httplib::Response& res) {
    if (!options_.allow_remote && !is_loopback_host(host_of_header(req.get_header_value("Host")))) {
      error(res, 403, "the Host header must name a loopback address (127.0.0.1, localhost, [::1])");
      return httplib::Server::HandlerResponse::Handled;
    }
    if (req.method == "POST" && req.get_header_value("Content-Type").rfind("application/json", 0) != 0) {
      error(res, 415, "POST bodies must be JSON (Content-Type: application/json)");
      return httplib::Server::HandlerResponse::Handled;
    }
    return httplib::Server::HandlerResponse::Unhandled;
  });
  // The API's replies describe the session's state at that moment: never cached (which also
  // keeps the browser from writing each reply to its disk cache).
  h.set_post_routing_handler([](const httplib::Request& req, httplib::Response& res) {
    if (req.path.rfind("/api/", 0) == 0) res.set_header("Cache-Control", "no-store");
  });
  h.set_exception_handler([](const httplib::Request&, httplib::Response& res, std::exception_ptr ep) {
    try {
      std::rethrow_exception(ep);
    } catch (const RequestError& e) {
      error(res, 400, e.what());
    } catch (const InvalidArgument& e) {  // the parameter by its name, as in JSON bodies
      error(res, 400, e.spelled(e.parameter()));
    } catch (const InvalidInput& e) {
      error(res, 400, e.what());
    } catch (const std::bad_alloc&) {
      error(res, 500, "out of memory");
    } catch (const std::exception& e) {
      error(res, 500, e.what());
    } catch (...) {
      error(res, 500, "unknown error");
    }
  });

  h.Get("/", [assets](const httplib::Request&, httplib::Response& res) {
    res.set_header("Cache-Control", "no-cache");
    res.set_content(read_file(assets / "index.html"), "text/html; charset=utf-8");
  });

  h.Get("/favicon.ico", [](const httplib::Request&, httplib::Response& res) { res.status = 204; });

  h.Get("/api/info", [this](const httplib::Request&, httplib::Response& res) {
    const std::lock_guard lock(session_mutex_);
    const Session& s = session_;
    nlohmann::json presets = nlohmann::json::array();
    for (const auto& [name, gains] : s.presets()) presets.push_back({{"name", name}, {"gains", gains}});
    const Eigen::RowVector3d lo = s.input().V.colwise().minCoeff(), hi = s.input().V.colwise().maxCoeff();
    nlohmann::json settings = nlohmann::json::object();
    for (const auto& [name, value] : s.settings()) settings[name] = value;
    // The first view is render's default camera (RenderOptions); the legend's colours are the
    // colour map's own, sampled at 33 values from -range to +range.
    const RenderOptions view;
    nlohmann::json colormap = nlohmann::json::array();
    for (int k = 0; k <= 32; ++k) {
      const std::array<unsigned char, 3> c = coolwarm(k / 16.0 - 1.0);
      colormap.push_back({c[0], c[1], c[2]});
    }
    const nlohmann::json info = {
        {"name", options_.name},
        {"camera",
         {{"azimuth", view.azimuth}, {"elevation", view.elevation}, {"up", view.up == UpAxis::Z ? "z" : "y"}}},
        {"colormap", colormap},
        {"vertices", s.input().num_vertices()},
        {"faces", s.input().num_faces()},
        {"levels", s.levels()},
        {"fields", s.field_names()},
        {"presets", presets},
        {"denoise_presets", find_parameter(denoise_parameters(), "preset").choices},
        {"method", s.surface().method()},
        {"decomposition", settings},
        {"laplacian_target", settings.at("laplacian_target")},  // (emd, fpmd: always set)
        {"blend_width", s.blend_width()},
        {"mean_edge_length", s.mean_edge_length()},
        {"bbox_min", {lo[0], lo[1], lo[2]}},
        {"bbox_max", {hi[0], hi[1], hi[2]}},
        {"stop_reason", s.decomposition().stop_reason},
        {"download_formats", {"ply", "off", "obj", "stl"}}};
    res.set_content(info.dump(), "application/json");
  });

  h.Get("/api/faces", [this](const httplib::Request&, httplib::Response& res) {
    const std::lock_guard lock(session_mutex_);
    res.set_content(uint32_bytes(session_.input().F), "application/octet-stream");
  });
  h.Get("/api/positions", [this](const httplib::Request&, httplib::Response& res) {
    const std::lock_guard lock(session_mutex_);
    res.set_content(float32_bytes(session_.positions()), "application/octet-stream");
  });
  h.Get("/api/field", [this](const httplib::Request& req, httplib::Response& res) {
    const std::lock_guard lock(session_mutex_);
    res.set_content(float32_bytes(session_.field(req.get_param_value("name"))), "application/octet-stream");
  });
  h.Get("/api/colors", [this](const httplib::Request& req, httplib::Response& res) {
    const std::lock_guard lock(session_mutex_);
    const Eigen::VectorXd& values = session_.field(req.get_param_value("name"));
    const std::vector<std::array<unsigned char, 3>> colors = coolwarm_colors(values);
    res.set_header("X-Meshemd-Range", number_text(coolwarm_range(values)));
    std::string bytes(colors.size() * 3, '\0');
    for (std::size_t i = 0; i < colors.size(); ++i) std::memcpy(bytes.data() + 3 * i, colors[i].data(), 3);
    res.set_content(bytes, "application/octet-stream");
  });

  // The solves: new positions as Float32 x, y, z per vertex (little-endian), with what they cost.
  auto positions_reply = [this](httplib::Response& res, const Eigen::MatrixXd& V) {
    res.set_header("X-Meshemd-Seconds", std::to_string(session_.last_stats().seconds));
    res.set_header("X-Meshemd-CG-Iterations", std::to_string(session_.last_stats().cg_iterations));
    res.set_header("X-Meshemd-Noise-Kept", std::to_string(session_.last_stats().noise_kept));
    if (!session_.last_stats().note.empty()) {
      std::string note = session_.last_stats().note;  // a header value: printable ASCII only
      for (char& c : note)
        if (static_cast<unsigned char>(c) < 32 || static_cast<unsigned char>(c) > 126) c = ' ';
      res.set_header("X-Meshemd-Note", note);
    }
    res.set_content(float32_bytes(V), "application/octet-stream");
  };
  h.Post("/api/filter", [this, positions_reply](const httplib::Request& req, httplib::Response& res) {
    const std::lock_guard lock(session_mutex_);
    const Arguments args = parse_filter_request(req.body);
    positions_reply(res, session_.filter(args));
  });
  h.Post("/api/denoise", [this, positions_reply](const httplib::Request& req, httplib::Response& res) {
    const Arguments args = parse_denoise_request(req.body);
    const std::lock_guard lock(session_mutex_);
    positions_reply(res, session_.denoise(args));
  });
  h.Post("/api/reset", [this, positions_reply](const httplib::Request&, httplib::Response& res) {
    const std::lock_guard lock(session_mutex_);
    positions_reply(res, session_.reset());
  });

  h.Get("/api/download", [this](const httplib::Request& req, httplib::Response& res) {
    const std::string format = req.has_param("format") ? req.get_param_value("format") : "ply";
    if (format != "ply" && format != "off" && format != "obj" && format != "stl")
      throw RequestError("format must be ply, off, obj or stl, not '" + format + "'");
    Mesh mesh;
    {
      const std::lock_guard lock(session_mutex_);
      mesh = session_.current();
    }
    res.set_header("Content-Disposition", "attachment; filename=\"" + options_.name + "_view." + format + "\"");
    res.set_content(mesh_bytes(mesh, format), "application/octet-stream");
  });
}

}  // namespace meshemd::view
