#include "view/denoise_call.h"

#include "meshemd/denoise/auto_preset.h"
#include "meshemd/denoise/denoise.h"

namespace meshemd::view {

std::vector<std::string> denoise_preset_names() { return {"auto", "cad", "flat", "scan"}; }

Mesh denoise_with_preset(const Mesh& mesh, const std::string& preset) {
  if (preset == "auto") {
    // As `meshemd denoise`: the preset chosen from the mesh, its detected features reused.
    const PresetChoice c = choose_preset(mesh);
    return denoise_fpmd(mesh, denoise_preset(c), c.features).mesh;
  }
  return denoise_fpmd(mesh, denoise_preset(parse_denoise_preset(preset))).mesh;
}

}  // namespace meshemd::view
