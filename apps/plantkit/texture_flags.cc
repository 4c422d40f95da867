#include "texture_flags.h"

#include "plantkit/data_formats/atomic_file.h"

namespace plantkit {
namespace cli {

void AddTextureFlags(CLI::App& app, TextureFlags* flags) {
  app.add_flag("--no-textures", flags->no_textures,
               "write no images: plain coloured materials, the model as "
               "before textures");
  app.add_option("--texture-size", flags->size,
                 "side of the procedural bark, leaf, petal and fruit images "
                 "[pixels], a power of two")
      ->check(CLI::Range(4, 4096))
      ->capture_default_str();
  app.add_option("--texture-seed", flags->seed,
                 "seed of the procedural textures")
      ->capture_default_str();
}

void ApplyTextureFlags(const TextureFlags& flags,
                       const std::string& output,
                       PlantModelOptions* options) {
  options->textures = !flags.no_textures && FileExtension(output) != "ply";
  options->texture.size = flags.size;
  options->texture.seed = flags.seed;
}

}  // namespace cli
}  // namespace plantkit
