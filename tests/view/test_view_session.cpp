// The viewer's session and request parsing, without HTTP: the positions it returns are those
// of SurfaceFilter for the same gains, and a refused request changes nothing.
#include <gtest/gtest.h>

#include "meshemd/operations/denoise.h"
#include "test_helpers.h"
#include "view/requests.h"
#include "view/session.h"

using namespace meshemd;
using view::RequestError;
using view::Session;

namespace {

double diagonal(const Mesh& m) { return (m.V.colwise().maxCoeff() - m.V.colwise().minCoeff()).norm(); }

// One session of fandisk (6,475 vertices, closed) for the tests that only read it or restore it.
Session& fandisk_session() {
  static Session session(test::load("fandisk.off"), view::SessionOptions{});
  return session;
}

// Gains as a filter request.
Arguments gains(const std::vector<double>& g) { return {{"gains", g}}; }

// An independent path: operators, signal, EMD with a context, SurfaceFilter.
SurfaceFilter reference_filter(const Mesh& mesh, const SurfaceOperators& ops) {
  const Eigen::VectorXd s = mean_curvature_signal(ops, mesh.V);
  DecompositionContext context;
  Decomposition d = emd(ops, s, {}, {}, &context);
  return SurfaceFilter(mesh, ops, std::move(d), {}, &context);
}

}  // namespace

TEST(ViewSession, FilteredPositionsAreSurfaceFilterApply) {
  Session& session = fandisk_session();
  const Mesh& mesh = session.input();
  const SurfaceOperators ops = build_surface_operators(mesh);
  const SurfaceFilter filter = reference_filter(mesh, ops);
  ASSERT_EQ(session.levels(), 3);
  for (const std::vector<double>& gains : {std::vector<double>{1, 2.5, 1}, {0, 0.5, 1}, {3, 0, 2}}) {
    const Eigen::MatrixXd V = session.filter(::gains(gains));
    const Eigen::MatrixXd W = filter.apply(gains, ReconstructionTarget::Delta);
    EXPECT_LT((V - W).cwiseAbs().maxCoeff(), 1e-9 * diagonal(mesh));
    EXPECT_GT((V - mesh.V).cwiseAbs().maxCoeff(), 1e-4 * diagonal(mesh));  // the filter did something
    EXPECT_EQ(session.positions(), V);
  }
  session.reset();
}

TEST(ViewSession, UnitGainsWithTheDeltaTargetGiveTheMeshBack) {
  Session& session = fandisk_session();
  const Eigen::MatrixXd V = session.filter(gains({1, 1, 1}));
  EXPECT_LT((V - session.input().V).cwiseAbs().maxCoeff(), 1e-8 * session.mean_edge_length());
  session.reset();
  EXPECT_EQ(session.positions(), session.input().V);
}

TEST(ViewSession, RegionFilterIsTheBlendOfLocalGains) {
  Session& session = fandisk_session();
  const Mesh& mesh = session.input();
  const SurfaceOperators ops = build_surface_operators(mesh);
  const SurfaceFilter filter = reference_filter(mesh, ops);
  const std::vector<double> g{2.5, 1.75, 1};
  const Eigen::MatrixXd V = session.filter(view::parse_filter_request(
      "{\"gains\":[2.5,1.75,1],\"region\":{\"vertices\":[401,10,11,12,400,11],\"blend_width\":4}}"));
  const Eigen::VectorXd w =
      region_weights_vertices(mesh, ops.topology, {10, 11, 12, 400, 401}, 4.0 * ops.mean_edge_length);
  const Eigen::MatrixXd W = filter.apply_local(blend_gains(w, g, {1, 1, 1}), ReconstructionTarget::Delta);
  EXPECT_LT((V - W).cwiseAbs().maxCoeff(), 1e-9 * diagonal(mesh));
  // Neither the input nor the global filter with the same gains.
  EXPECT_GT((V - mesh.V).cwiseAbs().maxCoeff(), 1e-6 * diagonal(mesh));
  EXPECT_GT((V - filter.apply(g, ReconstructionTarget::Delta)).cwiseAbs().maxCoeff(), 1e-6 * diagonal(mesh));
  // Without a blend width, the library's (5 mean edge lengths) unless the session sets one.
  const Eigen::MatrixXd V5 =
      session.filter(view::parse_filter_request("{\"gains\":[2.5,1.75,1],\"region\":{\"vertices\":[10]}}"));
  const Eigen::VectorXd w5 = region_weights_vertices(mesh, ops.topology, {10}, 5.0 * ops.mean_edge_length);
  EXPECT_LT((V5 - filter.apply_local(blend_gains(w5, g, {1, 1, 1}), ReconstructionTarget::Delta)).cwiseAbs().maxCoeff(),
            1e-9 * diagonal(mesh));
  session.reset();
}

TEST(ViewSession, FieldsAreTheDecomposition) {
  const Session& session = fandisk_session();
  EXPECT_EQ(session.field_names(), (std::vector<std::string>{"signal", "imf1", "imf2", "imf3", "residue"}));
  Eigen::VectorXd sum = session.field("residue");
  for (int k = 1; k <= 3; ++k) sum += session.field("imf" + std::to_string(k));
  EXPECT_LT((sum - session.field("signal")).norm(), 1e-12 * session.field("signal").norm());
  EXPECT_THROW(session.field("imf4"), RequestError);
  EXPECT_THROW(session.field(""), RequestError);
  ASSERT_EQ(session.presets().size(), preset_names().size());
  EXPECT_EQ(session.presets()[0].second, preset_gains(session.presets()[0].first, 3));
}

TEST(ViewSession, RefusedRequestsLeaveTheStateAsItWas) {
  Session& session = fandisk_session();
  const Eigen::MatrixXd before = session.filter(gains({1, 2.5, 1}));
  for (const char* body : {"",
                           "{",
                           "[1,2,3]",
                           "{\"gains\":[1,2]}",
                           "{\"gains\":[1,2,3,4]}",
                           "{\"gains\":\"1,2,3\"}",
                           "{\"gains\":[1,null,1]}",
                           "{\"gains\":[1,NaN,1]}",
                           "{\"gains\":[1,1e999,1]}",
                           "{\"gains\":[1,2e6,1]}",
                           "{\"gain\":[1,1,1]}",
                           "{\"gains\":[1,1,1],\"laplacian_target\":\"up\"}",
                           "{\"gains\":[1,1,1],\"laplacian_target\":3}",
                           "{\"gains\":[1,1,1],\"gains\":[1,2,1]}",
                           "{\"gains\":[1,1,1],\"region\":{\"vertices\":[1],\"vertices\":[2]}}",
                           "{\"gains\":[1,1,1],\"region\":{\"vertices\":[]}}",
                           "{\"gains\":[1,1,1],\"region\":{\"vertices\":[-1]}}",
                           "{\"gains\":[1,1,1],\"region\":{\"vertices\":[6475]}}",
                           "{\"gains\":[1,1,1],\"region\":{\"vertices\":[1.5]}}",
                           "{\"gains\":[1,1,1],\"region\":{\"vertices\":[1],\"blend_width\":-1}}",
                           "{\"gains\":[1,1,1],\"region\":{\"vertices\":[1],\"outside_gains\":[1]}}",
                           "{\"gains\":[1,1,1],\"region\":{\"vertices\":[1],\"radius\":3}}",
                           "{\"gains\":[1,1,1],\"region\":[1,2]}"}) {
    std::string refusal;  // the body's (RequestError) or the library's (InvalidArgument)
    try {
      session.filter(view::parse_filter_request(body));
      ADD_FAILURE() << "accepted: " << body;
    } catch (const RequestError& e) {
      refusal = e.what();
    } catch (const InvalidArgument& e) {
      refusal = e.what();
    }
    EXPECT_EQ(refusal.find('\n'), std::string::npos) << refusal;
    EXPECT_FALSE(refusal.empty()) << body;
    EXPECT_EQ(session.positions(), before) << body;
  }
  // Arguments built in code: the library refuses them (the parameter named), the state stays.
  for (const Arguments& bad :
       {gains({1, 1}), Arguments{{"gains", std::vector<double>{1, 1, 1}}, {"gain", 1.0}},
        Arguments{{"gains", std::vector<double>{1, 1, 1}}, {"gains", std::vector<double>{1, 1, 2}}},
        Arguments{{"gains", std::vector<double>{1, 1, 1}}, {"outside_gains", std::vector<double>{1, 1, 1}}}}) {
    EXPECT_THROW(session.filter(bad), InvalidArgument);
    EXPECT_EQ(session.positions(), before);
  }
  // A denoise body that is not an object of values is the request's error; a bad value or name
  // is the library's (the parameter named), and neither changes the surface.
  for (const char* body : {"not json", "[1]", "{\"preset\":{\"a\":1}}"})
    EXPECT_THROW(view::parse_denoise_request(body), RequestError) << body;
  for (const char* body :
       {"{\"preset\":\"smooth\"}", "{\"preset\":1}", "{\"preset\":\"cad\",\"x\":1}", "{\"noise_factor\":-1}"}) {
    try {
      session.denoise(view::parse_denoise_request(body));
      ADD_FAILURE() << body;
    } catch (const InvalidArgument& e) {
      EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
    }
  }
  EXPECT_EQ(session.positions(), before);
  session.reset();
}

TEST(ViewSession, RequestsParseToWhatTheySay) {
  const Arguments a = view::parse_filter_request("{\"gains\":[0, 0.5, 1]}");
  ASSERT_EQ(a.size(), 1u);
  EXPECT_EQ(std::get<std::vector<double>>(*find_argument(a, "gains")), (std::vector<double>{0, 0.5, 1}));
  const Arguments b = view::parse_filter_request(
      "{\"gains\":[1,2,3],\"laplacian_target\":\"paper\",\"region\":{\"vertices\":[5,3,5,99],\"blend_width\":2,"
      "\"outside_gains\":[0,0,0]}}");
  ASSERT_EQ(b.size(), 5u);
  EXPECT_EQ(std::get<std::string>(*find_argument(b, "laplacian_target")), "paper");
  EXPECT_EQ(std::get<std::vector<int>>(*find_argument(b, "region_vertices")), (std::vector<int>{3, 5, 99}));
  EXPECT_EQ(std::get<double>(*find_argument(b, "blend_width")), 2);
  EXPECT_EQ(std::get<std::vector<double>>(*find_argument(b, "outside_gains")), (std::vector<double>{0, 0, 0}));
  const Arguments c = view::parse_filter_request("{\"gains\":[1,1,1],\"region\":{\"vertices\":[0]}}");
  EXPECT_EQ(find_argument(c, "blend_width"), nullptr);  // the library's or the session's
  EXPECT_EQ(find_argument(c, "outside_gains"), nullptr);
  const Arguments d = view::parse_denoise_request("{\"preset\":\"scan\",\"mu\":2.5,\"levels\":2,\"features\":[1,2]}");
  ASSERT_EQ(d.size(), 4u);
  EXPECT_EQ(std::get<std::string>(*find_argument(d, "preset")), "scan");
  EXPECT_EQ(std::get<double>(*find_argument(d, "mu")), 2.5);
  EXPECT_EQ(std::get<std::int64_t>(*find_argument(d, "levels")), 2);
  EXPECT_EQ(std::get<std::vector<int>>(*find_argument(d, "features")), (std::vector<int>{1, 2}));
}

TEST(ViewSession, DenoiseShowsThePresetsResultAndFiltersStillActOnTheInput) {
  const Mesh noisy = add_gaussian_noise(test::load("fandisk.off"), NoiseOptions{0.1, 1, false});
  Session session(noisy, view::SessionOptions{});
  const Arguments cad{{"preset", std::string("cad")}};
  const Eigen::MatrixXd V = session.denoise(cad);
  EXPECT_LT((V - meshemd::denoise(noisy, cad).mesh.V).cwiseAbs().maxCoeff(), 1e-12 * diagonal(noisy));
  EXPECT_GT((V - noisy.V).cwiseAbs().maxCoeff(), 0.1 * session.mean_edge_length());
  EXPECT_DOUBLE_EQ(session.last_stats().noise_kept, 1.0);  // noise: the bound does not hold it back
  EXPECT_EQ(session.current().F, noisy.F);
  EXPECT_LT((session.filter(gains({1, 1, 1})) - noisy.V).cwiseAbs().maxCoeff(), 1e-8 * session.mean_edge_length());
}

// A clean mesh measures no noise: the noise bound keeps it as it is, and the stats say so.
TEST(ViewSession, DenoisingACleanMeshKeepsItAndSaysSo) {
  const Mesh clean = test::load("fandisk.off");
  Session session(clean, view::SessionOptions{});
  const Eigen::MatrixXd V = session.denoise({});
  EXPECT_EQ(V, clean.V);
  EXPECT_DOUBLE_EQ(session.last_stats().noise_kept, 0.0);
}

TEST(ViewSession, BadOptionsAreRefusedBeforeAnyWork) {
  view::SessionOptions o;
  o.decomposition = {{"levels", std::int64_t{0}}};
  EXPECT_THROW(Session(test::load("fandisk.off"), o), InvalidArgument);
  o.decomposition = {{"method", std::string("coords")}};
  EXPECT_THROW(Session(test::load("fandisk.off"), o), InvalidArgument);
  o = {};
  o.filter_defaults = {{"blend_width", -1.0}};
  EXPECT_THROW(Session(test::load("fandisk.off"), o), InvalidArgument);
}

// The session shows FPMD's decomposition too: its filters are those of the library's
// DecomposedSurface with the same arguments, the features held.
TEST(ViewSession, FpmdSessionFiltersAsTheLibraryDoes) {
  const Mesh mesh = test::load("fandisk.off");
  view::SessionOptions o;
  o.decomposition = {{"method", std::string("fpmd")}, {"levels", std::int64_t{2}}};
  Session session(mesh, o);
  ASSERT_EQ(session.levels(), 2);
  const DecomposedSurface surface(mesh, o.decomposition);
  const Eigen::MatrixXd V = session.filter(gains({0, 0}));
  const Eigen::MatrixXd W = surface.filter(gains({0, 0})).front().V;
  EXPECT_LT((V - W).cwiseAbs().maxCoeff(), 1e-9 * diagonal(mesh));
  EXPECT_GT((V - mesh.V).cwiseAbs().maxCoeff(), 1e-4 * diagonal(mesh));
  for (int v : surface.held_vertices()) EXPECT_LT((V.row(v) - mesh.V.row(v)).norm(), 1e-3 * diagonal(mesh)) << v;
}
