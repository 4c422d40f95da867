#include "plantkit/pipeline/canopy_model.h"

#include <chrono>
#include <cmath>
#include <sstream>

#include "plantkit/modeling/canopy/leaf_inclination.h"
#include "plantkit/pipeline/law_function.h"

// The maximum-visibility pass lives in its own header; a build without it
// still dresses plants (leaves on flat axes keep their rule's inclination)
// and says so in the result.
#if __has_include("plantkit/modeling/canopy/leaf_visibility.h")
#include "plantkit/modeling/canopy/canopy_scene.h"
#include "plantkit/modeling/canopy/leaf_visibility.h"
#include "plantkit/pipeline/light_analysis.h"
#define PLANTKIT_HAVE_LEAF_VISIBILITY 1
#else
#define PLANTKIT_HAVE_LEAF_VISIBILITY 0
#endif

namespace plantkit {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since)
      .count();
}

std::string Grouped(long long v) {
  std::string s = std::to_string(v < 0 ? -v : v);
  for (int i = static_cast<int>(s.size()) - 3; i > 0; i -= 3) s.insert(i, ",");
  return (v < 0 ? "-" : "") + s;
}

// The season's rules (indices) and template stages.
Status SelectSeason(const CanopySpec& canopy,
                    const std::string& asked,
                    const std::string& source,
                    std::string* season,
                    canopy::PlacementOptions* placement) {
  const std::string name = asked.empty() ? canopy.default_season : asked;
  *season = name;
  if (name.empty()) return Status::Ok();
  const SeasonSpec* s = canopy.FindSeason(name);
  if (!s) {
    std::string known;
    for (const SeasonSpec& k : canopy.seasons)
      known += (known.empty() ? "" : ", ") + k.name;
    return Status::InvalidInput(
        source + ": /seasons: no season '" + name + "' (" +
        (known.empty() ? std::string("the species defines none")
                       : "known: " + known) +
        ")");
  }
  placement->rules.clear();
  for (const std::string& r : s->rules)
    for (size_t i = 0; i < canopy.rules.size(); ++i)
      if (canopy.rules[i].name == r) placement->rules.push_back(int(i));
  // A season without rules (a bare winter without buds) places nothing: -1
  // marks "no rule" since an empty list means every rule.
  if (placement->rules.empty()) placement->rules.push_back(-1);
  placement->stages = s->stages;
  return Status::Ok();
}

Status Laws(const Species& species,
            const std::string& source,
            canopy::PlacementOptions* placement) {
  if (const Law* law = species.FindLaw(kLeafInclinationLaw)) {
    const std::string where = source + ": /laws/" + kLeafInclinationLaw;
    if (law->y_unit != "rad")
      return Status::InvalidInput(where + "/y_unit: '" + law->file_y_unit +
                                  "' is not an angle (deg or rad)");
    std::function<double(double)> f;
    Status s = LawFunction(*law, where, &f);
    if (!s.ok()) return s;
    placement->leaf_inclination = [f](int rank) {
      const double li = f(static_cast<double>(rank));
      return std::max(-90.0 * kDeg, std::min(90.0 * kDeg, li));
    };
  }
  for (const OrganRule& rule : species.canopy.rules) {
    if (rule.size_law.empty() || placement->size_laws.count(rule.size_law))
      continue;
    const Law* law = species.FindLaw(rule.size_law);
    if (!law) continue;  // PlaceOrgans names the rule's field
    const std::string where = source + ": /laws/" + rule.size_law;
    if (law->y_unit != "m")
      return Status::InvalidInput(where + "/y_unit: '" + law->file_y_unit +
                                  "' is not a length (organ sizes)");
    std::function<double(double)> f;
    Status s = LawFunction(*law, where, &f);
    if (!s.ok()) return s;
    placement->size_laws[rule.size_law] = [f](int rank) {
      return f(static_cast<double>(rank));
    };
  }
  return Status::Ok();
}

// Leaves on flat axes turned toward open sky; every leaf occludes. Each
// leaf is the mesh that will be drawn (petiole included) seen from its area
// centroid, what `plantkit light` reads back from the written model, so a
// recount with the same skeleton gives the same total.
void OrientForVisibility(const CanopySpec& spec,
                         const PlantGraph& plant,
                         const CanopyOptions& options,
                         CanopyResult* r) {
  std::vector<int> leaf_organs;
  for (size_t i = 0; i < r->organs.size(); ++i)
    if (r->organs[i].organ == "leaf") leaf_organs.push_back(int(i));
  r->leaves.clear();
  for (int i : leaf_organs) {
    CanopyLeafRecord rec;
    rec.organ = i;
    rec.by_law = r->organs[i].by_law;
    r->leaves.push_back(rec);
  }
  if (!options.optimize) {
    r->visibility_note = "not asked (--no-optimize)";
    return;
  }
  if (r->placement.leaves_to_optimize == 0) {
    r->visibility_note = "no leaf on an axis at 45 deg or less";
    return;
  }
#if PLANTKIT_HAVE_LEAF_VISIBILITY
  using namespace canopy;
  // Each leaf's blade at its own size (the pass knows no scale).
  std::vector<TriangleMesh> shapes(leaf_organs.size());
  std::vector<VisibilityLeaf> leaves(leaf_organs.size());
  for (size_t k = 0; k < leaf_organs.size(); ++k) {
    const PlacedOrgan& o = r->organs[leaf_organs[k]];
    const OrganRule& rule = spec.rules[o.rule];
    for (const OrganPart& part : TemplatePartsWithPetiole(
             r->templates[o.templ], rule.petiole_length_ratio,
             rule.petiole_radius_ratio))
      shapes[k].Append(part.mesh);
    for (Eigen::Vector3f& p : shapes[k].positions)
      p = p.cwiseProduct(o.scale.cast<float>());
    leaves[k].shape = &shapes[k];
    leaves[k].insertion = o.insertion;
    leaves[k].orientation = o.orientation;
    leaves[k].centre_local = LeafAreaCentroid(shapes[k]);
    leaves[k].optimize = o.optimize;
  }
  std::vector<Eigen::Vector3d> skeleton;
  for (int i = 0; i < plant.size(); ++i)
    skeleton.push_back(plant.node(i).position);
  LeafVisibilityOptions vo;
  vo.hemisphere_subdivisions = options.hemisphere_subdivisions;
  if (!options.visibility_engine.empty())
    FromString(options.visibility_engine, &vo.engine);  // checked by IsValid
  LeafVisibilitySummary vs;
  const Status refused = OptimizeLeafVisibility(skeleton, vo, &leaves, &vs);
  if (!refused.ok()) {
    // Poses and shapes come from the placement; a refusal is a defect here,
    // reported rather than failing the command.
    r->visibility_note = "refused: " + refused.message();
    return;
  }
  r->visibility_run = true;
  r->visibility_before = vs.total_before;
  r->visibility_after = vs.total_after;
  for (size_t k = 0; k < leaf_organs.size(); ++k) {
    PlacedOrgan& o = r->organs[leaf_organs[k]];
    CanopyLeafRecord& rec = r->leaves[k];
    if (k < vs.before.size()) rec.visibility_before = vs.before[k];
    if (k < vs.after.size()) rec.visibility_after = vs.after[k];
    if (!o.optimize) continue;
    o.orientation = leaves[k].orientation.normalized();
    o.inclination_deg =
        canopy::InclinationToGround(o.orientation * Eigen::Vector3d::UnitX()) /
        kDeg;
    rec.optimized = true;
  }
#else
  (void)spec;
  (void)plant;
  r->visibility_note =
      "the maximum-visibility pass is not in this build; leaves on flat "
      "axes keep their rule's inclination";
#endif
}

}  // namespace

bool CanopyOptions::IsValid(std::string* error) const {
  if (!plant.IsValid(error)) return false;
  if (hemisphere_subdivisions < 0 || hemisphere_subdivisions > 6) {
    *error =
        "hemisphere_subdivisions = " + std::to_string(hemisphere_subdivisions) +
        " (must be in [0, 6])";
    return false;
  }
  if (max_organs < 0) {
    *error = "max_organs = " + std::to_string(max_organs) + " (must be >= 0)";
    return false;
  }
#if PLANTKIT_HAVE_LEAF_VISIBILITY
  RayEngine engine;
  if (!visibility_engine.empty() && !FromString(visibility_engine, &engine)) {
    *error = "visibility_engine = '" + visibility_engine +
             "' (must be embree or cgal_aabb)";
    return false;
  }
#endif
  return true;
}

std::string CanopyResult::BriefReport() const {
  std::ostringstream o;
  long total = 0;
  for (const auto& [k, v] : counts) total += v;
  o << (season.empty() ? std::string("all rules") : season) << ": "
    << Grouped(total) << " organs";
  if (!counts.empty()) {
    o << " (";
    bool first = true;
    for (const auto& [k, v] : counts) {
      o << (first ? "" : ", ") << k << " " << Grouped(v);
      first = false;
    }
    o << ")";
  }
  o << " on " << placement.axes_carrying << " axes; " << placement.leaves_by_law
    << " leaves by the inclination law, " << placement.leaves_to_optimize
    << " on flat axes";
  if (visibility_run)
    o << " (visibility " << Grouped(visibility_before) << " -> "
      << Grouped(visibility_after) << ")";
  else if (!visibility_note.empty())
    o << " (visibility pass: " << visibility_note << ")";
  o << "; " << scene.pool_meshes << " organ meshes, "
    << Grouped(scene.stored_triangles) << " stored / "
    << Grouped(scene.expanded_triangles) << " drawn organ triangles";
  return o.str();
}

Status BuildCanopy(const PlantGraph& plant,
                   const Species& species,
                   const CanopyOptions& options,
                   CanopyResult* result) {
  std::string error;
  if (!options.IsValid(&error))
    return Status::InvalidInput("invalid canopy parameter: " + error);
  const std::string& source = options.species_source;
  CanopyResult r;
  // Cheap checks first: season, laws and templates before the branch mesh.
  canopy::PlacementOptions placement;
  placement.seed = options.seed;
  placement.max_organs = options.max_organs;
  Status s = SelectSeason(species.canopy, options.season, source, &r.season,
                          &placement);
  if (!s.ok()) return s;
  s = Laws(species, source, &placement);
  if (!s.ok()) return s;
  s = canopy::BuildOrganTemplates(species.canopy, source, &r.templates);
  if (!s.ok()) return s;

  s = BuildPlantModel(plant, species, options.plant, &r.model, &r.plant);
  if (!s.ok()) return s;

  const auto t0 = std::chrono::steady_clock::now();
  if (!(placement.rules.size() == 1 && placement.rules[0] == -1)) {
    s = canopy::PlaceOrgans(r.model.plant, species.canopy, r.templates,
                            placement, source, &r.organs, &r.placement);
    if (!s.ok()) return s;
  }
  r.placement_seconds = Seconds(t0);
  r.counts = r.placement.organs;

  const auto t1 = std::chrono::steady_clock::now();
  OrientForVisibility(species.canopy, r.model.plant, options, &r);
  r.visibility_seconds = Seconds(t1);

  s = canopy::AddOrgansToScene(species.canopy, r.templates, r.organs,
                               &r.model.scene, &r.scene);
  if (!s.ok()) return s;
  if (options.plant.textures) {
    s = texture::AddSceneTextures(species, r.templates, source,
                                  options.plant.texture, &r.model.scene,
                                  &r.textures);
    if (!s.ok()) return s;
  }
  if (!r.season.empty()) r.model.scene.metadata["season"] = r.season;
  *result = std::move(r);
  return Status::Ok();
}

}  // namespace plantkit
