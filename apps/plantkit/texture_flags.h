#ifndef PLANTKIT_APPS_PLANTKIT_TEXTURE_FLAGS_H_
#define PLANTKIT_APPS_PLANTKIT_TEXTURE_FLAGS_H_

// --no-textures / --texture-size / --texture-seed, shared by the commands
// that write plant models (mesh, canopy).

#include <CLI/CLI.hpp>
#include <cstdint>
#include <string>

#include "plantkit/pipeline/plant_model.h"

namespace plantkit {
namespace cli {

struct TextureFlags {
  bool no_textures = false;
  int size = texture::SceneTextureOptions().size;
  std::uint64_t seed = texture::SceneTextureOptions().seed;
};

void AddTextureFlags(CLI::App& app, TextureFlags* flags);

/// Textures on unless --no-textures or the output cannot carry images (.ply).
void ApplyTextureFlags(const TextureFlags& flags,
                       const std::string& output,
                       PlantModelOptions* options);

}  // namespace cli
}  // namespace plantkit

#endif  // PLANTKIT_APPS_PLANTKIT_TEXTURE_FLAGS_H_
