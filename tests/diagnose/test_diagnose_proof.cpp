// The proof of the diagnose workflow on the rib tension test (docs/diagnose.md "Proof"). Pass
// criteria fixed before any result was looked at: over 20 noise seeds with a hidden effect of
// the library (softening, breakage or viscosity at random true values) the flagged region
// overlaps the truth's footprint, the true effect ranks first, its switch parameter is
// recovered within max(2 SE, 10 %), the held-out chi2 falls and the final chi2/dof lies in
// [0.5, its 3-sigma limit] — each in at least 90 % of seeds. Negative controls: no hidden effect
// -> nothing named in at least 90 % of 20 seeds; an effect outside the library (strain
// hardening) -> "unattributed"; a confounded pair (viscosity and prestrain at one rate) ->
// "indistinguishable"; shuffled residuals -> not flagged in at least 90 %.
#include "interlock/postproc/diagnose/stats.hpp"
#include "proof_helpers.hpp"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <iterator>

using namespace proof;

namespace {

const int kSeeds = 20;

Truth draw(int seed) {
  std::mt19937_64 rng(9000 + seed);
  std::uniform_real_distribution<double> U(0, 1);
  Truth t;
  t.scale = 0.7 + 0.7 * U(rng);
  switch (seed % 3) {
  case 0:
    t.effect = "bond_softening";
    t.values = {{"softening_lambda", 0.5 + 0.3 * U(rng)}, {"softening_onset", 0.015 + 0.02 * U(rng)}};
    break;
  case 1:
    t.effect = "bond_breakage";
    t.values = {{"bond_strength", 0.035 + 0.025 * U(rng)}};
    break;
  default:
    t.effect = "bond_viscosity";
    t.values = {{"bond_viscosity", 0.002 + 0.003 * U(rng)}};
  }
  return t;
}

struct Tally {
  int n = 0, overlap = 0, first = 0, recovered = 0, heldout = 0, chi2 = 0, named = 0, shuffled_flagged = 0;
};

void report(const Tally& t) {
  std::cout << fmt::format("diagnose proof (rib tension, {} seeds): flagged region overlaps {}/{}, true effect first "
                           "{}/{}, parameter recovered {}/{}, held-out error falls {}/{}, chi2/dof near 1 {}/{}, named "
                           "{}/{}; shuffled residuals flagged {}/{}\n",
                           t.n, t.overlap, t.n, t.first, t.n, t.recovered, t.n, t.heldout, t.n, t.chi2, t.n, t.named, t.n,
                           t.shuffled_flagged, t.n);
}

} // namespace

TEST_CASE("diagnose proof, rib tension: a hidden effect is flagged, ranked first and recovered over 20 noise seeds",
          "[diagnose][proof]") {
  const auto grid = rib_grid("proof_grid.h5");
  struct Result {
    Truth truth;
    Case c;
    std::map<std::string, std::string> v;
  };
  const auto results = in_pairs(kSeeds, [&](int s) {
    Result r;
    r.truth = draw(s);
    r.c = make_case(fmt::format("proof{}", s), r.truth, grid, 100 + s);
    r.v = diagnose(r.c, grid, r.c.dir + "/out", "--top 2"); // the true effect is first by score: CI time
    return r;
  });
  Tally t;
  for (int s = 0; s < kSeeds; ++s) {
    const auto& [truth, c, v] = results[static_cast<size_t>(s)];
    INFO((v.count("error") ? v.at("error") : std::string()));
    REQUIRE(v.count("verdict") == 1);
    const std::string out = c.dir + "/out";
    ++t.n;
    const bool overlap = flag_overlaps(v, c.footprint);
    const bool first = v.at("rank.1") == truth.effect;
    const std::string key = "improved.effects." + truth.values[0].first;
    const double got = num(v, key), se = num(v, "improved_se.effects." + truth.values[0].first), want = truth.values[0].second;
    const bool recovered = v.count("improved_effect") && v.at("improved_effect") == truth.effect &&
                           std::abs(got - want) <= std::max(2 * se, 0.1 * std::abs(want));
    const bool held = num(v, "improved_heldout_chi2_point") < num(v, "baseline_heldout_chi2_point");
    const double chi = num(v, "improved_chi2_dof");
    const bool near1 = chi >= 0.5 && chi <= num(v, "chi2_dof_limit");
    const bool named = v.at("verdict") == "named" && v.at("effects") == truth.effect;
    t.overlap += overlap, t.first += first, t.recovered += recovered, t.heldout += held, t.chi2 += near1, t.named += named;
    t.shuffled_flagged += shuffled_flagged(out + "/curves-rib_md.csv", s);
    std::cout << fmt::format("  seed {:2}: {} {} = {:.4g} (scale {:.3f}): verdict {} {}; got {:.4g} ± {:.2g}; chi2/dof "
                             "{:.2f}; flag {} {}; first {}\n",
                             s, truth.effect, truth.values[0].first, want, truth.scale, v.at("verdict"), v.at("effects"), got,
                             se, chi, overlap, held, first);
  }
  report(t);
  const int need = (9 * kSeeds + 9) / 10; // 90 %
  CHECK(t.overlap >= need);
  CHECK(t.first >= need);
  CHECK(t.recovered >= need);
  CHECK(t.heldout >= need);
  CHECK(t.chi2 >= need);
  CHECK(t.named >= need);
  CHECK(t.shuffled_flagged <= kSeeds / 10);
}

TEST_CASE("diagnose control: no hidden effect, nothing named (20 noise seeds)", "[diagnose][control]") {
  const auto grid = rib_grid("none_grid.h5");
  const auto vs = in_pairs(kSeeds, [&](int s) {
    Truth t;
    std::mt19937_64 rng(500 + s);
    t.scale = 0.7 + 0.7 * std::uniform_real_distribution<double>(0, 1)(rng);
    const auto c = make_case(fmt::format("none{}", s), t, grid, 300 + s);
    return diagnose(c, grid, c.dir + "/out");
  });
  int named = 0;
  for (int s = 0; s < kSeeds; ++s) {
    const auto& v = vs[static_cast<size_t>(s)];
    INFO((v.count("error") ? v.at("error") : std::string()));
    REQUIRE(v.count("verdict") == 1);
    named += v.at("verdict") == "named" || v.at("verdict") == "indistinguishable";
    std::cout << fmt::format("  none seed {:2}: verdict {} {} (baseline chi2/dof {:.2f})\n", s, v.at("verdict"),
                             v.at("effects"), num(v, "baseline_chi2_dof"));
  }
  std::cout << fmt::format("diagnose control, no hidden effect: named {}/{}\n", named, kSeeds);
  CHECK(named <= kSeeds / 10);
}

TEST_CASE("diagnose control: an effect outside the library (strain hardening) is unattributed", "[diagnose][control]") {
  const auto model = rib_grid("hard_model.h5");
  const int n = 4;
  // The hardened grids first, on this thread (HDF5 writes are not thread-safe).
  std::vector<std::string> grids, what;
  std::vector<double> scales;
  for (int s = 0; s < n; ++s) {
    std::mt19937_64 rng(700 + s);
    std::uniform_real_distribution<double> U(0, 1);
    const double l2 = 1.3 + 0.3 * U(rng), eps = 0.015 + 0.015 * U(rng);
    grids.push_back(rib_grid(fmt::format("hard{}.h5", s),
                             {{"bond.md.soft-eps1", fmt::format("{}", eps)}, {"bond.md.soft-l2", fmt::format("{}", l2)},
                              {"bond.md.soft-l3", fmt::format("{}", l2)}, {"bond.cmd.soft-eps1", fmt::format("{}", eps)},
                              {"bond.cmd.soft-l2", fmt::format("{}", l2)}, {"bond.cmd.soft-l3", fmt::format("{}", l2)}}));
    scales.push_back(0.8 + 0.4 * U(rng));
    what.push_back(fmt::format("hardening x{:.2f} at {:.3f}", l2, eps));
  }
  const auto vs = in_pairs(n, [&](int s) {
    Truth t;
    t.scale = scales[static_cast<size_t>(s)];
    const auto c = make_case(fmt::format("hard{}", s), t, grids[static_cast<size_t>(s)], 400 + s);
    auto v = diagnose(c, model, c.dir + "/out");
    v["truth"] = what[static_cast<size_t>(s)];
    return v;
  });
  int unattributed = 0;
  for (const auto& v : vs) {
    INFO((v.count("error") ? v.at("error") : std::string()));
    REQUIRE(v.count("verdict") == 1);
    unattributed += v.at("verdict") == "unattributed";
    std::cout << fmt::format("  {}: verdict {} {}\n", v.at("truth"), v.at("verdict"), v.at("effects"));
  }
  std::cout << fmt::format("diagnose control, effect outside the library: unattributed {}/{}\n", unattributed, n);
  CHECK(unattributed == n);
}

// The pair: a viscous bond term whose relaxation ends within the grip's ramp, and a prestrain:
// at one strain rate both add the same constant force. Without a curve at another rate the data
// cannot tell them apart. (A first choice, prestrain against a softening whose onset lies before
// the first point, was separated by BIC's penalty on softening's second parameter: prestrain,
// the truth, was named in 4 of 5 seeds.)
TEST_CASE("diagnose control: a confounded pair (viscosity, prestrain at one rate) is indistinguishable", "[diagnose][control]") {
  const auto grid = rib_grid("conf_grid.h5");
  const int n = 4;
  const auto vs = in_pairs(n, [&](int s) {
    std::mt19937_64 rng(800 + s);
    std::uniform_real_distribution<double> U(0, 1);
    Truth t;
    t.scale = 0.7 + 0.6 * U(rng);
    t.effect = "bond_viscosity";
    t.values = {{"bond_viscosity", 0.0015 + 0.0015 * U(rng)}};
    const auto c = make_case(fmt::format("conf{}", s), t, grid, 600 + s, false);
    auto v = diagnose(c, grid, c.dir + "/out");
    v["truth"] = fmt::format("viscosity {:.4f} s", t.values[0].second);
    return v;
  });
  int ok = 0;
  for (const auto& v : vs) {
    INFO((v.count("error") ? v.at("error") : std::string()));
    REQUIRE(v.count("verdict") == 1);
    const std::string e = v.at("effects");
    ok += v.at("verdict") == "indistinguishable" && e.find("bond_viscosity") != std::string::npos &&
          e.find("bond_prestrain") != std::string::npos;
    std::cout << fmt::format("  {}: verdict {} {}\n", v.at("truth"), v.at("verdict"), e);
  }
  std::cout << fmt::format("diagnose control, confounded pair: indistinguishable {}/{}\n", ok, n);
  CHECK(ok == n);
}

TEST_CASE("diagnose: a baseline parameter pressed against its bound is reported", "[diagnose][cli]") {
  // The shipped demo curves want a bond modulus scale near 1.15; allowed at most 0.5.
  const auto grid = rib_grid("bound_grid.h5");
  const std::string out = (cli_dir() / "bound").string();
  const std::string cmd = std::string(POSTPROC_EXE) + " diagnose --scene " + RIB_SCENE + " --set grid.g.file=" + grid +
                          " --measured " + DATA_DIR + "/diagnose/rib_md.csv --fit grid.g.bond_emod_scale=0.3:0.5:0.4 --solver " +
                          SOLVER_EXE + " --candidates bond_breakage --top 1 --max-evals 10 --no-plots -q -o " + out;
  REQUIRE(std::system(cmd.c_str()) == 0);
  const auto v = read_kv(out + "/verdict.csv");
  CHECK(num(v, "baseline.grid.g.bond_emod_scale") == Approx(0.5).epsilon(0.01));
  CHECK(v.at("baseline_at_bound") == "grid.g.bond_emod_scale");
  std::ifstream md(out + "/report.md");
  const std::string text((std::istreambuf_iterator<char>(md)), {});
  CHECK_THAT(text, Catch::Matchers::Contains("against its bound"));
}
