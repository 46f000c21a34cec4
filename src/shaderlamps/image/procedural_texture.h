// Deterministic procedural textures for the built-in objects, so the project runs with no
// data files: "marble", "sandstone", "dome", "minaret", "inlay", "glaze", "plaster",
// "checker". Linear sRGB, 3 channels, tileable in u and v.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "shaderlamps/image/image.h"

namespace shaderlamps {

std::vector<std::string> ProceduralTextureNames();

// std::nullopt for an unknown name. Precondition: size >= 8.
std::optional<ImageF> MakeProceduralTexture(const std::string& name, int size = 256);

}  // namespace shaderlamps
