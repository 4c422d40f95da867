// Scale run: read a digitizer session with n leaf records (base, tip, width)
// and measure leaf inclination by rank, from 10^4 to 10^6 leaves. Prints time,
// allocated memory after reading (mallinfo2), the process's peak resident
// memory (VmHWM; sizes run in increasing order, so it is the peak of the
// largest run so far) and the growth exponents between sizes (time ~ n^k,
// peak memory ~ n^m; linear is k, m ~ 1).
//
//   build/bench/leaf_measure_scale_bench [max_leaves]
#include <malloc.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <random>
#include <string>

#include "plantkit/data_formats/digitizer_text.h"
#include "plantkit/fitting/plant_measurements.h"
#include "plantkit/reconstruct/measurement_regulation.h"

namespace plantkit {
namespace {

void Line(std::string* out, const char* keyword, double x, double y, double z) {
  char buf[128];
  std::snprintf(buf, sizeof(buf), "%s%s%.6f %.6f %.6f\n", keyword,
                *keyword ? " " : "", x, y, z);
  *out += buf;
}

// A hedgerow: a cordon along +X with a 10-node shoot every 10 cm, each node
// bearing one leaf (base, tip, width).
std::string Session(int leaves) {
  std::mt19937 rng(20264);
  auto u = [&rng]() { return (rng() >> 8) * (2.0 / 16777216.0) - 1.0; };
  const int shoots = std::max(1, leaves / 10);
  std::string text = "# units: m\n";
  for (int c = 0; c <= shoots; ++c) Line(&text, "", 0.1 * c, 0, 0.8);
  Line(&text, "", 0.1 * shoots, 0, 0.801);
  for (int s = 0; s < shoots; ++s) {
    Line(&text, "", 0.1 * s + 0.05, 0.001, 0.8);  // insertion (splits)
    double x = 0.1 * s + 0.05, y = 0, z = 0.8;
    for (int k = 0; k < 10; ++k) {
      z += 0.03;
      y += 0.005 * u();
      Line(&text, "", x, y, z);
      Line(&text, "leaf", x, y, z);
      Line(&text, "leaf_tip", x + 0.05, y + 0.01 * u(), z + 0.03 * u());
      Line(&text, "leaf_width", x + 0.02, y + 0.02, z);
    }
    Line(&text, "", x, y, z + 0.001);
  }
  return text;
}

struct Row {
  int leaves = 0;
  double seconds = 0.0;
  double megabytes = 0.0;
  double peak_megabytes = 0.0;
};

// [MB] peak resident set size of this process so far (0 if unknown).
double PeakResidentMegabytes() {
  std::ifstream status("/proc/self/status");
  std::string key;
  while (status >> key) {
    if (key == "VmHWM:") {
      double kb = 0;
      status >> kb;
      return kb / 1e3;
    }
    status.ignore(1 << 12, '\n');
  }
  return 0.0;
}

Row Run(int n) {
  const std::string text = Session(n);
  const size_t before = mallinfo2().uordblks;
  const auto start = std::chrono::steady_clock::now();
  DigitizerRecording recording;
  Status s = ParseDigitizerText(text, "leaves.txt", &recording);
  PlantGraph graph;
  if (s.ok()) s = PlantGraphFromDigitizer(recording, {}, &graph);
  recording = DigitizerRecording();
  const size_t after = mallinfo2().uordblks;
  MeasurementTable table;
  if (s.ok()) s = MeasureLeaves(graph, {}, LeafQuantity::kInclination, &table);
  const auto end = std::chrono::steady_clock::now();
  if (!s.ok()) {
    std::fprintf(stderr, "leaf_measure_scale_bench: %s\n", s.message().c_str());
    std::exit(1);
  }
  Row row;
  row.leaves = static_cast<int>(table.rows.size());
  row.seconds = std::chrono::duration<double>(end - start).count();
  row.megabytes = (static_cast<double>(after) - before) / 1e6;
  row.peak_megabytes = PeakResidentMegabytes();
  return row;
}

}  // namespace
}  // namespace plantkit

int main(int argc, char** argv) {
  const int max_leaves = argc > 1 ? std::atoi(argv[1]) : 1000000;
  std::printf("read digitizer leaves + regulation + MeasureLeaves, 1 thread\n");
  std::printf("%10s %10s %12s %12s %12s %9s %9s\n", "leaves", "seconds",
              "us/leaf", "MB (graph)", "MB peak RSS", "exponent", "mem exp");
  plantkit::Row previous;
  for (int n = 10000; n <= max_leaves; n *= 10) {
    const plantkit::Row row = plantkit::Run(n);
    char exponent[32] = "-", memory_exponent[32] = "-";
    if (previous.leaves > 0) {
      const double growth =
          std::log(static_cast<double>(row.leaves) / previous.leaves);
      std::snprintf(exponent, sizeof(exponent), "%.3f",
                    std::log(row.seconds / previous.seconds) / growth);
      std::snprintf(
          memory_exponent, sizeof(memory_exponent), "%.3f",
          std::log(row.peak_megabytes / previous.peak_megabytes) / growth);
    }
    std::printf("%10d %10.3f %12.3f %12.1f %12.1f %9s %9s\n", row.leaves,
                row.seconds, 1e6 * row.seconds / row.leaves, row.megabytes,
                row.peak_megabytes, exponent, memory_exponent);
    std::fflush(stdout);
    previous = row;
  }
  return 0;
}
