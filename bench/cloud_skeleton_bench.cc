// Scale run of SkeletonFromCloud: wall and CPU time and peak memory on the two
// real fixtures and on synthetic trees of 1e4, 1e5 and 1e6 points, the
// scaling exponent (log-log slope of CPU time over the synthetic sizes), and,
// with --adtree PATH, AdTree (Du et al. 2019) on the same clouds in the same
// run. Each case runs in a forked child so its peak RSS is its own.
//
//   build/bench/cloud_skeleton_bench [--adtree PATH]
//   (PATH: an AdTree binary built outside the project tree)
//
// Columns: points, wall s, CPU s, peak RSS MB (the child, input cloud
// included), nodes, tips, total length m, DBH m, volume m3.
#include <fcntl.h>
#include <sys/resource.h>
#include <sys/time.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "../tests/reconstruct/synthetic_tree.h"
#include "plantkit/data_formats/point_cloud_io.h"
#include "plantkit/reconstruct/cloud_skeleton.h"
#include "plantkit/reconstruct/skeleton_metrics.h"

namespace {

using plantkit::PointCloud;

struct Result {
  double wall = 0, cpu = 0, rss_mb = 0;
  int nodes = 0, tips = 0;
  double length = 0, dbh = 0, volume = 0;
  bool ok = false;
};

double Seconds(const timeval& t) { return t.tv_sec + 1e-6 * t.tv_usec; }

// Runs `work` in a child; the child writes its figures to a pipe.
template <typename F>
Result InChild(F work) {
  int fd[2];
  if (pipe(fd) != 0) return {};
  const auto start = std::chrono::steady_clock::now();
  const pid_t pid = fork();
  if (pid == 0) {
    close(fd[0]);
    Result r = work();
    if (write(fd[1], &r, sizeof(r)) != sizeof(r)) _exit(3);
    _exit(0);
  }
  close(fd[1]);
  Result r;
  const bool got = read(fd[0], &r, sizeof(r)) == sizeof(r);
  close(fd[0]);
  int status = 0;
  rusage usage{};
  wait4(pid, &status, 0, &usage);
  if (!got) r = Result();
  r.wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
          .count();
  r.cpu = Seconds(usage.ru_utime) + Seconds(usage.ru_stime);
  r.rss_mb = usage.ru_maxrss / 1024.0;
  return r;
}

Result RunOurs(const PointCloud& cloud) {
  return InChild([&]() {
    Result r;
    plantkit::PlantGraph g;
    plantkit::CloudSkeletonSummary s;
    if (!plantkit::SkeletonFromCloud(cloud, plantkit::CloudSkeletonOptions(),
                                     &g, &s)
             .ok()) {
      return r;
    }
    const plantkit::SkeletonMetrics m = plantkit::ComputeSkeletonMetrics(g);
    r.ok = true;
    r.nodes = m.nodes;
    r.tips = m.tips;
    r.length = m.total_length;
    r.dbh = m.has_dbh ? m.dbh : 0;
    r.volume = m.volume;
    return r;
  });
}

// AdTree's CLI reads .xyz only and exits 1 on success.
Result RunAdTree(const std::string& adtree,
                 const PointCloud& cloud,
                 const std::string& name) {
  const std::string dir = "/tmp/plantkit_bench_adtree";
  std::system(("mkdir -p " + dir).c_str());
  const std::string xyz = dir + "/" + name + ".xyz";
  {
    std::ofstream out(xyz);
    char buf[96];
    for (const auto& p : cloud.positions) {
      std::snprintf(buf, sizeof(buf), "%.5f %.5f %.5f\n", p.x(), p.y(), p.z());
      out << buf;
    }
  }
  Result r = InChild([&]() {
    const int devnull = open("/dev/null", 1);
    dup2(devnull, 1);
    dup2(devnull, 2);
    execl(adtree.c_str(), adtree.c_str(), xyz.c_str(), dir.c_str(), "-s",
          static_cast<char*>(nullptr));
    _exit(127);
    return Result();
  });
  r.ok = r.rss_mb > 0;
  return r;
}

void Print(const char* who,
           const std::string& name,
           int points,
           const Result& r) {
  if (!r.ok) {
    std::printf("%-8s %-22s %9d   failed\n", who, name.c_str(), points);
    return;
  }
  std::printf("%-8s %-22s %9d %8.3f %8.3f %8.1f", who, name.c_str(), points,
              r.wall, r.cpu, r.rss_mb);
  if (r.nodes > 0) {
    std::printf(" %7d %6d %9.2f %7.4f %9.5f", r.nodes, r.tips, r.length, r.dbh,
                r.volume);
  }
  std::printf("\n");
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  std::string adtree;
  for (int i = 1; i + 1 < argc; ++i) {
    if (std::strcmp(argv[i], "--adtree") == 0) adtree = argv[i + 1];
  }
  std::printf("cloud skeleton scale run, %ld cores\n",
              sysconf(_SC_NPROCESSORS_ONLN));
  std::printf("%-8s %-22s %9s %8s %8s %8s %7s %6s %9s %7s %9s\n", "method",
              "cloud", "points", "wall_s", "cpu_s", "rss_MB", "nodes", "tips",
              "length_m", "dbh_m", "volume_m3");
  struct Case {
    std::string name;
    PointCloud cloud;
  };
  std::vector<Case> cases;
  const std::string data = PLANTKIT_SOURCE_DIR "/tests/data/clouds/";
  for (const char* f : {"adtree_tree1.xyz", "rtwig_gymnocladus_cloud.txt"}) {
    Case c{f, {}};
    if (!plantkit::ReadPointCloud(data + f, plantkit::PointCloudReadOptions(),
                                  &c.cloud)
             .ok()) {
      std::fprintf(stderr, "cannot read %s\n", f);
      return 1;
    }
    cases.push_back(std::move(c));
  }
  std::vector<double> log_n, log_t;
  for (int n : {10000, 100000, 1000000}) {
    plantkit::testing::SyntheticScanOptions o;
    o.target_points = n;
    cases.push_back({"synthetic_" + std::to_string(n),
                     plantkit::testing::SyntheticTreeScan(o)});
  }
  for (const Case& c : cases) {
    const Result ours = RunOurs(c.cloud);
    Print("plantkit", c.name, c.cloud.size(), ours);
    if (c.name.rfind("synthetic", 0) == 0 && ours.ok) {
      log_n.push_back(std::log(c.cloud.size()));
      log_t.push_back(std::log(ours.cpu));
    }
    // AdTree at 1e6 points takes minutes and gigabytes on 2 cores: skipped.
    if (!adtree.empty() && c.cloud.size() <= 200000) {
      Print("AdTree", c.name, c.cloud.size(),
            RunAdTree(adtree, c.cloud, c.name));
    }
  }
  if (log_n.size() >= 2) {
    double mx = 0, my = 0;
    for (size_t i = 0; i < log_n.size(); ++i) {
      mx += log_n[i];
      my += log_t[i];
    }
    mx /= log_n.size();
    my /= log_n.size();
    double sxx = 0, sxy = 0;
    for (size_t i = 0; i < log_n.size(); ++i) {
      sxx += (log_n[i] - mx) * (log_n[i] - mx);
      sxy += (log_n[i] - mx) * (log_t[i] - my);
    }
    std::printf(
        "plantkit CPU-time scaling exponent over synthetic 1e4..1e6: %.3f\n",
        sxy / sxx);
  }
  return 0;
}
