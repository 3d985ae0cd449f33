// The parts of the diagnose workflow on synthetic input with known answers (the scan, Holm, the
// score test, the noise model, the measured-curve reader) and its command line on bad input.
#include "interlock/core/error.hpp"
#include "interlock/postproc/diagnose/diagnose.hpp"
#include "interlock/postproc/diagnose/measured.hpp"
#include "interlock/postproc/diagnose/stats.hpp"
#include "../unit/cli_helpers.hpp"

#include <catch2/catch.hpp>
#include <fmt/format.h>
#include <random>

using namespace interlock::postproc::diagnose;
using Catch::Matchers::Contains;

namespace {
std::string write(const std::string& name, const std::string& text) {
  const auto p = (cli_dir() / name).string();
  std::ofstream(p) << text;
  return p;
}
} // namespace

TEST_CASE("scan: a shifted window is found with its sign, white noise and its shuffles are not flagged", "[diagnose]") {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> N(0, 1);
  std::vector<double> w(40);
  for (auto& x : w)
    x = N(rng);
  const Window none = scan(w, 999, 1);
  CHECK(none.p > 0.01);
  for (size_t i = 20; i <= 29; ++i)
    w[i] -= 2.0; // model below the data over points 20..29
  const Window hit = scan(w, 999, 1);
  CHECK(hit.p < 0.01);
  CHECK(hit.sign == -1);
  CHECK(hit.a >= 18);
  CHECK(hit.a <= 21);
  CHECK(hit.b >= 28);
  CHECK(hit.b <= 31);
  std::shuffle(w.begin(), w.end(), rng); // the same values, no order: a big residual is not a structure
  CHECK(scan(w, 999, 1).p > 0.01);
}

TEST_CASE("holm: step-down adjustment", "[diagnose]") {
  const auto a = holm({0.01, 0.04, 0.03});
  CHECK(a[0] == Approx(0.03));
  CHECK(a[2] == Approx(0.06));
  CHECK(a[1] == Approx(0.06));
}

TEST_CASE("score: what a baseline parameter explains is projected out, one-sided probes count one way", "[diagnose]") {
  Eigen::VectorXd x = Eigen::VectorXd::LinSpaced(30, 0, 1);
  Eigen::MatrixXd J(30, 1);
  J.col(0) = x; // the baseline: a slope
  Eigen::VectorXd s = x.array().square(); // the effect: curvature
  // Residual (model - data) = -0.5 x^2 + 3 x: the effect at c = +0.5 explains all but the slope.
  Eigen::VectorXd r = -0.5 * s + 3 * x;
  Eigen::VectorXd sp = s - J * J.colPivHouseholderQr().solve(s);
  CHECK(score(r, J, s, false) == Approx(0.25 * sp.squaredNorm()).epsilon(1e-9));
  CHECK(score(r, J, x, true) == Approx(0).margin(1e-12)); // the slope itself: nothing new
  CHECK(score(-r, J, s, false) == 0);                       // the wrong way for a one-sided effect
  CHECK(score(-r, J, s, true) == Approx(0.25 * sp.squaredNorm()).epsilon(1e-9));
}

TEST_CASE("noise model: a, b and rho recovered from replicates of known heteroscedastic AR(1) noise", "[diagnose]") {
  Measured m;
  std::mt19937_64 rng(11);
  std::normal_distribution<double> N(0, 1);
  const double a = 2, b = 0.03, rho = 0.5;
  const int n = 400, reps = 4;
  std::vector<std::vector<double>> e(reps, std::vector<double>(n));
  for (auto& row : e)
    for (int i = 0; i < n; ++i)
      row[i] = i == 0 ? N(rng) : rho * row[i - 1] + std::sqrt(1 - rho * rho) * N(rng);
  for (int i = 0; i < n; ++i) {
    const double y = 1000.0 * i / n;
    m.x.push_back(i);
    m.y.emplace_back();
    for (int r = 0; r < reps; ++r)
      m.y.back().push_back(y + (a + b * y) * e[r][i]);
  }
  m.path = "synthetic";
  const Noise ns = estimate_noise(m);
  CHECK(ns.a == Approx(a).epsilon(0.25));
  CHECK(ns.b == Approx(b).epsilon(0.1));
  CHECK(ns.rho == Approx(rho).margin(0.08));
  CHECK(ns.sigma_mean[n / 2] == Approx((a + b * 500) / 2).epsilon(0.1));
}

TEST_CASE("measured curves: units, replicates, conditions and noise lines read, bad files named", "[diagnose]") {
  const auto ok = read_measured(write("m_ok.csv", "# condition: protocol.strain_rate=2\n# x-noise: 0.01\n"
                                                  "strain [%],force [kN/m],force [kN/m]\n1,10,11\n2,20,\n3,30,31\n"));
  CHECK(ok.x[1] == Approx(0.02));
  CHECK(ok.y[1].size() == 1);
  CHECK(ok.y[2][1] == Approx(31e3));
  CHECK(ok.conditions == std::vector<std::string>{"protocol.strain_rate=2"});
  CHECK(ok.x_noise == Approx(1e-4));
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"strain,force [kN/m]\n1,2\n2,3\n3,4\n", "unit"},
      {"strain [-],force [kN/m]\n1,2\n2,nan\n3,4\n", "nan"},
      {"strain [-],force [kN/m]\n1,2\n1,3\n3,4\n", "increase"},
      {"strain [-],force [kN/m],stress [kPa]\n1,2,3\n", "replicates"},
      {"strain [-],force [kN/m]\n1,2\n2,3\n", "at least 3"},
      {"strain [-],force [furlong]\n1,2\n2,3\n3,4\n", "furlong"},
      {"strain [-],force [kN/m]\n1,0\n2,0\n3,0\n", "zero"}};
  for (size_t k = 0; k < bad.size(); ++k) {
    INFO(bad[k].first);
    const auto p = write(fmt::format("m_bad{}.csv", k), bad[k].first);
    CHECK_THROWS_WITH(make_curve(read_measured(p), false), Contains(bad[k].second) && Contains(p));
  }
  CHECK_THROWS_WITH(read_measured((cli_dir() / "absent.csv").string()), Contains("absent.csv"));
}

TEST_CASE("fit parameters: KEY=LO:HI[:START] parsed, bad ones named", "[diagnose]") {
  const auto p = parse_fit_param("grid.g.bond_emod_scale=0.3:3:1");
  CHECK(p.key == "grid.g.bond_emod_scale");
  CHECK(p.start == 1);
  for (const char* b : {"grid.g.x", "k=1", "k=2:1", "k=a:b", "k=0:1:2", "k=0:nan"})
    CHECK_THROWS_WITH(parse_fit_param(b), Contains("--fit"));
}

TEST_CASE("postproc diagnose: bad input is one line naming it, non-zero, nothing written", "[diagnose][cli]") {
  const auto good = write("d_m.csv", "strain [-],force [kN/m]\n0.01,1\n0.02,2\n0.03,3\n");
  const auto out = (cli_dir() / "d_out").string();
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"--scene " + (cli_dir() / "none.toml").string() + " --measured " + good + " --fit a.b=0:1", "none.toml"},
      {"--scene " + std::string(RIB_SCENE) + " --measured " + (cli_dir() / "nofile.csv").string() + " --fit a.b=0:1", "nofile.csv"},
      {"--scene " + std::string(RIB_SCENE) + " --measured " + good + " --fit grid.g.bond_emod_scale=3:1", "LO < HI"},
      {"--scene " + std::string(RIB_SCENE) + " --measured " + good + " --fit grid.g.bond_emod_scale=0.3:3 --candidates magic",
       "magic"},
      {"--scene " + std::string(RIB_SCENE) + " --measured " + good, "--fit"}};
  for (const auto& [args, what] : cases) {
    INFO(args);
    const auto r = run_tool(POSTPROC_EXE, "diagnose " + args + " -o " + out);
    CHECK(r.code != 0);
    CHECK_THAT(r.err, Contains(what));
    CHECK(lines(r.err) == 1);
    CHECK_FALSE(std::filesystem::exists(out + "/verdict.csv"));
  }
}

namespace {
// Twenty balls dropped on a floor: a cheap scene whose response depends on the placement seed.
std::string drop_scene() {
  return write("drop.toml", "[run]\nduration = \"0.08 s\"\nseries_interval = \"1 ms\"\n"
                            "[material.agg]\ndensity = 2650\n[material.wall]\ndensity = 7800\n[contact.default]\nemod = \"1e2 MPa\"\nmu = 0.5\n"
                            "[wall.floor]\npoint = \"0 0 0\"\nnormal = \"0 0 1\"\n"
                            "[spheres.s]\ncount = 20\nradius = \"5 mm\"\nregion_lo = \"0 0 0.01\"\n"
                            "region_hi = \"0.05 0.05 0.06\"\nseed = 1\n");
}
Measured energy_curve() {
  Measured m;
  m.path = "drop";
  m.x = {0.02, 0.05, 0.08};
  m.x_series = "time";
  m.y_series = "kinetic_energy";
  return m;
}
} // namespace

TEST_CASE("forward model over packings: the mean of the seeds' runs, the variance of that mean", "[diagnose]") {
  const auto scene = drop_scene();
  const auto m = energy_curve();
  Packings pk;
  pk.count = 3;
  pk.first_seed = 4;
  pk.seed_key = "spheres.s.seed";
  ForwardModel fm(SOLVER_EXE, scene, "", "", (cli_dir() / "fm_pk").string(), 2, pk);
  fm.setup({}, {m});
  const auto p = fm.predict({}, {m});
  REQUIRE(p.ok);
  // The same three runs one by one, the seed as an ordinary override.
  ForwardModel one(SOLVER_EXE, scene, "", "", (cli_dir() / "fm_one").string(), 1);
  std::vector<std::vector<double>> ys;
  for (int s = 4; s <= 6; ++s)
    ys.push_back(one.predict({fmt::format("spheres.s.seed={}", s)}, {m}).y[0]);
  for (size_t i = 0; i < m.x.size(); ++i) {
    const double mean = (ys[0][i] + ys[1][i] + ys[2][i]) / 3;
    double var = 0;
    for (const auto& y : ys)
      var += (y[i] - mean) * (y[i] - mean) / 6; // sample variance / K
    CHECK(p.y[0][i] == Approx(mean).epsilon(1e-12));
    CHECK(p.var[0][i] == Approx(var).epsilon(1e-9));
  }
  CHECK(p.var[0][2] > 0); // the seeds differ once the balls land
  CHECK(fm.runs() == 3);  // cached: a second prediction runs nothing
  fm.predict({}, {m});
  CHECK(fm.runs() == 3);
}

TEST_CASE("noise: the model's packing variance joins the sigma of the mean in quadrature", "[diagnose]") {
  Noise n;
  n.sigma_mean = {3, 3, 3};
  add_model_spread(n, {16, 0, 16});
  CHECK(n.sigma_mean[0] == Approx(5));
  CHECK(n.sigma_mean[1] == Approx(3));
  CHECK(n.model_sd == Approx(4)); // the median SD
}

TEST_CASE("postproc diagnose: a packing preparation that fails is one line naming it", "[diagnose][cli]") {
  const auto good = write("p_m.csv", "strain [-],force [kN/m]\n0.01,1\n0.02,2\n0.03,3\n");
  const auto out = (cli_dir() / "p_out").string();
  auto r = run_tool(POSTPROC_EXE, "diagnose --scene " + std::string(RIB_SCENE) + " --measured " + good +
                                      " --fit grid.g.bond_emod_scale=0.3:3 --packings 2 --prepare-after no.such.stage -q -o " + out);
  CHECK(r.code != 0);
  CHECK_THAT(r.err, Contains("preparing packing") && Contains("no.such.stage"));
  CHECK(lines(r.err) == 1);
  r = run_tool(POSTPROC_EXE, "diagnose --scene " + std::string(RIB_SCENE) + " --measured " + good +
                                 " --fit grid.g.bond_emod_scale=0.3:3 --packings 0 -o " + out);
  CHECK(r.code != 0);
  CHECK_THAT(r.err, Contains("--packings"));
  CHECK_FALSE(std::filesystem::exists(out + "/verdict.csv"));
}
