#include "plantkit/pipeline/plant_model.h"

#include <sstream>

#include "plantkit/data_formats/enum_names.h"
#include "plantkit/pipeline/law_function.h"

namespace plantkit {

namespace {
constexpr EnumName<PlantModelStage> kPlantModelStageNames[] = {
    {PlantModelStage::kSegmentation, "segmentation"},
    {PlantModelStage::kRadii, "radii"},
    {PlantModelStage::kBranchMesh, "branch_mesh"}};
constexpr EnumName<RadiiMode> kRadiiModeNames[] = {{RadiiMode::kKeep, "keep"},
                                                   {RadiiMode::kPipe, "pipe"}};
}  // namespace

const char* ToString(PlantModelStage stage) {
  return NameOf(kPlantModelStageNames, stage);
}

const char* ToString(RadiiMode mode) {
  return NameOf(kRadiiModeNames, mode, "keep");
}

bool FromString(const std::string& name, RadiiMode* mode) {
  return ValueOf(kRadiiModeNames, name, mode);
}

bool PlantModelOptions::IsValid(std::string* error) const {
  std::string why;
  if (segment && !segmentation.IsValid(&why)) {
    if (error) *error = "segmentation." + why;
    return false;
  }
  if (!pipe.IsValid(&why)) {
    if (error) *error = "pipe." + why;
    return false;
  }
  if (!mesh.IsValid(&why)) {
    if (error) *error = "mesh." + why;
    return false;
  }
  if (textures && !texture.IsValid(&why)) {
    if (error) *error = "texture." + why;
    return false;
  }
  return true;
}

Status SetInternodeLawFromSpecies(const Species& species,
                                  const std::string& source,
                                  PlantModelOptions* options) {
  const Law* law = species.FindLaw(kInternodeLengthLaw);
  const Species seed = law ? Species() : DefaultAppleSpecies();
  if (!law) law = seed.FindLaw(kInternodeLengthLaw);
  return InternodeLengthFunction(*law,
                                 source + ": /laws/" + kInternodeLengthLaw,
                                 &options->segmentation.law);
}

namespace {

// The "segmentation" section over the options' defaults.
Status SegmentationFromSpecies(const Species& species,
                               const std::string& source,
                               PlantModelOptions* o) {
  const SegmentationParameters& g = species.segmentation;
  InternodeSegmentationOptions& s = o->segmentation;
  if (g.mode) {
    o->segment = *g.mode != "none";
    if (o->segment) FromString(*g.mode, &s.mode);
  }
  if (g.internode_length) s.internode_length = *g.internode_length;
  if (g.internode_count) s.internode_count = *g.internode_count;
  if (g.max_internodes_per_axis)
    s.max_internodes_per_axis = *g.max_internodes_per_axis;
  if (g.variation_percent) s.variation_percent = *g.variation_percent;
  if (g.seed) s.seed = *g.seed;
  if (g.keep_branch_nodes) s.keep_branch_nodes = *g.keep_branch_nodes;
  // The law is set whenever it is usable, so a flag that turns allometric
  // segmentation on later still uses the species' law; an unusable law is an
  // error only when this species asks for it.
  const bool needed = o->segment && s.mode == SegmentationMode::kAllometric;
  if (!needed && !species.FindLaw(kInternodeLengthLaw)) return Status::Ok();
  const Status st = SetInternodeLawFromSpecies(species, source, o);
  return needed ? st : Status::Ok();
}

// The "meshing" section (ranges were checked when the file was read).
void MeshingFromSpecies(const Species& species, PlantModelOptions* o) {
  const MeshingParameters& m = species.meshing;
  BranchMeshOptions& b = o->mesh;
  if (m.posture) FromString(*m.posture, &b.posture);
  if (m.vertical_division) b.vertical_division = *m.vertical_division;
  if (m.horizon_division) b.horizon_division = *m.horizon_division;
  if (m.convex_ratio) b.convex_ratio = *m.convex_ratio;
  if (m.tip) FromString(*m.tip, &b.tip);
  if (m.tip_cut_angle_deg) b.tip_cut_angle_deg = *m.tip_cut_angle_deg;
  if (m.cap_trunk_base) b.cap_trunk_base = *m.cap_trunk_base;
  if (m.cap_branch_bases) b.cap_branch_bases = *m.cap_branch_bases;
  if (m.merged) b.merged = *m.merged;
  if (m.texture_coordinates) b.texture_coordinates = *m.texture_coordinates;
  if (m.fill_missing_radii) b.fill_missing_radii = *m.fill_missing_radii;
  if (m.radii) FromString(*m.radii, &o->radii);
  if (m.taper) o->pipe.taper = *m.taper;
}

}  // namespace

Status PlantModelOptionsFromSpecies(const Species& species,
                                    const std::string& source,
                                    PlantModelOptions* options) {
  PlantModelOptions out = *options;
  out.species_source = source;
  out.pipe = PipeModelOptions::FromSpecies(species);
  out.pipe.taper = options->pipe.taper;
  MeshingFromSpecies(species, &out);
  Status s = SegmentationFromSpecies(species, source, &out);
  if (!s.ok()) return s;
  std::string error;
  if (!out.IsValid(&error)) return Status::InvalidInput(source + ": " + error);
  *options = std::move(out);
  return Status::Ok();
}

std::string PlantModelSummary::BriefReport() const {
  std::ostringstream o;
  if (segmented) o << segmentation.BriefReport() << "; ";
  o << radii.num_assigned << " radii from the pipe model; "
    << mesh.BriefReport();
  if (textures.materials > 0) o << "; " << textures.BriefReport();
  return o.str();
}

namespace {

// Maps a stage's own fraction into the overall one.
struct ProgressSpan {
  const PlantModelOptions& options;
  bool Report(PlantModelStage stage, double fraction) const {
    if (!options.progress) return true;
    double begin = 0.0, end = 0.1;
    if (stage == PlantModelStage::kRadii) begin = 0.1, end = 0.15;
    if (stage == PlantModelStage::kBranchMesh) begin = 0.15, end = 1.0;
    return options.progress(stage, begin + (end - begin) * fraction);
  }
};

Status Cancelled() { return Status::Unavailable("cancelled"); }

Status SegmentStage(const PlantGraph& input,
                    const PlantModelOptions& options,
                    PlantGraph* out,
                    PlantModelSummary* summary) {
  if (!options.segment) {
    *out = input;
    return Status::Ok();
  }
  summary->segmented = true;
  return SegmentInternodes(input, options.segmentation, out,
                           &summary->segmentation);
}

// Pipe-model radii where the plant has none (or everywhere with kPipe). With
// fill_missing_radii off and kKeep the mesh reports a node without radius.
Status RadiiStage(const PlantModelOptions& options,
                  const std::string& species_name,
                  PlantGraph* plant,
                  PlantModelSummary* summary) {
  if (options.radii == RadiiMode::kKeep && !options.mesh.fill_missing_radii)
    return Status::Ok();
  // The plant's own measured radii first: tip radii estimated from them,
  // laterals never thicker than their bearer (modeling/plant_radii.h).
  PlantRadiiOptions radii;
  radii.pipe = options.pipe;
  radii.pipe.keep_measured_radii = options.radii == RadiiMode::kKeep;
  radii.species_name = species_name;
  const auto sp = plant->node(0).features.find("species");
  if (sp != plant->node(0).features.end()) radii.plant_species = sp->second;
  const Status s =
      AssignPlantRadii(*plant, radii, plant, &summary->plant_radii);
  if (!s.ok()) return s;
  summary->radii = summary->plant_radii.pipe;
  return Status::Ok();
}

Status MeshStage(const PlantGraph& plant,
                 const Species& species,
                 const PlantModelOptions& options,
                 const ProgressSpan& progress,
                 Scene* scene,
                 PlantModelSummary* summary) {
  BranchMeshOptions mesh = options.mesh;
  mesh.progress = nullptr;
  if (options.progress) {
    mesh.progress = [&progress](double f) {
      return progress.Report(PlantModelStage::kBranchMesh, f);
    };
  }
  Status s = BuildBranchMesh(plant, species, mesh, scene, &summary->mesh);
  if (!s.ok()) return s;
  if (summary->mesh.cancelled) return Cancelled();
  if (summary->mesh.num_triangles == 0)
    return Status::InvalidInput("no internode to mesh (" +
                                std::to_string(plant.size()) +
                                " node(s), all axes without length)");
  return Status::Ok();
}

}  // namespace

Status BuildPlantModel(const PlantGraph& input,
                       const Species& species,
                       const PlantModelOptions& options,
                       PlantModel* model,
                       PlantModelSummary* summary) {
  PlantModelSummary local;
  PlantModelSummary& sum = summary ? *summary : local;
  sum = PlantModelSummary();
  std::string error;
  if (!options.IsValid(&error))
    return Status::InvalidInput("plant model options: " + error);
  if (input.empty()) return Status::InvalidInput("the plant has no node");
  if (!input.IsValid(&error)) return Status::InvalidInput("plant: " + error);
  const ProgressSpan progress{options};

  PlantModel out;
  if (!progress.Report(PlantModelStage::kSegmentation, 0.0)) return Cancelled();
  Status s = SegmentStage(input, options, &out.plant, &sum);
  if (!s.ok()) return s;
  if (!progress.Report(PlantModelStage::kRadii, 0.0)) return Cancelled();
  s = RadiiStage(options, species.name, &out.plant, &sum);
  if (!s.ok()) return s;
  s = MeshStage(out.plant, species, options, progress, &out.scene, &sum);
  if (!s.ok()) return s;
  if (options.textures) {
    s = texture::AddSceneTextures(species, {}, options.species_source,
                                  options.texture, &out.scene, &sum.textures);
    if (!s.ok()) return s;
  }
  *model = std::move(out);
  return Status::Ok();
}

}  // namespace plantkit
