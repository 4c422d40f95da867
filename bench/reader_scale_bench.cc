// Scale run of every reader (and the writers that feed them): parse time at
// 10^4, 10^5 and 10^6 elements and the growth exponent
//   k = log(t(10^6) / t(10^4)) / log(100),
// 1 for a linear reader. The hostile-input review found quadratic scans (MTG
// comments holding "unit", CSV headers of many columns) and an MTG writer whose
// output grew as nodes x branch order; this table keeps them linear. A row is
// marked FAIL above k = 1.15. Usage: reader_scale_bench [--quick] [--only
// TEXT] (--only runs the readers whose name contains TEXT; --quick
// stops at 10^5).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "plantkit/data_formats/csv_table.h"
#include "plantkit/data_formats/digitizer_text.h"
#include "plantkit/data_formats/mtg.h"
#include "plantkit/data_formats/plant_graph_json.h"
#include "plantkit/data_formats/ply_skeleton.h"
#include "plantkit/data_formats/point_cloud_io.h"
#include "plantkit/data_formats/scene_io.h"
#include "plantkit/reconstruct/plant_from_mtg.h"

namespace plantkit {
namespace {

// A random plant of n nodes: mostly successors, a branch every few nodes,
// branch orders up to a few dozen.
PlantGraph RandomPlant(int n, unsigned seed) {
  std::mt19937 rng(seed);
  PlantGraph g;
  g.AddRoot({0, 0, 0}, 0.02);
  std::vector<int> tips = {0};
  std::vector<bool> has_successor(1, false);
  for (int i = 1; i < n; ++i) {
    int parent;
    EdgeType edge;
    if (i == 1 || rng() % 8 != 0) {
      // Extend a random open tip.
      const size_t t = rng() % tips.size();
      parent = tips[t];
      edge = EdgeType::kSuccessor;
      tips[t] = i;
    } else {
      parent = 1 + static_cast<int>(rng() % (i - 1));
      edge = has_successor[parent] ? EdgeType::kBranch : EdgeType::kSuccessor;
      tips.push_back(i);
    }
    if (edge == EdgeType::kSuccessor && has_successor[parent])
      edge = EdgeType::kBranch;
    const Eigen::Vector3d p =
        g.node(parent).position +
        Eigen::Vector3d(0.001 * (rng() % 20), 0.001 * (rng() % 20), 0.02);
    g.AddNode(parent, edge, p, 0.001);
    if (edge == EdgeType::kSuccessor) has_successor[parent] = true;
    has_successor.push_back(false);
  }
  return g;
}

// Every timed run starts with cold caches: at 10^4 elements the input and
// the reader's tables would otherwise stay in cache from the previous run
// while at 10^6 they cannot, and the exponent would measure the cache
// hierarchy instead of the reader's growth.
void EvictCaches() {
  static std::vector<unsigned char> buffer(std::size_t{64} << 20);
  static unsigned char round = 0;
  ++round;
  for (std::size_t i = 0; i < buffer.size(); i += 64) buffer[i] = round;
}

// CPU time of this thread: on a machine shared with other jobs a 0.5 s run
// is always preempted while a 2 ms one often is not, and wall time would
// charge the scheduler to the large sizes.
double ThreadSeconds() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) +
         1e-9 * static_cast<double>(ts.tv_nsec);
}

double Seconds(const std::function<void()>& f, int repeats) {
  double best = 1e300;
  for (int r = 0; r < repeats; ++r) {
    EvictCaches();
    const double t0 = ThreadSeconds();
    f();
    best = std::min(best, ThreadSeconds() - t0);
  }
  return best;
}

struct Case {
  const char* name;
  // Makes the input of n elements; returns its size in bytes.
  std::function<size_t(int n)> make;
  std::function<void()> parse;
};

void Check(const Status& s, const char* what) {
  if (!s.ok()) {
    std::fprintf(stderr, "%s: %s\n", what, s.ToString().c_str());
    std::exit(1);
  }
}

}  // namespace
}  // namespace plantkit

int main(int argc, char** argv) {
  using namespace plantkit;
  bool quick = false;
  std::string only;  // --only TEXT: run the readers whose name contains TEXT
  for (int i = 1; i < argc; ++i) {
    quick |= std::strcmp(argv[i], "--quick") == 0;
    if (std::strcmp(argv[i], "--only") == 0 && i + 1 < argc) only = argv[++i];
  }
  std::string text;
  PlantGraph plant;

  std::vector<Case> cases;
  cases.push_back(
      {"MTG (entities)",
       [&](int n) {
         text = MtgToString(RandomPlant(n, 1));
         return text.size();
       },
       [&] {
         MtgDocument doc;
         Check(ParseMtg(text, "bench.mtg", &doc), "mtg");
         PlantGraph g;
         Check(PlantGraphFromMtg(doc, PlantFromMtgOptions(), &g, nullptr),
               "mtg graph");
       }});
  cases.push_back(
      {"MTG comment with 'unit' (chars/10)",
       [&](int n) {
         // A comment line of 10 n characters, "unit" everywhere.
         std::string comment = "#";
         while (comment.size() < 10u * n) comment += "unitunit x";
         text = comment + "\n" + MtgToString(RandomPlant(10, 1));
         return text.size();
       },
       [&] {
         MtgDocument doc;
         Check(ParseMtg(text, "bench.mtg", &doc), "mtg");
         PlantGraph g;
         Check(PlantGraphFromMtg(doc, PlantFromMtgOptions(), &g, nullptr),
               "mtg graph");
       }});
  cases.push_back({"MTG writer (nodes)",
                   [&](int n) {
                     plant = RandomPlant(n, 2);
                     return static_cast<size_t>(plant.size());
                   },
                   [&] { text = MtgToString(plant); }});
  cases.push_back({"CSV (rows)",
                   [&](int n) {
                     text = "plant,rank,internode_length_cm\n";
                     for (int i = 0; i < n; ++i) {
                       text += "p" + std::to_string(i % 13) + "," +
                               std::to_string(i % 40 + 1) + "," +
                               std::to_string(0.5 + (i % 97) * 0.1) + "\n";
                     }
                     return text.size();
                   },
                   [&] {
                     MeasurementTable t;
                     Check(ParseCsvTable(text, "bench.csv", &t), "csv");
                     std::vector<double> v;
                     Check(t.NumericColumn("internode_length_cm", &v), "col");
                   }});
  cases.push_back({"CSV header (columns)",
                   [&](int n) {
                     text.clear();
                     for (int c = 0; c < n; ++c)
                       text += (c ? "," : "") + ("column_" + std::to_string(c));
                     text += "\n";
                     return text.size();
                   },
                   [&] {
                     MeasurementTable t;
                     Check(ParseCsvTable(text, "bench.csv", &t), "csv");
                   }});
  cases.push_back({"digitizer text (points)",
                   [&](int n) {
                     text = "# units: cm\n";
                     for (int i = 0; i < n; ++i) {
                       text += std::to_string(i % 100) + ".5 " +
                               std::to_string(i % 37) + " " +
                               std::to_string(i) + "\n";
                     }
                     return text.size();
                   },
                   [&] {
                     DigitizerRecording rec;
                     Check(ParseDigitizerText(text, "bench.txt", &rec), "txt");
                   }});
  cases.push_back({"PlantGraph JSON (nodes)",
                   [&](int n) {
                     Check(PlantGraphToJson(RandomPlant(n, 3), &text, -1),
                           "json write");
                     return text.size();
                   },
                   [&] {
                     PlantGraph g;
                     Check(ParsePlantGraphJson(text, "bench.json", &g), "json");
                   }});
  cases.push_back({"PLY skeleton (nodes)",
                   [&](int n) {
                     Check(PlySkeletonToString(RandomPlant(n, 4),
                                               PlyEncoding::kAscii, &text),
                           "ply write");
                     return text.size();
                   },
                   [&] {
                     PlantGraph g;
                     Check(ParsePlySkeleton(text, "bench.ply", &g), "ply");
                   }});
  cases.push_back({"OBJ (vertices, faces)",
                   [&](int n) {
                     text.clear();
                     for (int i = 0; i < n; ++i) {
                       text += "v " + std::to_string(i % 1000) + " " +
                               std::to_string(i / 1000) + " 0.25\n";
                     }
                     for (int i = 0; i + 2 < n; i += 3) {
                       text += "f " + std::to_string(i + 1) + " " +
                               std::to_string(i + 2) + " " +
                               std::to_string(i + 3) + "\n";
                     }
                     return text.size();
                   },
                   [&] {
                     Scene s;
                     Check(ParseObj(text, "bench.obj", &s), "obj");
                   }});
  cases.push_back({"PLY mesh ascii (vertices)",
                   [&](int n) {
                     const int faces = n / 3;
                     text = "ply\nformat ascii 1.0\nelement vertex " +
                            std::to_string(n) +
                            "\nproperty float x\nproperty float y\nproperty "
                            "float z\nelement face " +
                            std::to_string(faces) +
                            "\nproperty list uchar int vertex_indices\n"
                            "end_header\n";
                     for (int i = 0; i < n; ++i) {
                       text += std::to_string(i % 1000) + " " +
                               std::to_string(i / 1000) + " 0.5\n";
                     }
                     for (int f = 0; f < faces; ++f) {
                       text += "3 " + std::to_string(3 * f) + " " +
                               std::to_string(3 * f + 1) + " " +
                               std::to_string(3 * f + 2) + "\n";
                     }
                     return text.size();
                   },
                   [&] {
                     Scene s;
                     Check(ParsePly(text, "bench.ply", &s), "ply mesh");
                   }});
  cases.push_back(
      {"XYZ point cloud (points)",
       [&](int n) {
         text.clear();
         for (int i = 0; i < n; ++i) {
           text += std::to_string(i % 1000) + " " + std::to_string(i / 1000) +
                   " 1.5\n";
         }
         return text.size();
       },
       [&] {
         PointCloud c;
         Check(ParseXyzCloud(text, "bench.xyz", PointCloudReadOptions(), &c),
               "xyz");
       }});

  std::vector<int> sizes = {10000, 100000, 1000000};
  if (quick) sizes.pop_back();
  std::printf(
      "reader scale run, 2-core machine shared with other jobs; thread CPU "
      "time, cold caches, best of 3 (10^6: best of 2)\n");
  std::printf("%-38s %12s %12s %12s %8s\n", "reader (elements)", "t(1e4) s",
              "t(1e5) s", quick ? "-" : "t(1e6) s", "exponent");
  int failures = 0;
  for (const Case& c : cases) {
    if (!only.empty() && std::string(c.name).find(only) == std::string::npos)
      continue;
    std::vector<double> t;
    for (int n : sizes) {
      c.make(n);
      t.push_back(Seconds(c.parse, n >= 1000000 ? 2 : 3));
    }
    const double k =
        std::log(t.back() / t.front()) /
        std::log(static_cast<double>(sizes.back()) / sizes.front());
    const bool fail = k > 1.15;
    failures += fail;
    std::printf("%-38s %12.5f %12.5f %12s %8.3f%s\n", c.name, t[0], t[1],
                quick ? "-" : std::to_string(t[2]).substr(0, 8).c_str(), k,
                fail ? "  FAIL" : "");
    std::fflush(stdout);  // one row at a time: a slow reader shows itself
  }
  return failures == 0 ? 0 : 1;
}
