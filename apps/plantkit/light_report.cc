#include "light_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "plantkit/data_formats/atomic_file.h"
#include "plantkit/data_formats/scene_io.h"
#include "plantkit/data_formats/species.h"
#include "plantkit/pipeline/canopy_model.h"

namespace plantkit {
namespace cli {
namespace {

std::string Escape(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string Num(double value, int digits) {
  char text[64];
  std::snprintf(text, sizeof(text), "%.*f", digits, value);
  return text;
}

nlohmann::json FiguresJson(const LightFigures& f) {
  nlohmann::json j;
  j["total_leaf_area_m2"] = f.total_leaf_area;
  j["mean_star"] = f.mean_star;
  j["mean_projected_ratio"] = f.mean_projected_ratio;
  j["cell_size_m"] = f.cell_size;
  j["rays"] = f.rays_cast;
  j["seconds"] = f.seconds;
  nlohmann::json dirs = nlohmann::json::array();
  for (const DirectionLightFigures& d : f.directions) {
    dirs.push_back({{"elevation_deg", d.sky.elevation_deg},
                    {"azimuth_deg", d.sky.azimuth_deg},
                    {"weight", d.sky.weight},
                    {"star", d.star},
                    {"silhouette_area_m2", d.silhouette_area},
                    {"projected_area_m2", d.projected_area},
                    {"grid", {d.grid_u, d.grid_v}}});
  }
  j["directions"] = dirs;
  return j;
}

// A scatter plot in SVG: x, y in data units mapped to a w x h box.
struct Plot {
  double x0, x1, y0, y1;
  int w = 420, h = 300, margin = 44;
  std::ostringstream svg;
  double X(double x) const {
    return margin + (x - x0) / (x1 - x0) * (w - 2 * margin);
  }
  double Y(double y) const {
    return h - margin - (y - y0) / (y1 - y0) * (h - 2 * margin);
  }
  void Begin(const std::string& title,
             const std::string& x_label,
             const std::string& y_label) {
    svg << "<svg xmlns='http://www.w3.org/2000/svg' width='" << w
        << "' height='" << h << "' font-family='sans-serif' font-size='11'>"
        << "<rect x='" << margin << "' y='" << margin << "' width='"
        << w - 2 * margin << "' height='" << h - 2 * margin
        << "' fill='none' stroke='#888'/>"
        << "<text x='" << w / 2 << "' y='16' text-anchor='middle' "
        << "font-size='13'>" << Escape(title) << "</text>"
        << "<text x='" << w / 2 << "' y='" << h - 8 << "' text-anchor='middle'>"
        << Escape(x_label) << "</text>"
        << "<text x='12' y='" << h / 2 << "' text-anchor='middle' "
        << "transform='rotate(-90 12 " << h / 2 << ")'>" << Escape(y_label)
        << "</text>";
    for (int k = 0; k <= 4; ++k) {
      const double x = x0 + (x1 - x0) * k / 4, y = y0 + (y1 - y0) * k / 4;
      svg << "<text x='" << X(x) << "' y='" << h - margin + 14
          << "' text-anchor='middle'>" << Num(x, x1 - x0 < 5 ? 2 : 0)
          << "</text><text x='" << margin - 4 << "' y='" << Y(y) + 4
          << "' text-anchor='end'>" << Num(y, y1 - y0 < 5 ? 2 : 0) << "</text>";
    }
  }
  void Dot(double x, double y, const char* colour, double r = 3) {
    svg << "<circle cx='" << X(x) << "' cy='" << Y(y) << "' r='" << r
        << "' fill='" << colour << "' fill-opacity='0.7'/>";
  }
  void Line(double xa, double ya, double xb, double yb, const char* colour) {
    svg << "<line x1='" << X(xa) << "' y1='" << Y(ya) << "' x2='" << X(xb)
        << "' y2='" << Y(yb) << "' stroke='" << colour
        << "' stroke-dasharray='4 3'/>";
  }
  std::string End() {
    svg << "</svg>";
    return svg.str();
  }
};

}  // namespace

void AddSkeletonInputOptions(CLI::App& app, SkeletonInput* input) {
  app.add_option("--species", input->species,
                 "SKELETON: bundled species name (apple) or a species JSON")
      ->capture_default_str();
  app.add_option("--season", input->season,
                 "SKELETON: season to dress [default: the species' "
                 "default_season]");
  app.add_option("--seed", input->seed, "SKELETON: placement seed")
      ->capture_default_str();
  AddSketchOptions(app, &input->read, &input->sketch);
}

Status LoadLightInput(const std::string& path,
                      const SkeletonInput& flags,
                      LightInput* input) {
  const std::string ext = FileExtension(path);
  if (ext == "glb" || ext == "gltf") {
    input->kind = "model";
    return ReadScene(path, &input->scene);
  }
  input->kind = "skeleton";
  Species species;
  std::string source;
  Status status = LoadSpecies(flags.species, &species, &source);
  if (!status.ok()) return status;
  CanopyOptions options;
  options.species_source = source;
  status = PlantModelOptionsFromSpecies(species, source, &options.plant);
  if (!status.ok()) return status;
  options.season = flags.season;
  options.seed = flags.seed;
  options.optimize = false;  // this command runs the pass, to report both
  ReadPlantOptions read = flags.read;
  status = FinishSketchOptions(flags.sketch, &read, &species);
  if (!status.ok()) return status;
  PlantGraph plant;
  ReadPlantSummary summary;
  status = ReadPlant(path, read, &plant, &summary);
  if (!status.ok()) return status;
  CanopyResult result;
  status = BuildCanopy(plant, species, options, &result);
  if (!status.ok()) {
    if (status.message().rfind(path, 0) == 0) return status;
    return Status(status.code(), path + ": " + status.message());
  }
  input->scene = std::move(result.model.scene);
  input->species = species.name;
  input->season = result.season;
  const PlantGraph& graph = result.model.plant;
  for (int k = 0; k < graph.size(); ++k) {
    input->skeleton_points.push_back(graph.node(k).position);
  }
  return Status::Ok();
}

nlohmann::json LightReportJson(const std::string& path,
                               const LightInput& input,
                               const LightAnalysis& analysis,
                               const LightAnalysisOptions& options) {
  const LeafVisibilitySummary& v = analysis.visibility;
  nlohmann::json j;
  j["input"] = path;
  j["kind"] = input.kind;
  if (input.kind == "skeleton") {
    j["species"] = input.species;
    j["season"] = input.season;
  }
  j["leaves"] = analysis.leaves.size();
  j["optimize"] = options.optimize;
  j["visibility"] = {
      {"hemisphere_triangles", v.hemisphere_triangles},
      {"hemisphere_subdivisions", options.visibility.hemisphere_subdivisions},
      {"hemisphere_radius_m", v.hemisphere_radius},
      {"enclosing_circle_radius_m", v.enclosing_circle_radius},
      {"hemisphere_radius_enlarged", v.hemisphere_radius_enlarged},
      {"engine", ToString(v.engine)},
      {"leaves_optimized", v.leaves_optimized},
      {"leaves_moved", v.leaves_moved},
      {"passes", v.passes},
      {"segments", v.segments_tested},
      {"total_before", v.total_before},
      {"total_after", v.total_after},
      {"seconds", v.seconds}};
  j["star"] = {{"sky", "turtle46 (den Dulk 1989)"},
               {"weighting", ToString(options.figures.weighting)},
               {"before", FiguresJson(analysis.before)},
               {"after", FiguresJson(analysis.after)}};
  nlohmann::json per_leaf = nlohmann::json::array();
  for (size_t i = 0; i < analysis.leaves.size(); ++i) {
    const SceneLeaf& leaf = analysis.leaves[i];
    nlohmann::json l = {{"node", leaf.name},
                        {"area_m2", analysis.before.leaf_area[i]},
                        {"optimized", options.optimize && leaf.optimize},
                        {"visibility_before", v.before[i]},
                        {"visibility_after", v.after[i]},
                        {"star_before", analysis.before.leaf_star[i]},
                        {"star_after", analysis.after.leaf_star[i]}};
    if (leaf.axis >= 0) l["axis"] = leaf.axis;
    if (leaf.rank >= 0) l["rank"] = leaf.rank;
    per_leaf.push_back(l);
  }
  j["per_leaf"] = per_leaf;
  return j;
}

std::string LightReportHtml(const std::string& path,
                            const LightAnalysis& analysis) {
  const LeafVisibilitySummary& v = analysis.visibility;
  std::ostringstream html;
  html << "<!DOCTYPE html>\n<html><head><meta charset='utf-8'><title>plantkit "
          "light: "
       << Escape(path)
       << "</title><style>body{font-family:sans-serif;margin:24px}"
          "table{border-collapse:collapse}td,th{border:1px solid #ccc;"
          "padding:3px 8px;text-align:right}th{background:#eee}"
          ".plots{display:flex;flex-wrap:wrap;gap:16px}</style></head><body>\n"
       << "<h1>Light figures</h1><p>" << Escape(path) << ": "
       << analysis.leaves.size() << " leaves, " << v.leaves_optimized
       << " on axes at 45&deg; or less (" << v.leaves_moved
       << " turned). Visibility: segments from each leaf centre to the "
       << v.hemisphere_triangles << " triangles of a hemisphere of radius "
       << Num(v.hemisphere_radius, 2)
       << " m meeting no other leaf. STAR: displayed / total leaf area over "
          "den Dulk's 46-direction turtle sky.</p>\n"
       << "<table><tr><th></th><th>before</th><th>after</th></tr>"
       << "<tr><td>total visibility</td><td>" << v.total_before << "</td><td>"
       << v.total_after << "</td></tr><tr><td>mean visibility per leaf (of "
       << v.hemisphere_triangles << ")</td><td>"
       << Num(static_cast<double>(v.total_before) /
                  std::max<size_t>(1, analysis.leaves.size()),
              2)
       << "</td><td>"
       << Num(static_cast<double>(v.total_after) /
                  std::max<size_t>(1, analysis.leaves.size()),
              2)
       << "</td></tr><tr><td>STAR (sky mean)</td><td>"
       << Num(analysis.before.mean_star, 4) << "</td><td>"
       << Num(analysis.after.mean_star, 4)
       << "</td></tr><tr><td>projected / total area</td><td>"
       << Num(analysis.before.mean_projected_ratio, 4) << "</td><td>"
       << Num(analysis.after.mean_projected_ratio, 4)
       << "</td></tr><tr><td>total leaf area (m&sup2;)</td><td>"
       << Num(analysis.before.total_leaf_area, 4) << "</td><td>"
       << Num(analysis.after.total_leaf_area, 4) << "</td></tr></table>\n"
       << "<div class='plots'>";
  Plot star{0, 90, 0, 1};
  star.Begin("STAR by sky direction", "elevation (deg)", "STAR");
  for (const DirectionLightFigures& d : analysis.before.directions) {
    star.Dot(d.sky.elevation_deg, d.star, "#999");
  }
  for (const DirectionLightFigures& d : analysis.after.directions) {
    star.Dot(d.sky.elevation_deg + 0.8, d.star, "#2a8a2a");
  }
  html << star.End();
  const double top = std::max(1, v.hemisphere_triangles);
  Plot leaves{0, top, 0, top};
  leaves.Begin("Visibility per leaf", "before", "after");
  leaves.Line(0, 0, top, top, "#888");
  for (size_t i = 0; i < v.before.size(); ++i) {
    leaves.Dot(v.before[i], v.after[i], "#2a5aa8", 2);
  }
  html << leaves.End()
       << "</div><p>Grey: before, green: after the visibility pass. Right: "
          "each dot a leaf (above the diagonal: it sees more sky).</p>"
          "</body></html>\n";
  return html.str();
}

}  // namespace cli
}  // namespace plantkit
