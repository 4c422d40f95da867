// plantkit textures: the images a species' plants are drawn with, as files.
#include <CLI/CLI.hpp>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "cli_util.h"
#include "commands.h"
#include "plantkit/data_formats/atomic_file.h"
#include "plantkit/modeling/texture/scene_textures.h"

namespace plantkit {
namespace cli {
namespace {
constexpr char kCommand[] = "textures";
}  // namespace

int RunTextures(int argc, char** argv) {
  CLI::App app(
      "Write the bark, leaf, petal and fruit images of a species as PNG "
      "files (DIR/bark_<branch type>.png, DIR/organ_<template>.png): its "
      "own image files where the species names them, else the built-in "
      "procedural textures, seeded. Paint over them and name them in the "
      "species file (branch type or organ template \"texture\").",
      kCommand);
  std::string species_name = "apple", out_dir;
  texture::SceneTextureOptions options;
  app.add_option("--species", species_name,
                 "bundled species name (apple) or a species JSON")
      ->capture_default_str();
  app.add_option("-o,--output", out_dir, "output directory (created)")
      ->required();
  app.add_option("--texture-size", options.size,
                 "side of the procedural images [pixels], a power of two")
      ->capture_default_str();
  app.add_option("--texture-seed", options.seed,
                 "seed of the procedural textures")
      ->capture_default_str();
  bool procedural = false;
  app.add_flag("--procedural", procedural,
               "draw the built-in images even where the species names files "
               "(how the bundled apple's were made)");
  int exit_code = kExitOk;
  if (!ParseArgs(app, argc, argv, &exit_code)) return exit_code;

  Species species;
  std::string source;
  Status s = LoadSpecies(species_name, &species, &source);
  if (!s.ok()) return Fail(kCommand, s);
  if (procedural) {
    for (BranchTypeProperties& p : species.branch_types) p.texture.clear();
    for (OrganTemplateSpec& t : species.canopy.templates) t.texture.clear();
  }
  std::vector<SceneTexture> textures;
  texture::SceneTextureSummary summary;
  s = texture::SpeciesTextures(species, source, options, &textures, &summary);
  if (!s.ok()) return Fail(kCommand, s);
  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  if (ec)
    return Fail(kCommand,
                Status::IoError(out_dir + ": cannot create directory (" +
                                ec.message() + ")"));
  for (const SceneTexture& t : textures) {
    const std::string path = out_dir + "/" + t.name +
                             (t.mime_type == "image/jpeg" ? ".jpg" : ".png");
    s = WriteFileAtomically(
        path,
        [&](std::ostream& out) {
          out << t.data;
          return Status::Ok();
        },
        /*binary=*/true);
    if (!s.ok()) return Fail(kCommand, s);
    std::cout << path << "  " << t.width << " x " << t.height << "\n";
  }
  std::cerr << source << ": " << summary.BriefReport() << "\n";
  return kExitOk;
}

}  // namespace cli
}  // namespace plantkit
