#pragma once
// The viewer's request bodies (JSON), checked before any work: a body that is not what the
// endpoint takes is refused with a one-line RequestError and changes nothing.
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "meshemd/operations/parameters.h"

namespace meshemd::view {

// A request the session refuses (HTTP 400): the message is one line naming the field.
class RequestError : public std::runtime_error {
 public:
  explicit RequestError(const std::string& what) : std::runtime_error(what) {}
};

// POST /api/filter: {"gains": [g1..gK], "laplacian_target": "delta"|"paper",
//                    "region": {"vertices": [...], "blend_width": W, "outside_gains": [...]}}
// as the filter parameters of meshemd/operations/filter.h (gains, laplacian_target, region_vertices,
// blend_width, outside_gains), which the library checks: the gain count, ranges, vertex ids.
// \throw RequestError for a body that is not JSON, wrong types or unknown keys.
Arguments parse_filter_request(const std::string& body);

// POST /api/denoise: {"preset": "scan", "noise": "none", ...}: any parameters of meshemd
// denoise by name (meshemd/operations/denoise.h), which the library checks. \throw
// RequestError for a body that is not a JSON object of numbers, names, booleans and lists.
Arguments parse_denoise_request(const std::string& body);

}  // namespace meshemd::view
