#include "view/requests.h"

#include <algorithm>
#include <cstdint>
#include <limits>
#include <nlohmann/json.hpp>

namespace meshemd::view {

namespace {

using nlohmann::json;

json parse_object(const std::string& body) {
  // A key given twice in one object is refused (JSON leaves it open; nlohmann keeps the last).
  std::vector<std::vector<std::string>> keys;  // per open object
  std::string duplicate;
  const json::parser_callback_t watch = [&](int, json::parse_event_t event, json& parsed) {
    if (event == json::parse_event_t::object_start) keys.emplace_back();
    if (event == json::parse_event_t::object_end && !keys.empty()) keys.pop_back();
    if (event == json::parse_event_t::key && !keys.empty()) {
      const std::string k = parsed.get<std::string>();
      if (std::find(keys.back().begin(), keys.back().end(), k) != keys.back().end() && duplicate.empty()) duplicate = k;
      keys.back().push_back(k);
    }
    return true;
  };
  json j = json::parse(body, watch, false);
  if (j.is_discarded()) throw RequestError("the body is not JSON");
  if (!duplicate.empty()) throw RequestError("the key '" + duplicate + "' is given twice");
  if (!j.is_object()) throw RequestError("the body must be a JSON object");
  return j;
}

void check_keys(const json& j, const std::string& where, const std::vector<std::string>& allowed) {
  for (const auto& item : j.items())
    if (std::find(allowed.begin(), allowed.end(), item.key()) == allowed.end())
      throw RequestError(where + "unknown key '" + item.key() + "'");
}

std::vector<double> numbers_of(const json& j, const std::string& name) {
  if (!j.is_array()) throw RequestError(name + " must be an array of numbers");
  std::vector<double> g;
  for (const json& x : j) {
    if (!x.is_number()) throw RequestError(name + " must be an array of numbers");
    g.push_back(x.get<double>());
  }
  return g;
}

}  // namespace

Arguments parse_filter_request(const std::string& body) {
  const json j = parse_object(body);
  check_keys(j, "", {"gains", "laplacian_target", "region"});
  Arguments args;
  if (!j.contains("gains")) throw RequestError("gains is missing (one gain per IMF)");
  args.push_back({"gains", numbers_of(j["gains"], "gains")});
  if (j.contains("laplacian_target")) {
    if (!j["laplacian_target"].is_string()) throw RequestError("laplacian_target must be \"delta\" or \"paper\"");
    args.push_back({"laplacian_target", j["laplacian_target"].get<std::string>()});
  }
  if (j.contains("region") && !j["region"].is_null()) {
    const json& r = j["region"];
    if (!r.is_object()) throw RequestError("region must be an object");
    check_keys(r, "region: ", {"vertices", "blend_width", "outside_gains"});
    if (!r.contains("vertices") || !r["vertices"].is_array())
      throw RequestError("region.vertices must be an array of vertex ids");
    std::vector<int> vertices;
    for (const json& x : r["vertices"]) {
      if (!x.is_number_integer()) throw RequestError("region.vertices must be an array of integer vertex ids");
      const auto v = x.get<long long>();
      if (v < 0 || v > std::numeric_limits<int>::max())
        throw RequestError("region.vertices: vertex " + std::to_string(v) + " is out of range");
      vertices.push_back(static_cast<int>(v));
    }
    if (vertices.empty()) throw RequestError("region.vertices is empty (paint at least one vertex)");
    std::sort(vertices.begin(), vertices.end());
    vertices.erase(std::unique(vertices.begin(), vertices.end()), vertices.end());
    args.push_back({"region_vertices", vertices});
    if (r.contains("blend_width")) {
      if (!r["blend_width"].is_number()) throw RequestError("region.blend_width must be a number");
      args.push_back({"blend_width", r["blend_width"].get<double>()});
    }
    if (r.contains("outside_gains")) args.push_back({"outside_gains", numbers_of(r["outside_gains"], "outside_gains")});
  }
  return args;
}

Arguments parse_denoise_request(const std::string& body) {
  // The denoise parameters by name (meshemd/operations/denoise.h), JSON values as they are:
  // the library checks them (errors name the parameter).
  const json j = parse_object(body);
  Arguments args;
  for (const auto& item : j.items()) {
    const std::string& name = item.key();
    const json& v = item.value();
    if (v.is_null()) continue;
    if (v.is_boolean()) {
      args.push_back({name, v.get<bool>()});
    } else if (v.is_number_integer()) {
      args.push_back({name, v.get<std::int64_t>()});
    } else if (v.is_number()) {
      args.push_back({name, v.get<double>()});
    } else if (v.is_string()) {
      args.push_back({name, v.get<std::string>()});
    } else if (v.is_array()) {
      const bool ints = std::all_of(v.begin(), v.end(), [](const json& x) { return x.is_number_integer(); });
      if (ints && name == "features") {
        std::vector<int> idx;
        for (const json& x : v) {
          const auto i = x.get<std::int64_t>();
          if (i < 0 || i > std::numeric_limits<int>::max())
            throw RequestError("features: vertex " + std::to_string(i) + " is out of range");
          idx.push_back(static_cast<int>(i));
        }
        args.push_back({name, idx});
      } else {
        std::vector<double> xs;
        for (const json& x : v) {
          if (!x.is_number()) throw RequestError(name + " must be a list of numbers");
          xs.push_back(x.get<double>());
        }
        args.push_back({name, xs});
      }
    } else {
      throw RequestError(name + " must be a number, a name, true or false, or a list");
    }
  }
  return args;
}

}  // namespace meshemd::view
