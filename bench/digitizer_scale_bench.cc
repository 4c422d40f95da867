// Scale run of the digitizer reconstruction (read the text file + the
// measurement regulation) from 10^4 to 10^6 nodes, on two synthetic
// sessions: "mixed" (about a third of the insertions split an internode) and
// "split-heavy" (every insertion splits one). Prints a table and the growth
// exponent between successive sizes (time ~ n^k; target k <= 1.15).
//
//   build/bench/digitizer_scale_bench [max_nodes]
//
// Every row runs in a child process of its own, on a fresh heap. Run one
// after another in one process, a row reuses the pages an earlier, larger
// row faulted in and freed (the mixed 10^6 row before the split-heavy
// series): the 10^4 and 10^5 split-heavy rows then made no page fault at all
// and cost 0.9 us/node, against 4.8-5.2 us/node with the 0.4 first-touch
// faults per node that every row makes on a fresh heap, so the series showed
// a jump (exponent 1.62) that was the heap, not the reconstruction. faults/node
// is the minor page faults of the timed part, RSS the row's peak.
//
// The plant is a hedgerow: a cordon along +X bearing a cluster of branches
// every 10 cm, each cluster digitized branch by branch with insertions on its
// own axes, so the density of internodes per volume stays bounded as n grows
// (as in a real orchard row; a denser-than-real plant raises the constant,
// not the exponent).
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>
#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include "plantkit/data_formats/digitizer_text.h"
#include "plantkit/reconstruct/measurement_regulation.h"

namespace plantkit {
namespace {

void Emit(std::string* out, const Eigen::Vector3d& p) {
  char line[96];
  std::snprintf(line, sizeof(line), "%.6f %.6f %.6f\n", p.x(), p.y(), p.z());
  *out += line;
}

// A session text with about `nodes` nodes [m].
std::string Session(int nodes, bool split_heavy, unsigned seed) {
  std::mt19937 rng(seed);
  auto u = [&rng]() { return (rng() >> 8) * (2.0 / 16777216.0) - 1.0; };
  std::string text = "# units: m\n";
  const int clusters = std::max(1, nodes / 60);
  // The cordon: one node every 10 cm.
  std::vector<Eigen::Vector3d> cordon;
  for (int c = 0; c <= clusters; ++c) {
    cordon.emplace_back(0.1 * c, 0.002 * u(), 0.8 + 0.002 * u());
    Emit(&text, cordon.back());
  }
  Emit(&text, cordon.back() + Eigen::Vector3d(0, 0, 0.001));
  int count = static_cast<int>(cordon.size());
  for (int c = 0; c < clusters && count < nodes; ++c) {
    // Axes of this cluster as polylines (base point first).
    std::vector<std::vector<Eigen::Vector3d>> axes;
    axes.push_back({cordon[c], cordon[c + 1]});
    for (int b = 0; b < 10 && count < nodes; ++b) {
      const auto& poly = axes[rng() % axes.size()];
      const size_t k = rng() % (poly.size() - 1);
      // Mid-internode insertions split; near an end they attach to the node.
      const double t =
          split_heavy || rng() % 3 == 0 ? 0.35 + 0.3 * (u() + 1) / 2 : 0.02;
      const Eigen::Vector3d foot = poly[k] + t * (poly[k + 1] - poly[k]);
      Emit(&text, foot + 0.002 * Eigen::Vector3d(u(), u(), u()));
      Eigen::Vector3d dir(u(), u(), 0.6 + 0.4 * u());
      dir.normalize();
      std::vector<Eigen::Vector3d> branch{foot};
      for (int j = 0; j < 5; ++j) {
        branch.push_back(branch.back() + 0.04 * dir +
                         0.005 * Eigen::Vector3d(u(), u(), u()));
        Emit(&text, branch.back());
      }
      Emit(&text, branch.back() + Eigen::Vector3d(0, 0, 0.001));
      count += 5;
      axes.push_back(std::move(branch));
    }
  }
  return text;
}

struct Row {
  int nodes = 0;
  int splits = 0;
  double seconds = 0.0;
  long faults = 0;       // minor page faults in the timed part
  double rss_mb = 0.0;   // peak RSS of the row's process
};

long MinorFaults() {
  rusage usage{};
  getrusage(RUSAGE_THREAD, &usage);
  return usage.ru_minflt;
}

// Thread CPU time [s]: on a shared machine wall time charges other jobs'
// preemption to the largest sessions.
double ThreadSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

Row Run(int target, bool split_heavy) {
  const std::string text = Session(target, split_heavy, 20263);
  const long faults = MinorFaults();
  const double start = ThreadSeconds();
  DigitizerRecording recording;
  Status s = ParseDigitizerText(text, "scale.txt", &recording);
  PlantGraph graph;
  if (s.ok()) s = PlantGraphFromDigitizer(recording, {}, &graph);
  const double end = ThreadSeconds();
  const long end_faults = MinorFaults();
  if (!s.ok()) {
    std::fprintf(stderr, "digitizer_scale_bench: %s\n", s.message().c_str());
    std::exit(1);
  }
  Row row;
  row.nodes = graph.size();
  for (const PlantNode& n : graph.nodes())
    row.splits += n.features.count("digitizer_split");
  row.seconds = end - start;
  row.faults = end_faults - faults;
  return row;
}

// Run() in a child process (see the file comment).
Row RunInChild(int target, bool split_heavy) {
  int fds[2];
  if (pipe(fds) != 0) {
    std::perror("digitizer_scale_bench: pipe");
    std::exit(1);
  }
  std::fflush(stdout);
  const pid_t pid = fork();
  if (pid < 0) {
    std::perror("digitizer_scale_bench: fork");
    std::exit(1);
  }
  if (pid == 0) {
    close(fds[0]);
    const Row row = Run(target, split_heavy);
    const bool sent = write(fds[1], &row, sizeof(row)) ==
                      static_cast<ssize_t>(sizeof(row));
    _exit(sent ? 0 : 1);
  }
  close(fds[1]);
  Row row;
  const bool got =
      read(fds[0], &row, sizeof(row)) == static_cast<ssize_t>(sizeof(row));
  close(fds[0]);
  int status = 0;
  rusage usage{};
  wait4(pid, &status, 0, &usage);
  if (!got || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::fprintf(stderr, "digitizer_scale_bench: the %d-node row failed\n",
                 target);
    std::exit(1);
  }
  row.rss_mb = usage.ru_maxrss / 1024.0;
  return row;
}

}  // namespace
}  // namespace plantkit

int main(int argc, char** argv) {
  // A non-numeric argument (scripts/run_benchmarks.sh passes Google
  // Benchmark flags to every bench) keeps the default.
  int max_nodes = 1000000;
  if (argc > 1 && std::atoi(argv[1]) > 0) max_nodes = std::atoi(argv[1]);
  std::printf(
      "digitizer reconstruction scale run (read text + regulation), 1 "
      "thread, thread CPU time, each row in a fresh process\n");
  std::printf("%-12s %10s %9s %10s %12s %9s %12s %9s\n", "session", "nodes",
              "splits", "seconds", "us/node", "exponent", "faults/node",
              "RSS MB");
  double peak_mb = 0.0;
  for (bool split_heavy : {false, true}) {
    plantkit::Row previous;
    for (int n = 10000; n <= max_nodes; n *= 10) {
      const plantkit::Row row = plantkit::RunInChild(n, split_heavy);
      char exponent[32] = "-";
      if (previous.nodes > 0) {
        std::snprintf(
            exponent, sizeof(exponent), "%.3f",
            std::log(row.seconds / previous.seconds) /
                std::log(static_cast<double>(row.nodes) / previous.nodes));
      }
      std::printf("%-12s %10d %9d %10.3f %12.3f %9s %12.3f %9.1f\n",
                  split_heavy ? "split-heavy" : "mixed", row.nodes, row.splits,
                  row.seconds, 1e6 * row.seconds / row.nodes, exponent,
                  static_cast<double>(row.faults) / row.nodes, row.rss_mb);
      std::fflush(stdout);
      peak_mb = std::max(peak_mb, row.rss_mb);
      previous = row;
      if (n > max_nodes / 10) break;  // no overflow past max_nodes
    }
  }
  std::printf("peak RSS %.1f MB (largest row)\n", peak_mb);
  return 0;
}
