// The granular proof of `postproc diagnose` (issue 7, docs/diagnose.md "Granular proof"): direct
// shear of the aggregate alone (examples/09-diagnose-shear), too slow for CI. For each seed a
// hidden truth is drawn, "measured" curves are generated (synth_measured: other packing seeds,
// three specimens per condition, another time resolution, measurement noise on top; the hidden
// effect assigned after the preparation) at 25 and 50 kPa (shear stress and vertical
// displacement against shear displacement) and held out at 37.5 kPa, and one diagnosis is run
// with the model averaged over four packings prepared once (seeds 3 to 6: seed 2's coarse fill
// does not compact to its layer at 1400 kg/m3). Only this program reads the truth.
// Pass criteria, fixed before the first run (the rib proof's): each in >= 90 % of seeds — the
// flagged region overlaps the truth's footprint, the true effect ranks first, its parameter is
// recovered within max(2 SE, 10 %), held-out error falls, final chi2/dof in [0.5, its limit];
// controls: no hidden effect -> nothing named in >= 90 %; an effect outside the library (softer
// particles) -> "unattributed"; shuffled residuals -> not flagged in >= 90 %.
//   bench_diagnose_shear [--seeds 20] [--controls 4] [--out out/diagnose-shear-proof] [--jobs 2]
// Run from the repository root (the scene's paths are relative to it); prints one line per
// diagnosis and the tallies; exit 0 (a benchmark reports, it does not gate).
#include "../tests/diagnose/proof_criteria.hpp"

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fmt/format.h>
#include <iostream>

namespace fs = std::filesystem;
using namespace proof;

namespace {

struct Truth {
  std::string effect;     // "" : none (or outside the library)
  std::string key;        // the switch, effects.KEY
  double value = 0;
  std::vector<std::string> test_sets; // what the generator assigns after the preparation
};

Truth draw(int seed) {
  std::mt19937_64 rng(7000 + seed);
  std::uniform_real_distribution<double> U(0, 1);
  Truth t;
  t.effect = "rolling_resistance";
  t.key = "rolling_mu";
  t.value = 0.06 + 0.08 * U(rng);
  t.test_sets = {fmt::format("effects.rolling_mu={:.6g}", t.value)};
  return t;
}

struct Case {
  std::string dir, error;
  std::vector<std::string> measured, holdout;
  std::map<std::string, std::string> footprint; // measured curve -> its footprint
};

const char* kStresses[] = {"25", "50", "37.5"}; // the last held out

Case make_case(const std::string& dir, const Truth& t, int seed) {
  Case c;
  c.dir = dir;
  fs::create_directories(dir);
  auto gen = [&](const std::string& s) {
    std::string cmd = std::string(SYNTH_EXE) + " --solver " + SOLVER_EXE + " --scene " + SHEAR_SCENE +
                      " --x-series shear.displacement --x-column 'shear displacement [mm]' --x-scale 1e3 --x0 5e-4"
                      " --x1 4.75e-3 --points 18 --x-noise 2e-5 --rel 0.01 --floor 0.005 --rho 0.5 --replicates 3"
                      " --replicate-seed-key protocol.seed --set run.dt_safety=0.35 --prepare-after normal.load"
                      " --title 'direct shear, aggregate alone' --y-series shear.stress --y-column 'shear stress [kPa]'"
                      " --y-scale 1e-3 --y-series shear.vertical --y-column 'vertical displacement [mm]' --y-scale 1e3";
    cmd += fmt::format(" --first-seed {} --noise-seed {}", 1000 + 3 * seed, 100 * seed + std::atoi(s.c_str()));
    for (const auto& x : t.test_sets)
      cmd += " --test-set " + x;
    cmd += fmt::format(" --condition protocol.normal_stress={}kPa -o {d}/tau{s}.csv -o {d}/dz{s}.csv --footprint "
                       "{d}/ftau{s}.csv --footprint {d}/fdz{s}.csv",
                       s, fmt::arg("d", dir), fmt::arg("s", s));
    return std::system((cmd + " >" + dir + "/gen" + s + ".log 2>&1").c_str()) == 0;
  };
  const auto ok = in_pairs(3, [&](int k) { return gen(kStresses[k]); });
  for (int k = 0; k < 3; ++k) {
    if (!ok[static_cast<size_t>(k)])
      c.error = "generator failed: see " + dir + "/gen" + kStresses[k] + ".log";
    for (const char* q : {"tau", "dz"}) {
      const std::string m = fmt::format("{}/{}{}.csv", dir, q, kStresses[k]);
      (k < 2 ? c.measured : c.holdout).push_back(m);
      c.footprint[m] = fmt::format("{}/f{}{}.csv", dir, q, kStresses[k]);
    }
  }
  return c;
}

std::map<std::string, std::string> diagnose(const Case& c, const std::string& states, int jobs, bool plots) {
  if (!c.error.empty())
    return {{"error", c.error}};
  std::string cmd = std::string(POSTPROC_EXE) + " diagnose --scene " + SHEAR_SCENE + " --solver " + SOLVER_EXE +
                    " --fit contact.agg.mu=0.2:1.0:0.55 --packings 4 --first-seed 3 --prepare-after normal.load --states " + states +
                    " --x shear.displacement --y shear.stress --top 2 -q" + fmt::format(" --jobs {}", jobs) +
                    (plots ? "" : " --no-plots");
  for (const auto& m : c.measured)
    cmd += " --measured " + m;
  for (const auto& m : c.holdout)
    cmd += " --holdout " + m;
  cmd += " -o " + c.dir + "/report >" + c.dir + "/diagnose.log 2>&1";
  if (std::system(cmd.c_str()) != 0)
    return {{"error", "diagnose failed: see " + c.dir + "/diagnose.log"}};
  return read_kv(c.dir + "/report/verdict.csv");
}

struct Tally {
  int n = 0, overlap = 0, first = 0, recovered = 0, heldout = 0, chi2 = 0, named = 0, shuffled = 0, errors = 0;
};

} // namespace

int main(int argc, char** argv) {
  CLI::App app{"the granular proof of postproc diagnose (direct shear)"};
  int seeds = 20, controls = 4, jobs = 2, first = 0;
  std::string out = "out/diagnose-shear-proof";
  app.add_option("--seeds", seeds, "noise seeds of the proof")->capture_default_str();
  app.add_option("--first", first, "the first seed")->capture_default_str();
  app.add_option("--controls", controls, "seeds of each negative control (no effect; outside the library)")->capture_default_str();
  app.add_option("--jobs", jobs, "solver runs at a time")->capture_default_str();
  app.add_option("--out", out)->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  const std::string states = out + "/states"; // the model's packings: the same for every seed
  fs::create_directories(states);
  const auto t0 = std::chrono::steady_clock::now();
  auto minutes = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / 60; };
  std::ofstream csv(out + "/proof.csv");
  csv << "case,seed,truth,true_value,verdict,effects,rank1,got,se,chi2_dof,limit,overlap,heldout_falls\n";

  Tally t;
  for (int s = first; s < first + seeds; ++s) {
    const Truth tr = draw(s);
    const Case c = make_case(fmt::format("{}/proof{}", out, s), tr, s);
    const auto v = diagnose(c, states, jobs, s == first);
    if (v.count("error") || !v.count("verdict")) {
      ++t.errors;
      std::cout << fmt::format("  seed {:2}: {}\n", s, v.count("error") ? v.at("error") : "no verdict");
      continue;
    }
    ++t.n;
    const bool overlap = v.count("flag_curve") && flag_overlaps(v, c.footprint.count(v.at("flag_curve")) ? c.footprint.at(v.at("flag_curve")) : "");
    const bool first1 = v.at("rank.1") == tr.effect;
    const double got = num(v, "improved.effects." + tr.key), se = num(v, "improved_se.effects." + tr.key);
    const bool recovered = v.count("improved_effect") && v.at("improved_effect") == tr.effect &&
                           std::abs(got - tr.value) <= std::max(2 * se, 0.1 * tr.value);
    const bool held = num(v, "improved_heldout_chi2_point") < num(v, "baseline_heldout_chi2_point");
    const double chi = num(v, "improved_chi2_dof");
    const bool near1 = chi >= 0.5 && chi <= num(v, "chi2_dof_limit");
    const bool named = v.at("verdict") == "named" && v.at("effects") == tr.effect;
    const bool shuf = shuffled_flagged(c.dir + "/report/curves-tau25.csv", s);
    t.overlap += overlap, t.first += first1, t.recovered += recovered, t.heldout += held, t.chi2 += near1, t.named += named,
        t.shuffled += shuf;
    std::cout << fmt::format("  seed {:2}: {} = {:.4g}: verdict {} {}; first {}; got {:.4g} ± {:.2g}; chi2/dof {:.2f} "
                             "(limit {:.2f}); flag overlaps {}; held-out falls {}; shuffled flagged {} [{:.0f} min]\n",
                             s, tr.key, tr.value, v.at("verdict"), v.count("effects") ? v.at("effects") : "", v.at("rank.1"),
                             got, se, chi, num(v, "chi2_dof_limit"), overlap, held, shuf, minutes());
    std::cout.flush();
    csv << fmt::format("proof,{},{},{:.6g},{},{},{},{:.6g},{:.3g},{:.4g},{:.4g},{},{}\n", s, tr.effect, tr.value,
                       v.at("verdict"), v.count("effects") ? v.at("effects") : "", v.at("rank.1"), got, se, chi,
                       num(v, "chi2_dof_limit"), overlap, held);
    csv.flush();
  }
  std::cout << fmt::format("diagnose proof (direct shear, {} seeds, {} errors): flagged region overlaps {}/{}, true effect "
                           "first {}/{}, parameter recovered {}/{}, held-out error falls {}/{}, chi2/dof near 1 {}/{}, "
                           "named {}/{}; shuffled residuals flagged {}/{}\n",
                           t.n, t.errors, t.overlap, t.n, t.first, t.n, t.recovered, t.n, t.heldout, t.n, t.chi2, t.n,
                           t.named, t.n, t.shuffled, t.n);

  // Negative controls: nothing hidden; softer particles (outside the library: the contact
  // modulus is not a candidate and not fitted).
  struct Control {
    const char* name;
    std::vector<std::string> sets;
    const char* expect;
  };
  const std::vector<Control> cs = {{"none", {}, "none"}, {"outside", {"contact.agg.emod=6e2MPa"}, "unattributed"}};
  for (const auto& ctl : cs) {
    int ok = 0, n = 0;
    for (int s = 0; s < controls; ++s) {
      Truth tr;
      tr.test_sets = ctl.sets;
      const Case c = make_case(fmt::format("{}/{}{}", out, ctl.name, s), tr, 500 + s);
      const auto v = diagnose(c, states, jobs, false);
      if (!v.count("verdict")) {
        std::cout << fmt::format("  {} {:2}: {}\n", ctl.name, s, v.count("error") ? v.at("error") : "no verdict");
        continue;
      }
      ++n;
      const bool pass = std::string(ctl.expect) == "none" ? v.at("verdict") != "named" && v.at("verdict") != "indistinguishable"
                                                         : v.at("verdict") == ctl.expect;
      ok += pass;
      std::cout << fmt::format("  {} {:2}: verdict {} {}; rank 1 {} [{:.0f} min]\n", ctl.name, s, v.at("verdict"),
                               v.count("effects") ? v.at("effects") : "", v.at("rank.1"), minutes());
      csv << fmt::format("{},{},,,{},{},{},,,{:.4g},{:.4g},,\n", ctl.name, s, v.at("verdict"),
                         v.count("effects") ? v.at("effects") : "", v.at("rank.1"), num(v, "improved_chi2_dof"),
                         num(v, "chi2_dof_limit"));
      csv.flush();
    }
    std::cout << fmt::format("control '{}' (expect {}): {}/{} as expected\n", ctl.name, ctl.expect, ok, n);
  }
  std::cout << fmt::format("total {:.0f} min\n", minutes());
  return 0;
}
