// Test helper, not part of the workflow: "measured" curves from a solver run with hidden
// settings, plus heteroscedastic, correlated noise. Writes the CSV a lab would (docs/formats.md),
// naming nothing of the truth; the truth's footprint (where the hidden settings move the curve
// by more than two noise sigmas) goes to a separate file only the tests read.
//   synth_measured --solver S --scene F --set K=V... [--reference-set K=V...] --x0 --x1 --points
//     --noise-seed N --rel 0.01 --floor 0.002 --rho 0.5 --replicates 3 [--condition K=V...]
//     -o measured.csv [--footprint footprint.csv]
#include "interlock/postproc/run_file.hpp"

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <iostream>
#include <random>
#include <unistd.h>

namespace fs = std::filesystem;
using interlock::postproc::RunFile;

namespace {
struct Run {
  std::vector<double> xs, ys;
  double at(double x) const { // zero after the run's end: it ended at rupture
    size_t j = 1;
    while (j < xs.size() && xs[j] < x)
      ++j;
    if (j >= xs.size())
      return 0.0;
    if (x <= xs[0])
      return ys[0];
    return ys[j - 1] + (ys[j] - ys[j - 1]) * (x - xs[j - 1]) / (xs[j] - xs[j - 1]);
  }
};

Run curve(const std::string& solver, const std::string& scene, const std::vector<std::string>& sets, const std::string& tag) {
  const auto out = fs::temp_directory_path() / fmt::format("synth-{}-{}.h5", ::getpid(), tag);
  std::string cmd = solver + " " + scene + " -o " + out.string() + " -q --threads 1";
  for (const auto& s : sets)
    cmd += " --set '" + s + "'";
  if (std::system(cmd.c_str()) != 0)
    throw std::runtime_error("synth_measured: the solver failed: " + cmd);
  const auto s = RunFile(out.string()).series();
  fs::remove(out);
  const auto X = s.column("tension.strain [-]", out), Y = s.column("tension.force_per_m [N/m]", out);
  Run r;
  for (size_t k = 0; k < X.size(); ++k)
    if (r.xs.empty() || X[k] > r.xs.back())
      r.xs.push_back(X[k]), r.ys.push_back(Y[k]);
  return r;
}
} // namespace

int main(int argc, char** argv) {
  CLI::App app{"synthetic measured curves (test helper)"};
  std::string solver, scene, out, footprint;
  std::vector<std::string> sets, ref_sets, conditions;
  double x0 = 0.01, x1 = 0.078, rel = 0.02, floor_ = 0.003, rho = 0.5, xnoise = 1e-4;
  int points = 35, reps = 3;
  unsigned long seed = 1;
  app.add_option("--solver", solver)->required();
  app.add_option("--scene", scene)->required();
  app.add_option("--set", sets);
  app.add_option("--reference-set", ref_sets, "the truth without its hidden effect (for the footprint)");
  app.add_option("--condition", conditions);
  app.add_option("--x0", x0);
  app.add_option("--x1", x1);
  app.add_option("--points", points);
  app.add_option("--noise-seed", seed);
  app.add_option("--rel", rel);
  app.add_option("--floor", floor_);
  app.add_option("--rho", rho);
  app.add_option("--x-noise", xnoise, "strain error of each point (extensometer)");
  app.add_option("--replicates", reps);
  app.add_option("-o", out)->required();
  app.add_option("--footprint", footprint);
  CLI11_PARSE(app, argc, argv);
  try {
    std::vector<double> x;
    for (int i = 0; i < points; ++i)
      x.push_back(x0 + (x1 - x0) * i / (points - 1));
    auto all = sets;
    all.insert(all.end(), conditions.begin(), conditions.end());
    const Run truth = curve(solver, scene, all, "truth");
    std::vector<double> y;
    double ymax = 0;
    for (double xi : x)
      y.push_back(truth.at(xi)), ymax = std::max(ymax, std::abs(y.back()));
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> N(0, 1);
    std::vector<std::vector<double>> rep(reps, std::vector<double>(x.size()));
    for (int r = 0; r < reps; ++r) {
      double e = 0;
      for (size_t i = 0; i < x.size(); ++i) {
        e = i == 0 ? N(rng) : rho * e + std::sqrt(1 - rho * rho) * N(rng);
        const double yi = truth.at(x[i] + xnoise * N(rng)); // read at a slightly wrong strain
        rep[r][i] = yi + (floor_ * ymax + rel * std::abs(yi)) * e;
      }
    }
    {
      std::ofstream f(out);
      f << "# rib tension, MD\n";
      for (const auto& c : conditions)
        f << "# condition: " << c << "\n";
      if (xnoise > 0)
        f << "# x-noise: " << xnoise << "\n";
      f << "strain [-]";
      for (int r = 0; r < reps; ++r)
        f << ",force [kN/m]";
      f << "\n";
      for (size_t i = 0; i < x.size(); ++i) {
        f << fmt::format("{:.6g}", x[i]);
        for (int r = 0; r < reps; ++r)
          f << fmt::format(",{:.6g}", rep[r][i] / 1e3);
        f << "\n";
      }
    }
    if (!footprint.empty()) {
      auto base = ref_sets;
      base.insert(base.end(), conditions.begin(), conditions.end());
      const Run ref = curve(solver, scene, base, "reference");
      std::ofstream f(footprint);
      f << "x,affected\n";
      for (size_t i = 0; i < x.size(); ++i)
        f << fmt::format("{:.6g},{}\n", x[i],
                         std::abs(y[i] - ref.at(x[i])) > 2 * (floor_ * ymax + rel * std::abs(y[i])) / std::sqrt(reps) ? 1 : 0);
    }
  } catch (const std::exception& e) {
    std::cerr << e.what() << "\n";
    return 1;
  }
  return 0;
}
