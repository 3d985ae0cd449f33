// The diagnose workflow (docs/diagnose.md). Decision rules, fixed before any result was seen:
// a curve is flagged when the Holm-adjusted permutation p of its residual scan is below alpha
// or the fit's chi2/dof exceeds its 3-sigma limit; a candidate is supported when its refit
// improves chi2 by more than 10.83 (likelihood ratio, p < 0.001 for one parameter), lowers BIC
// by more than 6, does not raise the held-out chi2, and its switch is more than 2 standard errors
// from the null; evidence = BIC + held-out chi2; two supported candidates within 6 of each other
// are indistinguishable (all within 6 of the best are named); the best is named only when its refit is consistent with the noise
// (chi2/dof within the limit, nothing flagged), otherwise the discrepancy is unattributed.
#include "interlock/postproc/diagnose/diagnose.hpp"

#include "interlock/core/error.hpp"
#include "interlock/postproc/diagnose/forward.hpp"
#include "interlock/postproc/diagnose/library.hpp"
#include "interlock/postproc/diagnose/report.hpp"
#include "interlock/postproc/diagnose/stats.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <iostream>
#include <unistd.h>

namespace interlock::postproc::diagnose {
namespace fs = std::filesystem;

FitParam parse_fit_param(const std::string& text) {
  const auto eq = text.find('=');
  FitParam p;
  if (eq == std::string::npos)
    fail("--fit", "value", text, "expected SECTION.KEY=LO:HI[:START], e.g. grid.g.bond_emod_scale=0.3:3");
  p.key = text.substr(0, eq);
  std::vector<double> v;
  size_t at = eq + 1;
  while (at <= text.size()) {
    const auto c = text.find(':', at);
    const std::string num = text.substr(at, c == std::string::npos ? std::string::npos : c - at);
    char* end = nullptr;
    const double x = std::strtod(num.c_str(), &end);
    if (num.empty() || *end != 0 || !std::isfinite(x))
      fail("--fit", p.key, text.substr(eq + 1), "bounds must be finite numbers LO:HI[:START]");
    v.push_back(x);
    if (c == std::string::npos)
      break;
    at = c + 1;
  }
  if (v.size() < 2 || v.size() > 3 || !(v[0] < v[1]))
    fail("--fit", p.key, text.substr(eq + 1), "expected LO:HI[:START] with LO < HI");
  p.lo = v[0], p.hi = v[1];
  p.start = v.size() == 3 ? v[2] : (p.log() ? std::sqrt(p.lo * p.hi) : 0.5 * (p.lo + p.hi));
  if (p.start < p.lo || p.start > p.hi)
    fail("--fit", p.key, text.substr(eq + 1), "START must lie within LO:HI");
  p.null_value = p.start;
  return p;
}

namespace {

Sets to_sets(const Sets& base, const std::vector<FitParam>& ps, const std::vector<double>& v) {
  Sets s = base;
  for (size_t k = 0; k < ps.size(); ++k)
    s.push_back(fmt::format("{}={:.9g}", ps[k].key, v[k]));
  return s;
}

// Whitened residuals of `curves` for each value vector (concatenated over the curves).
struct Evaluator {
  ForwardModel& fm;
  const Sets& base;
  std::vector<Prediction> predict(const std::vector<FitParam>& ps, const std::vector<std::vector<double>>& vals,
                                  const std::vector<Curve>& curves) {
    std::vector<Sets> sets;
    for (const auto& v : vals)
      sets.push_back(to_sets(base, ps, v));
    std::vector<Measured> ms;
    for (const auto& c : curves)
      ms.push_back(c.m);
    return fm.predict_batch(sets, ms);
  }
  Residuals residuals(const std::vector<FitParam>& ps, const std::vector<Curve>& curves) {
    return [this, ps, &curves](const std::vector<std::vector<double>>& vals) {
      std::vector<Eigen::VectorXd> out;
      for (const auto& p : predict(ps, vals, curves)) {
        if (!p.ok) {
          out.emplace_back();
          continue;
        }
        std::vector<double> all;
        for (size_t c = 0; c < curves.size(); ++c) {
          const auto w = whiten(p.y[c], curves[c].m, curves[c].n);
          all.insert(all.end(), w.begin(), w.end());
        }
        out.push_back(Eigen::Map<Eigen::VectorXd>(all.data(), static_cast<Eigen::Index>(all.size())));
      }
      return out;
    };
  }
};

// Splits a concatenated whitened residual back into curves.
std::vector<std::vector<double>> split(const Eigen::VectorXd& r, const std::vector<Curve>& curves) {
  std::vector<std::vector<double>> out;
  Eigen::Index at = 0;
  for (const auto& c : curves) {
    const auto n = static_cast<Eigen::Index>(c.m.x.size());
    out.emplace_back(r.data() + at, r.data() + at + n);
    at += n;
  }
  return out;
}

std::vector<Window> localise(const Eigen::VectorXd& r, const std::vector<Curve>& curves, int perms) {
  std::vector<Window> w;
  std::vector<double> p;
  std::uint64_t seed = 20261215;
  for (const auto& part : split(r, curves)) {
    w.push_back(scan(part, perms, seed++));
    p.push_back(w.back().p);
  }
  const auto adj = holm(p);
  for (size_t k = 0; k < w.size(); ++k)
    w[k].p_adjusted = adj[k];
  return w;
}

bool any_flagged(const std::vector<Window>& w, double alpha) {
  return std::any_of(w.begin(), w.end(), [&](const Window& x) { return x.p_adjusted < alpha; });
}

double chi2_of(const Prediction& p, const std::vector<Curve>& curves) {
  if (!p.ok)
    return HUGE_VAL;
  double c = 0;
  for (size_t k = 0; k < curves.size(); ++k)
    for (double w : whiten(p.y[k], curves[k].m, curves[k].n))
      c += w * w;
  return c;
}

size_t points(const std::vector<Curve>& curves) {
  size_t n = 0;
  for (const auto& c : curves)
    n += c.m.x.size();
  return n;
}

// One grid scan of parameter `sc` around `start` (13 points `spacing` apart in the unit box): each grid point is judged with the first `nb`
// (baseline) parameters moved by their Gauss-Newton step from that point's own sensitivities
// (the linearised profile), so a value that needs the baseline parameters to move is not
// missed. Returns the best point run.
std::vector<double> profile_scan(const Residuals& model, const std::vector<FitParam>& ps, size_t nb, size_t sc,
                                 std::vector<double> start, Eigen::Index n, double spacing) {
  std::vector<std::vector<double>> grid;
  const double u0 = ps[sc].to_unit(start[sc]);
  for (int g = -6; g <= 6; ++g) {
    auto v = start;
    v[sc] = ps[sc].from_unit(u0 + spacing * g);
    grid.push_back(v);
  }
  const auto rs = model(grid);
  std::vector<std::vector<Eigen::VectorXd>> dr(nb);
  std::vector<double> h(nb);
  for (size_t j = 0; j < nb; ++j) {
    auto shifted = grid;
    const double u = ps[j].to_unit(start[j]), du = u > 0.98 ? -0.02 : 0.02;
    for (auto& v : shifted)
      v[j] = ps[j].from_unit(u + du);
    h[j] = shifted[0][j] - grid[0][j];
    dr[j] = model(shifted);
  }
  auto moved = grid;
  for (size_t g = 0; g < rs.size(); ++g) {
    if (rs[g].size() != n)
      continue;
    Eigen::MatrixXd J(n, static_cast<Eigen::Index>(nb));
    bool ok = true;
    for (size_t j = 0; j < nb && ok; ++j) {
      ok = dr[j][g].size() == n && h[j] != 0;
      if (ok)
        J.col(static_cast<Eigen::Index>(j)) = (dr[j][g] - rs[g]) / h[j];
    }
    if (!ok)
      continue;
    const Eigen::VectorXd step = -J.colPivHouseholderQr().solve(rs[g]);
    for (size_t j = 0; j < nb; ++j)
      moved[g][j] = std::clamp(grid[g][j] + step[static_cast<Eigen::Index>(j)], ps[j].lo, ps[j].hi);
  }
  const auto rm = model(moved);
  double best = HUGE_VAL;
  for (size_t g = 0; g < rs.size(); ++g)
    for (const auto* c : {&rs, &rm})
      if ((*c)[g].size() == n && (*c)[g].squaredNorm() < best) {
        best = (*c)[g].squaredNorm();
        start = c == &rs ? grid[g] : moved[g];
      }
  return start;
}

void say(const DiagnoseOptions& o, const std::string& s) {
  if (!o.quiet)
    std::cerr << "diagnose: " << s << "\n";
}

} // namespace

Verdict run_diagnose(const DiagnoseOptions& o, std::vector<std::string>& written) {
  if (o.scene.empty())
    fail("command line", "--scene", "", "name the scene to calibrate");
  if (o.measured.empty())
    fail("command line", "--measured", "", "give at least one measured curve");
  if (!fs::exists(o.scene))
    fail(o.scene, "cannot open scene file");
  std::vector<Curve> in, held;
  for (const auto& p : o.measured)
    in.push_back(make_curve(read_measured(p), false));
  for (const auto& p : o.holdout)
    held.push_back(make_curve(read_measured(p), true));
  std::vector<FitParam> base_ps;
  for (const auto& f : o.fit)
    base_ps.push_back(parse_fit_param(f));
  if (base_ps.empty())
    fail("command line", "--fit", "", "name the model's own parameters to calibrate, e.g. --fit grid.g.bond_emod_scale=0.3:3");
  const auto cands = candidates(o.candidates);
  const fs::path work = fs::temp_directory_path() / fmt::format("interlock-diagnose-{}", ::getpid());
  ForwardModel fm(o.solver.empty() ? default_solver() : o.solver, o.scene, o.x_series, o.y_series, work.string(), o.jobs,
                  o.packings);
  Evaluator ev{fm, o.sets};
  {
    // 1. The noise: the simulation's own spread over packing seeds, at the starting values,
    // joins the measurement's (the packings are prepared with these values).
    std::vector<double> start;
    for (const auto& p : base_ps)
      start.push_back(p.start);
    std::vector<Measured> all;
    for (const auto* set : {&in, &held})
      for (const auto& c : *set)
        all.push_back(c.m);
    if (o.packings.count > 1 || !o.packings.prepare_after.empty())
      say(o, fmt::format("{} packing(s){}", o.packings.count,
                         o.packings.prepare_after.empty() ? "" : ", prepared after '" + o.packings.prepare_after + "'"));
    fm.setup(to_sets(o.sets, base_ps, start), all);
    if (o.packings.count > 1) {
      const auto p0 = ev.predict(base_ps, {start}, in).front();
      const auto h0 = held.empty() ? Prediction{} : ev.predict(base_ps, {start}, held).front();
      if (!p0.ok || (!held.empty() && !h0.ok))
        fail(o.scene, "the model at the starting values", fmt::format("{}", fmt::join(to_sets({}, base_ps, start), " ")),
             "a run failed: the packings' spread cannot be estimated");
      for (size_t k = 0; k < in.size(); ++k)
        add_model_spread(in[k].n, p0.var[k]);
      for (size_t k = 0; k < held.size(); ++k)
        add_model_spread(held[k].n, h0.var[k]);
    }
  }
  Report rep;
  rep.options = &o;
  rep.in = &in;
  rep.held = &held;

  // 1-2. Baseline fit of the model's own parameters.
  say(o, fmt::format("baseline fit of {} parameter(s) to {} point(s)", base_ps.size(), points(in)));
  const auto base_model = ev.residuals(base_ps, in);
  rep.base = fit(base_ps, base_model, o.max_evals);
  rep.base_ps = base_ps;
  const size_t n = points(in);
  rep.base_bic = rep.base.chi2 + static_cast<double>(base_ps.size()) * std::log(static_cast<double>(n));
  auto held_pred = [&](const std::vector<FitParam>& ps, const std::vector<double>& v) {
    return held.empty() ? Prediction{} : ev.predict(ps, {v}, held).front();
  };
  rep.base_held = held_pred(base_ps, rep.base.value);
  rep.base_held_chi2 = held.empty() ? 0 : chi2_of(rep.base_held, held);
  rep.base_pred = ev.predict(base_ps, {rep.base.value}, in).front();

  // 3. Localise.
  rep.windows = localise(rep.base.residual, in, o.perms);
  const int dof = static_cast<int>(n) - static_cast<int>(base_ps.size());
  rep.limit = chi2_dof_limit(dof);
  const bool gof_fails = rep.base.chi2 / dof > rep.limit;
  const bool flagged = any_flagged(rep.windows, o.alpha);
  say(o, fmt::format("baseline chi2/dof {:.2f} (limit {:.2f}); {}", rep.base.chi2 / dof, rep.limit,
                     flagged ? "a region is flagged" : "no region flagged"));

  // 4. Score every candidate at its probes, the baseline's sensitivities projected out.
  std::vector<std::vector<FitParam>> cand_ps;
  for (size_t c = 0; c < cands.size(); ++c) {
    auto ps = base_ps;
    ps.insert(ps.end(), cands[c].params.begin(), cands[c].params.end());
    cand_ps.push_back(ps);
  }
  std::vector<std::vector<Eigen::VectorXd>> probe_r(cands.size());
  for (size_t c = 0; c < cands.size(); ++c) {
    std::vector<std::vector<double>> vals;
    for (const auto& pr : cands[c].probes) {
      auto v = rep.base.value;
      v.insert(v.end(), pr.begin(), pr.end());
      vals.push_back(v);
    }
    probe_r[c] = ev.residuals(cand_ps[c], in)(vals);
  }
  for (size_t c = 0; c < cands.size(); ++c) {
    Outcome out;
    out.cand = cands[c];
    out.ps = cand_ps[c];
    size_t best_probe = 0;
    out.applicable = false;
    for (size_t k = 0; k < probe_r[c].size(); ++k) {
      if (probe_r[c][k].size() != rep.base.residual.size())
        continue;
      out.applicable = true;
      const double s = score(rep.base.residual, rep.base.jacobian, probe_r[c][k] - rep.base.residual, cands[c].two_sided);
      if (s > out.score)
        out.score = s, best_probe = k;
    }
    out.start = rep.base.value;
    out.start.insert(out.start.end(), cands[c].probes[best_probe].begin(), cands[c].probes[best_probe].end());
    rep.outcomes.push_back(out);
  }
  std::stable_sort(rep.outcomes.begin(), rep.outcomes.end(), [](const Outcome& a, const Outcome& b) {
    return a.applicable != b.applicable ? a.applicable : a.score > b.score;
  });

  // 5. Refit the best few, when there is a discrepancy to explain.
  Verdict v;
  if (!flagged && !gof_fails) {
    v.kind = "none";
  } else {
    for (size_t k = 0; k < rep.outcomes.size() && static_cast<int>(k) < o.top; ++k) {
      Outcome& out = rep.outcomes[k];
      if (!(out.score > 0))
        break;
      say(o, fmt::format("refit with {} (score {:.1f})", out.cand.name, out.score));
      auto ps = out.ps;
      const size_t sw = base_ps.size(); // the switch parameter
      // Scan the effect's parameters on grids around the best probe (the threshold first, the
      // others, the threshold again, coarse then fine), then polish with BOBYQA from the best point: a threshold
      // (an onset, a strength) gives chi2 steps that a local quadratic model cannot follow.
      // Coarse, then fine on the threshold (a fine step moves a rupture or an onset by less
      // than the data spacing).
      const size_t th = sw + out.cand.scan;
      std::vector<std::pair<size_t, double>> order{{th, 0.025}};
      for (size_t j = sw; j < ps.size(); ++j)
        if (j != th)
          order.push_back({j, 0.025});
      if (order.size() > 1)
        order.push_back({th, 0.025});
      order.push_back({th, 0.004});
      for (const auto& [sc, spacing] : order)
        out.start = profile_scan(ev.residuals(ps, in), ps, sw, sc, out.start, rep.base.residual.size(), spacing);
      for (size_t j = 0; j < ps.size(); ++j)
        ps[j].start = out.start[j];
      out.fitted = true;
      out.fr = fit(ps, ev.residuals(ps, in), o.max_evals, 0.015);
      {
        // Polish the baseline parameters with the effect's held: smooth where the joint search
        // is not (next to a threshold).
        auto bp = base_ps;
        for (size_t j = 0; j < sw; ++j)
          bp[j].start = out.fr.value[j];
        const std::vector<double> fixed(out.fr.value.begin() + static_cast<long>(sw), out.fr.value.end());
        const auto full = ev.residuals(ps, in);
        const Residuals partial = [&](const std::vector<std::vector<double>>& vals) {
          auto v = vals;
          for (auto& x : v)
            x.insert(x.end(), fixed.begin(), fixed.end());
          return full(v);
        };
        const FitResult pb = fit(bp, partial, o.max_evals / 2, 0.01);
        if (pb.chi2 < out.fr.chi2) {
          auto v = pb.value;
          v.insert(v.end(), fixed.begin(), fixed.end());
          const int evals = out.fr.evals + pb.evals;
          out.fr = evaluate_at(ps, v, full);
          out.fr.evals = evals;
        }
      }
      out.lr = rep.base.chi2 - out.fr.chi2;
      out.bic = out.fr.chi2 + static_cast<double>(ps.size()) * std::log(static_cast<double>(n));
      out.held_pred = held_pred(ps, out.fr.value);
      out.held_chi2 = held.empty() ? 0 : chi2_of(out.held_pred, held);
      out.pred = ev.predict(ps, {out.fr.value}, in).front();
      out.windows = localise(out.fr.residual, in, o.perms);
      out.dof = static_cast<int>(n) - static_cast<int>(ps.size());
      const double se = out.fr.se[sw], dist = std::abs(out.fr.value[sw] - ps[sw].null_value);
      out.clear = out.lr > 10.83 && (!std::isfinite(se) || dist > 2 * se);
      out.supported = out.clear && out.bic < rep.base_bic - 6 && (held.empty() || out.held_chi2 <= rep.base_held_chi2);
      out.consistent = out.fr.chi2 / out.dof <= chi2_dof_limit(out.dof) && !any_flagged(out.windows, o.alpha);
    }
    std::vector<const Outcome*> sup;
    for (const auto& out : rep.outcomes)
      if (out.supported)
        sup.push_back(&out);
    std::stable_sort(sup.begin(), sup.end(), [](const Outcome* a, const Outcome* b) { return a->evidence() < b->evidence(); });
    if (sup.empty()) {
      v.kind = "unattributed";
    } else if (sup.size() > 1 && sup[1]->evidence() - sup[0]->evidence() < 6) {
      v.kind = "indistinguishable"; // every supported candidate within 6 of the best
      for (const auto* x : sup)
        if (x->evidence() - sup[0]->evidence() < 6)
          v.effects.push_back(x->cand.name);
      rep.improved = sup[0];
    } else if (sup[0]->consistent) {
      v.kind = "named";
      v.effects = {sup[0]->cand.name};
      rep.improved = sup[0];
    } else {
      v.kind = "unattributed";
      rep.partial = sup[0];
      rep.improved = sup[0];
    }
  }
  // The final ranking: refitted candidates by evidence, then the rest by score.
  const std::string improved_name = rep.improved ? rep.improved->cand.name : "", partial_name = rep.partial ? rep.partial->cand.name : "";
  std::stable_sort(rep.outcomes.begin(), rep.outcomes.end(), [](const Outcome& a, const Outcome& b) {
    if (a.fitted != b.fitted)
      return a.fitted;
    if (a.applicable != b.applicable)
      return a.applicable;
    return a.fitted ? a.evidence() < b.evidence() : a.score > b.score;
  });
  for (const auto& out : rep.outcomes) {
    if (out.cand.name == improved_name)
      rep.improved = &out;
    if (out.cand.name == partial_name)
      rep.partial = &out;
  }
  rep.verdict = v;
  rep.runs = fm.runs();
  rep.failures = fm.failures();
  say(o, "verdict: " + v.kind + (v.effects.empty() ? "" : " " + fmt::format("{}", fmt::join(v.effects, ", "))));
  write_report(rep, written);
  std::error_code ec;
  fs::remove_all(work, ec);
  return v;
}

} // namespace interlock::postproc::diagnose
