// The viewer's HTTP side in-process (cpp-httplib's client on an ephemeral loopback port):
// binary positions equal the session's, refusals are 4xx with one line and change nothing,
// and the server is loopback-only unless asked.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "test_helpers.h"
#include "view/server.h"
#include "view/session.h"
// After Eigen: <resolv.h>, which httplib.h includes, defines _res, a name in Eigen's headers.
#include <httplib.h>

using namespace meshemd;

namespace {

// Stand-ins for the page's files (the C++ tests do not need npm's three.js).
std::string stub_assets() {
  const std::filesystem::path dir = test::tmp_path("view_assets");
  for (const char* f : {"index.html", "src/main.js", "node_modules/three/build/three.module.js",
                        "node_modules/three/examples/jsm/controls/OrbitControls.js"}) {
    std::filesystem::create_directories((dir / f).parent_path());
    std::ofstream(dir / f) << "// " << f << "\n";
  }
  return dir.string();
}

std::vector<float> floats(const std::string& bytes) {
  std::vector<float> v(bytes.size() / sizeof(float));
  std::memcpy(v.data(), bytes.data(), v.size() * sizeof(float));
  return v;
}

class ViewServer : public testing::Test {
 protected:
  static void SetUpTestSuite() {
    session_ = new view::Session(test::load("fandisk.off"), view::SessionOptions{});
    view::ServerOptions o;
    o.port = 0;
    o.assets = stub_assets();
    o.name = "fandisk";
    o.max_body_bytes = 1 << 20;
    server_ = new view::Server(*session_, o);
    port_ = server_->bind();
    thread_ = new std::thread([] { server_->run(); });
  }
  static void TearDownTestSuite() {
    server_->stop();
    thread_->join();
    delete thread_;
    delete server_;
    delete session_;
  }
  httplib::Client client() const {
    httplib::Client c("127.0.0.1", port_);
    c.set_read_timeout(60, 0);
    return c;
  }
  std::vector<float> positions() const {
    auto r = client().Get("/api/positions");
    EXPECT_TRUE(r);
    return r ? floats(r->body) : std::vector<float>{};
  }

  static view::Session* session_;
  static view::Server* server_;
  static std::thread* thread_;
  static int port_;
};
view::Session* ViewServer::session_ = nullptr;
view::Server* ViewServer::server_ = nullptr;
std::thread* ViewServer::thread_ = nullptr;
int ViewServer::port_ = 0;

}  // namespace

TEST_F(ViewServer, FilterRepliesWithTheSessionsPositionsAsFloat32) {
  httplib::Client c = client();
  auto r = c.Post("/api/filter", "{\"gains\":[1,2.5,1]}", "application/json");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body;
  const std::vector<float> got = floats(r->body);
  const Eigen::MatrixXd& V = session_->positions();
  ASSERT_EQ(got.size(), static_cast<std::size_t>(3 * V.rows()));
  for (Eigen::Index i = 0; i < V.rows(); ++i)
    for (int k = 0; k < 3; ++k) ASSERT_EQ(got[static_cast<std::size_t>(3 * i + k)], static_cast<float>(V(i, k)));
  EXPECT_TRUE(r->has_header("X-Meshemd-Seconds"));
  EXPECT_EQ(positions(), got);
}

TEST_F(ViewServer, InfoFacesAndFieldsDescribeTheMesh) {
  httplib::Client c = client();
  auto info = c.Get("/api/info");
  ASSERT_TRUE(info);
  const nlohmann::json j = nlohmann::json::parse(info->body);
  EXPECT_EQ(j["vertices"], session_->input().num_vertices());
  EXPECT_EQ(j["levels"], 3);
  EXPECT_EQ(j["fields"].size(), 5u);
  EXPECT_EQ(j["name"], "fandisk");
  auto faces = c.Get("/api/faces");
  ASSERT_TRUE(faces);
  EXPECT_EQ(faces->body.size(), static_cast<std::size_t>(session_->input().F.size()) * 4);
  std::uint32_t f0[3];
  std::memcpy(f0, faces->body.data(), sizeof(f0));
  for (int k = 0; k < 3; ++k) EXPECT_EQ(static_cast<int>(f0[k]), session_->input().F(0, k));
  auto colors = c.Get("/api/colors?name=imf1");
  ASSERT_TRUE(colors);
  EXPECT_EQ(colors->body.size(), static_cast<std::size_t>(3 * session_->input().num_vertices()));
  auto field = c.Get("/api/field?name=residue");
  ASSERT_TRUE(field);
  EXPECT_EQ(floats(field->body)[7], static_cast<float>(session_->field("residue")[7]));
  auto unknown = c.Get("/api/colors?name=imf9");
  ASSERT_TRUE(unknown);
  EXPECT_EQ(unknown->status, 400);
}

TEST_F(ViewServer, BadRequestsGet4xxAndLeaveTheSessionIntact) {
  httplib::Client c = client();
  ASSERT_EQ(c.Post("/api/filter", "{\"gains\":[0,0.5,1]}", "application/json")->status, 200);
  const std::vector<float> before = positions();
  struct Case {
    std::string path, body, type;
    int status;
  };
  const std::string big(2 << 20, ' ');
  for (const Case& k : std::vector<Case>{
           {"/api/filter", "{\"gains\":[1,2]}", "application/json", 400},
           {"/api/filter", "not json", "application/json", 400},
           {"/api/filter", "{\"gains\":[1,2,3],\"region\":{\"vertices\":[99999]}}", "application/json", 400},
           {"/api/filter", "{\"gains\":[1,2,3]}", "text/plain", 415},
           {"/api/filter", big, "application/json", 413},
           {"/api/denoise", "{\"preset\":\"smooth\"}", "application/json", 400}}) {
    auto r = c.Post(k.path.c_str(), k.body, k.type.c_str());
    ASSERT_TRUE(r) << k.body.substr(0, 40);
    EXPECT_EQ(r->status, k.status) << k.body.substr(0, 40) << ": " << r->body;
    if (k.status != 413) {
      EXPECT_EQ(r->body.find('\n'), r->body.size() - 1) << r->body;  // one line
    }
    EXPECT_EQ(positions(), before) << k.body.substr(0, 40);
  }
  auto download = c.Get("/api/download?format=xyz");
  ASSERT_TRUE(download);
  EXPECT_EQ(download->status, 400);
  EXPECT_EQ(c.Get("/api/nothing")->status, 404);
}

TEST_F(ViewServer, AnotherSitesHostHeaderIsRefused) {
  httplib::Client c = client();
  auto r = c.Get("/api/info", httplib::Headers{{"Host", "evil.example:80"}});
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 403);
  auto ok = c.Get("/api/info", httplib::Headers{{"Host", "localhost:" + std::to_string(port_)}});
  ASSERT_TRUE(ok);
  EXPECT_EQ(ok->status, 200);
}

TEST_F(ViewServer, DownloadIsTheCurrentMesh) {
  httplib::Client c = client();
  ASSERT_EQ(c.Post("/api/filter", "{\"gains\":[2.5,1.75,1]}", "application/json")->status, 200);
  for (const std::string format : {"ply", "off", "obj"}) {
    auto r = c.Get(("/api/download?format=" + format).c_str());
    ASSERT_TRUE(r);
    ASSERT_EQ(r->status, 200);
    EXPECT_NE(r->get_header_value("Content-Disposition").find("fandisk_view." + format), std::string::npos);
    const std::string path = test::tmp_path("view_download." + format);
    std::ofstream(path, std::ios::binary) << r->body;
    const Mesh m = read_mesh(path).mesh;
    EXPECT_EQ(m.F, session_->input().F);
    EXPECT_LT((m.V - session_->positions()).cwiseAbs().maxCoeff(), 1e-12);
  }
}

TEST(ViewServerOptions, OnlyLoopbackUnlessAllowed) {
  EXPECT_TRUE(view::is_loopback_host("127.0.0.1"));
  EXPECT_TRUE(view::is_loopback_host("127.3.2.1"));
  EXPECT_TRUE(view::is_loopback_host("::1"));
  EXPECT_TRUE(view::is_loopback_host("::ffff:127.0.0.1"));
  EXPECT_TRUE(view::is_loopback_host("localhost"));
  EXPECT_FALSE(view::is_loopback_host("0.0.0.0"));
  EXPECT_FALSE(view::is_loopback_host("::"));
  EXPECT_FALSE(view::is_loopback_host("192.168.1.4"));
  EXPECT_FALSE(view::is_loopback_host("example.org"));
  EXPECT_FALSE(view::is_loopback_host(""));
  view::Session session(icosphere(2), view::SessionOptions{});
  view::ServerOptions o;
  o.assets = stub_assets();
  o.host = "0.0.0.0";
  EXPECT_THROW(view::Server(session, o), InvalidInput);
  o.assets = test::tmp_path("no_such_assets");
  o.host = "127.0.0.1";
  EXPECT_THROW(view::Server(session, o), InvalidInput);
}
