// Test helper, not part of the workflow: "measured" curves from solver runs with hidden
// settings, plus heteroscedastic, correlated noise. Writes the CSV a lab would (docs/formats.md),
// naming nothing of the truth; the truth's footprint (where the hidden settings move the curve
// by more than two noise sigmas) goes to a separate file only the tests read.
//   synth_measured --solver S --scene F --set K=V... [--reference-set K=V...] --x0 --x1 --points
//     --noise-seed N --rel 0.01 --floor 0.002 --rho 0.5 --replicates 3 [--condition K=V...]
//     -o measured.csv [--footprint footprint.csv]
// Defaults: the rib tension test (strain, force per metre). For other tests name the series and
// the columns: --x-series, --x-column "shear displacement [mm]" --x-scale 1e3, and per quantity
// --y-series, --y-column, --y-scale, -o (and --footprint) in the same order: every quantity comes
// from the same runs. With --replicate-seed-key K the replicates are separate specimens (K = first
// seed + r), as a granular test's are; otherwise one run with noise per replicate. With
// --prepare-after STAGE each specimen is prepared without the --test-set settings, saved after
// STAGE, and tested from there with them (the hidden effect as a property assigned for the test,
// after the preparation, as PFC practice assigns them); the footprint's reference is the same
// specimens tested without them.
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

// One solver run; its curve of each y series against the x series.
std::vector<Run> curves(const std::string& solver, const std::string& scene, const std::vector<std::string>& sets,
                        const std::string& tag, const std::string& xs, const std::vector<std::string>& ys) {
  const auto out = fs::temp_directory_path() / fmt::format("synth-{}-{}.h5", ::getpid(), tag);
  std::string cmd = solver + " " + scene + " -o " + out.string() + " -q --threads 1";
  for (const auto& s : sets)
    cmd += " --set '" + s + "'";
  if (std::system(cmd.c_str()) != 0)
    throw std::runtime_error("synth_measured: the solver failed: " + cmd);
  const auto s = RunFile(out.string()).series();
  fs::remove(out);
  auto col = [&](const std::string& n) {
    for (const auto& h : s.names)
      if (h.rfind(n + " [", 0) == 0)
        return s.column(h, out);
    throw std::runtime_error("synth_measured: no series " + n);
  };
  const auto X = col(xs);
  std::vector<Run> r(ys.size());
  for (size_t q = 0; q < ys.size(); ++q) {
    const auto Y = col(ys[q]);
    for (size_t k = 0; k < X.size(); ++k)
      if (r[q].xs.empty() || X[k] > r[q].xs.back())
        r[q].xs.push_back(X[k]), r[q].ys.push_back(Y[k]);
  }
  return r;
}
} // namespace

int main(int argc, char** argv) {
  CLI::App app{"synthetic measured curves (test helper)"};
  std::string solver, scene, xs = "tension.strain", xcol = "strain [-]", title = "rib tension, MD", seed_key, prepare_after;
  std::vector<std::string> sets, ref_sets, test_sets, conditions, ys, ycols, outs, footprints;
  std::vector<double> yscales;
  double x0 = 0.01, x1 = 0.078, rel = 0.02, floor_ = 0.003, rho = 0.5, xnoise = 1e-4, xscale = 1;
  int points = 35, reps = 3, first_seed = 101;
  unsigned long seed = 1;
  app.add_option("--solver", solver)->required();
  app.add_option("--scene", scene)->required();
  app.add_option("--set", sets);
  app.add_option("--reference-set", ref_sets, "the truth without its hidden effect (for the footprint)");
  app.add_option("--condition", conditions);
  app.add_option("--x0", x0, "first x, SI");
  app.add_option("--x1", x1, "last x, SI");
  app.add_option("--points", points);
  app.add_option("--noise-seed", seed);
  app.add_option("--rel", rel);
  app.add_option("--floor", floor_);
  app.add_option("--rho", rho);
  app.add_option("--x-noise", xnoise, "x error of each point, SI (an extensometer's)");
  app.add_option("--replicates", reps);
  app.add_option("--replicate-seed-key", seed_key, "replicates are specimens: this scene key gets first seed + r");
  app.add_option("--first-seed", first_seed);
  app.add_option("--prepare-after", prepare_after, "prepare each specimen up to this stage without --test-set");
  app.add_option("--test-set", test_sets, "settings from the prepared stage on (the truth only)");
  app.add_option("--x-series", xs);
  app.add_option("--x-column", xcol);
  app.add_option("--x-scale", xscale, "x column = SI x times this");
  app.add_option("--y-series", ys);
  app.add_option("--y-column", ycols);
  app.add_option("--y-scale", yscales, "y column = SI y times this");
  app.add_option("--title", title);
  app.add_option("-o", outs)->required();
  app.add_option("--footprint", footprints);
  CLI11_PARSE(app, argc, argv);
  if (ys.empty())
    ys = {"tension.force_per_m"}, ycols = {"force [kN/m]"}, yscales = {1e-3};
  if (ycols.size() != ys.size() || yscales.size() != ys.size() || outs.size() != ys.size() ||
      (!footprints.empty() && footprints.size() != ys.size())) {
    std::cerr << "synth_measured: give --y-series, --y-column, --y-scale and -o (and --footprint) once per quantity\n";
    return 2;
  }
  try {
    std::vector<double> x;
    for (int i = 0; i < points; ++i)
      x.push_back(x0 + (x1 - x0) * i / (points - 1));
    // The specimens: one per replicate (one for all when the replicates share a specimen),
    // prepared once when asked.
    const int specimens = seed_key.empty() ? 1 : reps;
    std::vector<std::vector<std::string>> spec(static_cast<size_t>(specimens));
    std::vector<fs::path> states;
    for (int k = 0; k < specimens; ++k) {
      auto& sp = spec[static_cast<size_t>(k)];
      // A specimen that cannot be made (a coarse fill that will not compact to its layer) is
      // replaced by another, as a laboratory would: the next seeds, `reps` apart.
      for (int attempt = 0;; ++attempt) {
        sp = conditions;
        if (!seed_key.empty())
          sp.push_back(fmt::format("{}={}", seed_key, first_seed + k + attempt * reps));
        if (prepare_after.empty())
          break;
        const auto state = fs::temp_directory_path() / fmt::format("synth-{}-{}.state", ::getpid(), k);
        auto prep = sets;
        prep.insert(prep.end(), sp.begin(), sp.end());
        prep.push_back("run.save_state=" + state.string());
        prep.push_back("run.save_state_after=" + prepare_after);
        try {
          curves(solver, scene, prep, fmt::format("prep{}", k), xs, {});
        } catch (const std::exception&) {
          if (seed_key.empty() || attempt == 4)
            throw;
          continue;
        }
        states.push_back(state);
        sp.push_back("run.start_from=" + state.string());
        break;
      }
    }
    auto runs = [&](const std::vector<std::string>& base, const std::string& tag) {
      std::vector<std::vector<Run>> r;
      for (int k = 0; k < specimens; ++k) {
        auto all = base;
        all.insert(all.end(), spec[static_cast<size_t>(k)].begin(), spec[static_cast<size_t>(k)].end());
        r.push_back(curves(solver, scene, all, fmt::format("{}{}", tag, k), xs, ys));
      }
      return r;
    };
    auto truth_sets = sets;
    truth_sets.insert(truth_sets.end(), test_sets.begin(), test_sets.end());
    const auto truth = runs(truth_sets, "truth");
    const auto ref = footprints.empty() ? decltype(truth){} : runs(prepare_after.empty() ? ref_sets : sets, "reference");
    for (const auto& st : states)
      fs::remove(st);
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> N(0, 1);
    for (size_t q = 0; q < ys.size(); ++q) {
      const auto& T = [&](int r) -> const Run& { return truth[seed_key.empty() ? 0 : static_cast<size_t>(r)][q]; };
      double ymax = 0;
      for (int r = 0; r < reps; ++r)
        for (double xi : x)
          ymax = std::max(ymax, std::abs(T(r).at(xi)));
      std::vector<std::vector<double>> rep(static_cast<size_t>(reps), std::vector<double>(x.size()));
      for (int r = 0; r < reps; ++r) {
        double e = 0;
        for (size_t i = 0; i < x.size(); ++i) {
          e = i == 0 ? N(rng) : rho * e + std::sqrt(1 - rho * rho) * N(rng);
          const double yi = T(r).at(x[i] + xnoise * N(rng)); // read at a slightly wrong x
          rep[static_cast<size_t>(r)][i] = yi + (floor_ * ymax + rel * std::abs(yi)) * e;
        }
      }
      {
        std::ofstream f(outs[q]);
        f << "# " << title << "\n";
        for (const auto& c : conditions)
          f << "# condition: " << c << "\n";
        if (ys.size() > 1 || ys[0] != "tension.force_per_m")
          f << "# series: x=" << xs << " y=" << ys[q] << "\n";
        if (xnoise > 0)
          f << "# x-noise: " << xnoise * xscale << "\n";
        f << xcol;
        for (int r = 0; r < reps; ++r)
          f << "," << ycols[q];
        f << "\n";
        for (size_t i = 0; i < x.size(); ++i) {
          f << fmt::format("{:.6g}", x[i] * xscale);
          for (int r = 0; r < reps; ++r)
            f << fmt::format(",{:.6g}", rep[static_cast<size_t>(r)][i] * yscales[q]);
          f << "\n";
        }
      }
      if (!footprints.empty()) {
        // Affected where the hidden settings move the replicates' mean by more than two sigmas of the mean.
        std::ofstream f(footprints[q]);
        f << "x,affected\n";
        for (size_t i = 0; i < x.size(); ++i) {
          double dy = 0, y = 0;
          for (size_t r = 0; r < truth.size(); ++r)
            dy += (truth[r][q].at(x[i]) - ref[r][q].at(x[i])) / static_cast<double>(truth.size()),
                y += truth[r][q].at(x[i]) / static_cast<double>(truth.size());
          f << fmt::format("{:.6g},{}\n", x[i] * xscale,
                           std::abs(dy) > 2 * (floor_ * ymax + rel * std::abs(y)) / std::sqrt(reps) ? 1 : 0);
        }
      }
    }
  } catch (const std::exception& e) {
    std::cerr << e.what() << "\n";
    return 1;
  }
  return 0;
}
