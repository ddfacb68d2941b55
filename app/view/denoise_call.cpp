#include "view/denoise_call.h"

#include "meshemd/denoise/denoise.h"

namespace meshemd::view {

std::vector<std::string> denoise_preset_names() { return {"cad", "flat", "scan"}; }

Mesh denoise_with_preset(const Mesh& mesh, const std::string& preset) {
  return denoise_fpmd(mesh, denoise_preset(parse_denoise_preset(preset))).mesh;
}

}  // namespace meshemd::view
