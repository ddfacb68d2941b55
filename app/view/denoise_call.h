#pragma once
// The viewer's one call into the denoising API (meshemd/denoise/denoise.h), kept here alone so
// that a change of that API touches one function.
#include <string>
#include <vector>

#include "meshemd/mesh.h"

namespace meshemd::view {

// The presets the page offers: "auto" (chosen from the mesh), "cad", "flat", "scan".
std::vector<std::string> denoise_preset_names();

// The hybrid denoising of `mesh` with a preset's parameters (as `meshemd denoise --preset NAME`).
// \throw InvalidInput for an unknown preset.
Mesh denoise_with_preset(const Mesh& mesh, const std::string& preset);

}  // namespace meshemd::view
