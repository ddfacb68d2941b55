// The viewer's round trip on a ~50k-vertex mesh: POST /api/filter with new gains to a server
// running in this process on a loopback port (cpp-httplib's client, one kept-alive
// connection), reply = Float32 positions; against the session's solve alone. Run:
// build/bench/meshemd_bench_view --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <thread>

#include "bench_main.h"
#include "environment.h"
#include "meshemd/meshemd.h"
#include "meshemd/runtime/process_runtime.h"
#include "view/server.h"
#include "view/session.h"
// After Eigen: <resolv.h>, which httplib.h includes, defines _res, a name in Eigen's headers.
#include <httplib.h>

namespace {

using namespace meshemd;

// mannequin-devil Loop x1: 51,841 vertices, open (the reconstruction's Woodbury path).
struct Viewer {
  std::unique_ptr<view::Session> session;
  std::unique_ptr<view::Server> server;
  std::thread thread;
  int port = 0;
  ~Viewer() {
    if (server) server->stop();
    if (thread.joinable()) thread.join();
  }
};

std::string stub_assets() {
  const std::filesystem::path dir = std::filesystem::path(MESHEMD_BENCH_TMP_DIR) / "view_assets";
  for (const char* f : {"index.html", "src/main.js", "node_modules/three/build/three.module.js",
                        "node_modules/three/examples/jsm/controls/OrbitControls.js"}) {
    std::filesystem::create_directories((dir / f).parent_path());
    std::ofstream(dir / f) << "\n";
  }
  return dir.string();
}

Viewer& viewer() {
  static Viewer v;
  if (!v.session) {
    const Mesh m = loop_subdivide(read_mesh(std::string(MESHEMD_DATA_DIR) + "/mannequin-devil.off").mesh, 1);
    v.session = std::make_unique<view::Session>(m, view::SessionOptions{});
    view::ServerOptions o;
    o.port = 0;
    o.assets = stub_assets();
    v.server = std::make_unique<view::Server>(*v.session, o);
    v.port = v.server->bind();
    v.thread = std::thread([server = v.server.get()] { server->run(); });
  }
  return v;
}

std::string gains_body(double g, const std::string& region = "") {
  return "{\"gains\":[" + std::to_string(g) + ",1,1]" + region + "}";
}

// The session's filter alone: gains, reconstruction (solves with the one factorisation).
void BM_ViewFilterSession(benchmark::State& state) {
  Viewer& v = viewer();
  double gain = 0;
  for (auto _ : state) {
    gain = gain > 2 ? 0 : gain + 0.5;  // a different filter each time
    benchmark::DoNotOptimize(v.session->filter({{"gains", std::vector<double>{gain, 1, 1}}}).data());
  }
  state.counters["vertices"] = v.session->input().num_vertices();
}

// Request -> parse -> solve -> Float32 reply, over HTTP on the loopback interface.
void BM_ViewFilterRoundTrip(benchmark::State& state) {
  Viewer& v = viewer();
  httplib::Client client("127.0.0.1", v.port);
  client.set_keep_alive(true);
  client.set_read_timeout(60, 0);
  const bool region = state.range(0) == 1;
  // A painted patch (vertices 0..1999, 5 mean edge lengths of blend), as the brush sends it.
  std::string patch;
  if (region) {
    patch = ",\"region\":{\"vertices\":[";
    for (int i = 0; i < 2000; ++i) {
      if (i) patch += ',';
      patch += std::to_string(i);
    }
    patch += "],\"blend_width\":5}";
  }
  double gain = 0;
  std::size_t bytes = 0;
  for (auto _ : state) {
    gain = gain > 2 ? 0 : gain + 0.5;
    auto r = client.Post("/api/filter", gains_body(gain, patch), "application/json");
    if (!r || r->status != 200) {
      state.SkipWithError("request failed");
      break;
    }
    bytes = r->body.size();
    benchmark::DoNotOptimize(r->body.data());
  }
  state.counters["vertices"] = v.session->input().num_vertices();
  state.counters["reply_bytes"] = static_cast<double>(bytes);
}

BENCHMARK(BM_ViewFilterSession)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ViewFilterRoundTrip)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

int main(int argc, char** argv) { return meshemd::bench::run_benchmarks(argc, argv); }
