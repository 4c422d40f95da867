// Time per fit for the internode (quadratic) and leaf-inclination
// (exp-decay) laws at 1e2, 1e4 and 1e6 points, and, in the same run, SciPy's
// curve_fit on the identical data (bench/scipy_curve_fit.py through
// /usr/bin/python3, Debian's python3-scipy). Both sides are timed in process
// CPU time (the median of the repetitions): on a shared machine wall time
// would compare the scheduler's luck, and CPU time still counts any threads
// NumPy's BLAS starts.
//
//   build/bench/fitting_bench                 comparison table + Google
//   Benchmark build/bench/fitting_bench --no-scipy      without the SciPy run
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "plantkit/fitting/curve_fit.h"
#include "plantkit/fitting/model.h"

namespace {

const double kQuad[] = {-0.06, 0.821, 3.707};
const double kExp[] = {116.7, 1.525, -29.11};

// Ranks 1..20 (internodes) or 1..12 (leaves) with Gaussian noise; fixed seed.
plantkit::FitData MakeData(const std::string& model, int n) {
  auto m = plantkit::CreateModel(model);
  const bool quad = model == "quadratic";
  std::mt19937_64 rng(12345);
  std::normal_distribution<double> noise(0.0, quad ? 0.3 : 2.0);
  plantkit::FitData d;
  d.x.resize(n);
  d.y.resize(n);
  for (int i = 0; i < n; ++i) {
    d.x[i] = 1 + i % (quad ? 20 : 12);
    d.y[i] = m->Evaluate(&d.x[i], quad ? kQuad : kExp, nullptr) + noise(rng);
  }
  return d;
}

void BM_Fit(benchmark::State& state, const std::string& model) {
  const plantkit::FitData d = MakeData(model, static_cast<int>(state.range(0)));
  auto m = plantkit::CreateModel(model);
  for (auto _ : state) {
    plantkit::FitSummary s;
    plantkit::FitCurve(*m, d, plantkit::FitOptions(), &s);
    if (!s.converged) state.SkipWithError("fit did not converge");
    benchmark::DoNotOptimize(s.parameters.data());
  }
  state.SetComplexityN(state.range(0));
}
BENCHMARK_CAPTURE(BM_Fit, quadratic, std::string("quadratic"))
    ->Arg(100)
    ->Arg(10000)
    ->Arg(1000000)
    ->Unit(benchmark::kMicrosecond)
    ->Complexity();
BENCHMARK_CAPTURE(BM_Fit, exp_decay, std::string("exp-decay"))
    ->Arg(100)
    ->Arg(10000)
    ->Arg(1000000)
    ->Unit(benchmark::kMicrosecond)
    ->Complexity();

double ProcessSeconds() {
  timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) +
         1e-9 * static_cast<double>(ts.tv_nsec);
}

double MedianSecondsPerFit(const std::string& model,
                           const plantkit::FitData& d,
                           std::vector<double>* params) {
  auto m = plantkit::CreateModel(model);
  plantkit::FitSummary s;
  plantkit::FitCurve(*m, d, plantkit::FitOptions(), &s);  // warm-up
  const int reps =
      std::max(3, std::min(200, static_cast<int>(2e6 / d.y.size())));
  std::vector<double> t;
  for (int r = 0; r < reps; ++r) {
    const double t0 = ProcessSeconds();
    plantkit::FitCurve(*m, d, plantkit::FitOptions(), &s);
    t.push_back(ProcessSeconds() - t0);
  }
  *params = s.parameters;
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

void Comparison(bool with_scipy) {
  char tmpl[] = "/tmp/plantkit_fitting_bench_XXXXXX";
  const char* dir = mkdtemp(tmpl);
  if (!dir) {
    std::cerr << "cannot create a temporary directory\n";
    return;
  }
  struct Row {
    std::string model;
    int n;
    double ours, scipy = -1, scipy_fd = -1;
    std::vector<double> p, p_scipy;
  };
  std::vector<Row> rows;
  for (const std::string model : {"quadratic", "exp-decay"}) {
    for (int n : {100, 10000, 1000000}) {
      const plantkit::FitData d = MakeData(model, n);
      std::ofstream out(std::string(dir) + "/" + model + "_" +
                        std::to_string(n) + ".csv");
      out << std::setprecision(17) << "x,y\n";
      for (int i = 0; i < n; ++i) out << d.x[i] << "," << d.y[i] << "\n";
      Row row{model, n, 0.0};
      row.ours = MedianSecondsPerFit(model, d, &row.p);
      rows.push_back(row);
    }
  }
  if (with_scipy) {
    const std::string script = PLANTKIT_SOURCE_DIR "/bench/scipy_curve_fit.py";
    const std::string cmd = "/usr/bin/python3 '" + script + "' '" + dir + "'";
    FILE* pipe = popen(cmd.c_str(), "r");
    if (pipe) {
      char line[1024];
      while (fgets(line, sizeof line, pipe)) {
        std::istringstream in(line);
        std::string model;
        int n;
        double t;
        double t_fd;
        in >> model >> n >> t >> t_fd;
        std::vector<double> p;
        double v;
        while (in >> v) p.push_back(v);
        for (Row& r : rows)
          if (r.model == model && r.n == n) {
            r.scipy = t;
            r.scipy_fd = t_fd;
            r.p_scipy = p;
          }
      }
      pclose(pipe);
    }
  }
  std::system(("rm -rf '" + std::string(dir) + "'").c_str());
  std::cout << "nproc " << sysconf(_SC_NPROCESSORS_ONLN) << "\n";
  std::cout << std::left << std::setw(11) << "law" << std::right << std::setw(9)
            << "n" << std::setw(14) << "plantkit ms" << std::setw(16)
            << "scipy(jac) ms" << std::setw(10) << "ratio" << std::setw(14)
            << "scipy(fd) ms" << std::setw(10) << "ratio" << std::setw(14)
            << "ms / 1e4 pts" << std::setw(16) << "max |dp| rel"
            << "\n";
  for (const Row& r : rows) {
    double dp = 0;
    for (size_t k = 0; k < r.p.size() && k < r.p_scipy.size(); ++k)
      dp = std::max(dp,
                    std::abs(r.p[k] - r.p_scipy[k]) / std::abs(r.p_scipy[k]));
    std::cout << std::left << std::setw(11) << r.model << std::right
              << std::setw(9) << r.n << std::fixed << std::setprecision(4)
              << std::setw(14) << r.ours * 1e3 << std::setw(16)
              << (r.scipy > 0 ? r.scipy * 1e3 : NAN) << std::setprecision(1)
              << std::setw(10) << (r.scipy > 0 ? r.scipy / r.ours : NAN)
              << std::setprecision(4) << std::setw(14)
              << (r.scipy_fd > 0 ? r.scipy_fd * 1e3 : NAN)
              << std::setprecision(1) << std::setw(10)
              << (r.scipy_fd > 0 ? r.scipy_fd / r.ours : NAN)
              << std::setprecision(4) << std::setw(14)
              << r.ours * 1e3 * 1e4 / r.n << std::scientific
              << std::setprecision(1) << std::setw(16)
              << (r.p_scipy.empty() ? NAN : dp) << std::defaultfloat << "\n";
  }
}

}  // namespace

int main(int argc, char** argv) {
  bool with_scipy = true;
  std::vector<char*> args;
  for (int i = 0; i < argc; ++i) {
    if (std::strcmp(argv[i], "--no-scipy") == 0)
      with_scipy = false;
    else
      args.push_back(argv[i]);
  }
  Comparison(with_scipy);
  int n = static_cast<int>(args.size());
  benchmark::Initialize(&n, args.data());
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
