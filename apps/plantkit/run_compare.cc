// plantkit compare A B [--json]: two skeletons (any plant file) or a skeleton
// and a QSM cylinder table (TreeQSM text, SimpleForest CSV): total length,
// DBH, volume, tips and branches of each, and node-to-skeleton distances both
// ways (mean, RMSD, 95th percentile).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "cli_util.h"
#include "commands.h"
#include "plantkit/data_formats/atomic_file.h"
#include "plantkit/data_formats/qsm_cylinders.h"
#include "plantkit/reconstruct/read_plant.h"
#include "plantkit/reconstruct/skeleton_metrics.h"

namespace plantkit {
namespace cli {
namespace {

constexpr char kCommand[] = "compare";

struct Side {
  std::string path;
  std::string format;
  PlantGraph graph;
  SkeletonMetrics metrics;
};

// Whether the first line holding anything is 14 to 17 numbers, the width of
// a TreeQSM cylinder row (a digitizer line has 3 or 6).
bool LooksLikeCylinderRows(const std::string& text) {
  size_t pos = 0;
  while (pos < text.size()) {
    const size_t end = std::min(text.find('\n', pos), text.size());
    std::istringstream line(text.substr(pos, end - pos));
    int count = 0;
    std::string field;
    while (line >> field) {
      char* stop = nullptr;
      std::strtod(field.c_str(), &stop);
      if (stop == field.c_str() || *stop != '\0') return false;
      ++count;
    }
    if (count > 0) return count >= 14 && count <= 17;
    pos = end + 1;
  }
  return false;
}

// A cylinder table when the file is .csv, its first line names "radius", it
// parses as TreeQSM rows or its rows are as wide as TreeQSM's (then the
// table's own error is reported); else any plant file.
Status Load(const std::string& path, Side* side) {
  side->path = path;
  const std::string ext = FileExtension(path);
  std::vector<QsmCylinder> cylinders;
  Status status;
  if (ext == "csv" || ext == "txt") {
    std::string text;
    status = ReadFileToString(path, &text);
    if (!status.ok()) return status;
    const std::string head = text.substr(0, text.find('\n'));
    const bool named = head.find("radius") != std::string::npos;
    status = ParseQsmCylinders(text, path, &cylinders);
    if (status.ok() || named || ext == "csv" || LooksLikeCylinderRows(text)) {
      if (!status.ok()) return status;
      status = PlantGraphFromCylinders(cylinders, &side->graph);
      if (!status.ok())
        return Status(status.code(), path + ": " + status.message());
      side->format = "qsm_cylinders";
      side->metrics = ComputeSkeletonMetrics(side->graph);
      // The QSM's own figures: cylinder volumes and the stem cylinder at 1.3 m.
      const QsmFigures f = ComputeQsmFigures(cylinders);
      side->metrics.volume = f.volume;
      side->metrics.has_dbh = f.has_dbh;
      side->metrics.dbh = f.dbh;
      return Status::Ok();
    }
  }
  ReadPlantSummary summary;
  status = ReadPlant(path, ReadPlantOptions(), &side->graph, &summary);
  if (!status.ok()) return status;
  if (side->graph.empty()) return Status::InvalidInput(path + ": no nodes");
  side->format = summary.format;
  side->metrics = ComputeSkeletonMetrics(side->graph);
  return Status::Ok();
}

nlohmann::json MetricsJson(const Side& s) {
  nlohmann::json j;
  j["file"] = s.path;
  j["format"] = s.format;
  j["nodes"] = s.metrics.nodes;
  j["tips"] = s.metrics.tips;
  j["branches"] = s.metrics.branches;
  j["total_length_m"] = s.metrics.total_length;
  j["volume_m3"] = s.metrics.volume;
  if (s.metrics.has_dbh) j["dbh_m"] = s.metrics.dbh;
  return j;
}

nlohmann::json DistanceJson(const NodeDistances& d) {
  return {{"nodes", d.count},
          {"mean_m", d.mean},
          {"rmsd_m", d.rmsd},
          {"p95_m", d.p95},
          {"max_m", d.max}};
}

std::string Ratio(double a, double b) {
  if (!(b != 0)) return "-";
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%+.1f%%", 100.0 * (a / b - 1.0));
  return buf;
}

}  // namespace

int RunCompare(int argc, char** argv) {
  CLI::App app(
      "Compare two skeletons, or a skeleton and a QSM cylinder table (TreeQSM "
      "cylinder text, SimpleForest CSV): total length, DBH, volume, tips and "
      "branches, and node-to-skeleton distances both ways. Differences are "
      "A relative to B (B is the reference).",
      kCommand);
  std::string a_path, b_path;
  bool json = false;
  app.add_option("A", a_path, "skeleton or cylinder table")->required();
  app.add_option("B", b_path, "reference skeleton or cylinder table")
      ->required();
  app.add_flag("--json", json, "print the comparison as JSON");
  int exit_code = kExitOk;
  if (!ParseArgs(app, argc, argv, &exit_code)) return exit_code;
  Side a, b;
  Status status = Load(a_path, &a);
  if (!status.ok()) return Fail(kCommand, status);
  status = Load(b_path, &b);
  if (!status.ok()) return Fail(kCommand, status);
  const NodeDistances ab = NodeToSkeletonDistances(a.graph, b.graph);
  const NodeDistances ba = NodeToSkeletonDistances(b.graph, a.graph);
  if (json) {
    nlohmann::json j;
    j["a"] = MetricsJson(a);
    j["b"] = MetricsJson(b);
    j["a_to_b"] = DistanceJson(ab);
    j["b_to_a"] = DistanceJson(ba);
    nlohmann::json rel;
    rel["total_length"] = a.metrics.total_length / b.metrics.total_length - 1;
    if (b.metrics.volume > 0)
      rel["volume"] = a.metrics.volume / b.metrics.volume - 1;
    if (a.metrics.has_dbh && b.metrics.has_dbh) {
      rel["dbh"] = a.metrics.dbh / b.metrics.dbh - 1;
    }
    if (b.metrics.tips > 0) {
      rel["tips"] = static_cast<double>(a.metrics.tips) / b.metrics.tips - 1;
    }
    j["a_relative_to_b"] = rel;
    std::cout << j.dump() << "\n";
    return kExitOk;
  }
  char line[256];
  std::printf("%-16s %14s %14s %9s\n", "", "A", "B", "A vs B");
  const auto row = [&](const char* name, double x, double y, int digits) {
    std::snprintf(line, sizeof(line), "%-16s %14.*f %14.*f %9s\n", name, digits,
                  x, digits, y, Ratio(x, y).c_str());
    std::cout << line;
  };
  row("total_length_m", a.metrics.total_length, b.metrics.total_length, 3);
  if (a.metrics.has_dbh && b.metrics.has_dbh) {
    row("dbh_m", a.metrics.dbh, b.metrics.dbh, 4);
  } else {
    std::cout << "dbh_m            (below 1.3 m in "
              << (a.metrics.has_dbh ? "B" : "A") << ")\n";
  }
  row("volume_m3", a.metrics.volume, b.metrics.volume, 5);
  row("tips", a.metrics.tips, b.metrics.tips, 0);
  row("branches", a.metrics.branches, b.metrics.branches, 0);
  row("nodes", a.metrics.nodes, b.metrics.nodes, 0);
  std::printf("%-16s %10s %10s %10s %10s\n", "distances [m]", "mean", "rmsd",
              "p95", "max");
  std::printf("%-16s %10.4f %10.4f %10.4f %10.4f\n", "A nodes -> B", ab.mean,
              ab.rmsd, ab.p95, ab.max);
  std::printf("%-16s %10.4f %10.4f %10.4f %10.4f\n", "B nodes -> A", ba.mean,
              ba.rmsd, ba.p95, ba.max);
  return kExitOk;
}

}  // namespace cli
}  // namespace plantkit
