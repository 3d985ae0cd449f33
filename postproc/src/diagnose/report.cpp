#include "interlock/postproc/diagnose/report.hpp"

#include "interlock/core/atomic_file.hpp"
#include "interlock/postproc/output.hpp"

#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>

namespace interlock::postproc::diagnose {
namespace fs = std::filesystem;
namespace {

std::string stem(const std::string& path) { return fs::path(path).stem().string(); }

void write_text(const fs::path& p, const std::string& text, std::vector<std::string>& written) {
  AtomicPath out(p.string());
  std::ofstream(out.tmp()) << text;
  out.commit();
  written.push_back(p.string());
}

// Root-mean-square of (model - mean) in the file's y unit over points a..b, and chi2/point.
struct Gap {
  double rmse = 0, chi2 = 0;
  int n = 0;
};
Gap gap(const Curve& c, const std::vector<double>& y, size_t a, size_t b, bool inside) {
  Gap g;
  if (y.size() != c.mean.size())
    return {NAN, NAN, 0};
  const auto w = whiten(y, c.m, c.n);
  for (size_t i = 0; i < y.size(); ++i) {
    if ((i >= a && i <= b) != inside)
      continue;
    const double d = (y[i] - c.mean[i]) / c.m.y_factor;
    g.rmse += d * d;
    g.chi2 += w[i] * w[i];
    ++g.n;
  }
  if (g.n > 0)
    g.rmse = std::sqrt(g.rmse / g.n), g.chi2 /= g.n;
  return g;
}

std::string params_text(const std::vector<FitParam>& ps, const FitResult& f) {
  std::string s;
  for (size_t k = 0; k < ps.size(); ++k)
    s += fmt::format("{}{} = {:.4g} ± {:.2g}", k ? "; " : "", ps[k].key, f.value[k], f.se[k]);
  return s;
}

void plot(const Report& r, const Curve& c, const std::vector<double>& base, const std::vector<double>& improved,
          const Window* w, const std::string& png, const std::string& title) {
  const std::string data = png + ".data.tmp";
  {
    std::ofstream f(data);
    for (size_t i = 0; i < c.m.x.size(); ++i)
      f << fmt::format("{:.9g} {:.9g} {:.9g} {:.9g} {:.9g}\n", c.m.x[i] / c.m.x_factor, c.mean[i] / c.m.y_factor,
                       c.n.sigma_mean[i] / c.m.y_factor, i < base.size() ? base[i] / c.m.y_factor : NAN,
                       i < improved.size() ? improved[i] / c.m.y_factor : NAN);
  }
  std::string rect;
  if (w)
    rect = fmt::format("set object 1 rect from {:.9g}, graph 0 to {:.9g}, graph 1 fc rgb '#f4c7c3' fs solid 0.5 behind\n",
                       c.m.x[w->a] / c.m.x_factor, c.m.x[w->b] / c.m.x_factor);
  const std::string better = r.improved ? r.improved->cand.name : "";
  std::string plot = fmt::format("plot '{}' using 1:2:3 with yerrorbars pt 7 ps 0.6 lc rgb '#333333' title 'measured (mean, 1 s.e.)', "
                                 "'' using 1:4 with lines lw 2 lc rgb '#1f77b4' title 'baseline fit'",
                                 data);
  if (!improved.empty())
    plot += fmt::format(", '' using 1:5 with lines lw 2 dt 2 lc rgb '#d62728' title 'with {}'", better);
  const std::string script = fmt::format(
      "set terminal pngcairo size 1000,640 font 'sans,11' noenhanced\nset output '@OUT@'\nset title '{}'\n"
      "set xlabel '{} [{}]'\nset ylabel '{} [{}]'\nset grid\nset key left top\n{}{}\n",
      title, c.m.x_name, c.m.x_unit, c.m.y_name, c.m.y_unit, rect, plot);
  render_with_data(script, png, data);
}

} // namespace

void write_report(const Report& r, std::vector<std::string>& written) {
  const DiagnoseOptions& o = *r.options;
  const fs::path dir = o.out_dir;
  fs::create_directories(dir);
  const auto& in = *r.in;
  const auto& held = *r.held;
  const size_t nin = [&] {
    size_t n = 0;
    for (const auto& c : in)
      n += c.m.x.size();
    return n;
  }();
  const int base_dof = static_cast<int>(nin) - static_cast<int>(r.base_ps.size());
  const Outcome* imp = r.improved;

  // verdict.csv
  std::string vc = "key,value\n";
  vc += fmt::format("verdict,{}\n", r.verdict.kind);
  vc += fmt::format("effects,{}\n", fmt::join(r.verdict.effects, " "));
  const Window* flag = nullptr;
  for (const auto& w : r.windows)
    if (w.p_adjusted < o.alpha && (!flag || w.p_adjusted < flag->p_adjusted))
      flag = &w;
  const size_t flag_curve = flag ? static_cast<size_t>(flag - r.windows.data()) : 0;
  vc += fmt::format("flagged,{}\n", flag ? 1 : 0);
  if (flag) {
    const auto& c = in[flag_curve];
    vc += fmt::format("flag_curve,{}\nflag_x0,{:.9g}\nflag_x1,{:.9g}\nflag_sign,{}\nflag_p_adjusted,{:.6g}\n",
                      c.m.path, c.m.x[flag->a], c.m.x[flag->b], flag->sign, flag->p_adjusted);
  }
  vc += fmt::format("baseline_chi2_dof,{:.6g}\nchi2_dof_limit,{:.6g}\n", r.base.chi2 / base_dof, r.limit);
  for (size_t k = 0; k < r.base_ps.size(); ++k)
    vc += fmt::format("baseline.{},{:.9g}\n", r.base_ps[k].key, r.base.value[k]);
  // A baseline parameter pressed against its bound: the model may not reach the data within
  // the range the user allowed, whatever the verdict (within 1 % of the range, in the fit's unit box).
  std::vector<std::string> at_bound;
  for (size_t k = 0; k < r.base_ps.size(); ++k) {
    const double u = r.base_ps[k].to_unit(r.base.value[k]);
    if (u < 0.01 || u > 0.99)
      at_bound.push_back(r.base_ps[k].key);
  }
  vc += fmt::format("baseline_at_bound,{}\n", fmt::join(at_bound, " "));
  if (!held.empty())
    vc += fmt::format("baseline_heldout_chi2_point,{:.6g}\n", r.base_held_chi2 / static_cast<double>([&] {
                        size_t n = 0;
                        for (const auto& c : held) n += c.m.x.size();
                        return n; }()));
  if (imp) {
    vc += fmt::format("improved_effect,{}\nimproved_chi2_dof,{:.6g}\n", imp->cand.name, imp->fr.chi2 / imp->dof);
    for (size_t k = 0; k < imp->ps.size(); ++k)
      vc += fmt::format("improved.{},{:.9g}\nimproved_se.{},{:.9g}\n", imp->ps[k].key, imp->fr.value[k], imp->ps[k].key,
                        imp->fr.se[k]);
    if (!held.empty()) {
      size_t nh = 0;
      for (const auto& c : held)
        nh += c.m.x.size();
      vc += fmt::format("improved_heldout_chi2_point,{:.6g}\n", imp->held_chi2 / static_cast<double>(nh));
    }
  }
  std::vector<std::string> na;
  for (size_t k = 0; k < r.outcomes.size(); ++k) {
    vc += fmt::format("rank.{},{}\n", k + 1, r.outcomes[k].cand.name);
    if (!r.outcomes[k].applicable)
      na.push_back(r.outcomes[k].cand.name);
  }
  vc += fmt::format("not_applicable,{}\n", fmt::join(na, " "));
  vc += fmt::format("solver_runs,{}\nsolver_failures,{}\n", r.runs, r.failures);
  write_text(dir / "verdict.csv", vc, written);

  // candidates.csv
  std::string cc = "rank [-],effect [-],score [chi2],explained [-],refit [-],chi2_dof [-],likelihood_ratio [chi2],"
                   "delta_bic [-],heldout_chi2 [chi2],clear_of_null [-],supported [-],consistent [-],parameters [-]\n";
  for (size_t k = 0; k < r.outcomes.size(); ++k) {
    const auto& x = r.outcomes[k];
    cc += fmt::format("{},{},{:.6g},{:.4f},{}", k + 1, x.cand.name, x.score, x.score / r.base.chi2, x.fitted ? 1 : 0);
    if (x.fitted)
      cc += fmt::format(",{:.6g},{:.6g},{:.6g},{:.6g},{},{},{},\"{}\"\n", x.fr.chi2 / x.dof, x.lr, x.bic - r.base_bic,
                        x.held_chi2, x.clear ? 1 : 0, x.supported ? 1 : 0, x.consistent ? 1 : 0, params_text(x.ps, x.fr));
    else
      cc += ",,,,,,,,\n";
  }
  write_text(dir / "candidates.csv", cc, written);

  // Curves and figures.
  auto curve_files = [&](const Curve& c, const std::vector<double>& base, const std::vector<double>& impy,
                         const Window* w, const std::string& kind) {
    Table t;
    t.header = {c.m.x_name + " [" + c.m.x_unit + "]", "measured " + c.m.y_name + " [" + c.m.y_unit + "]",
                "sigma_mean [" + c.m.y_unit + "]", "baseline [" + c.m.y_unit + "]", "improved [" + c.m.y_unit + "]"};
    t.comments = {"postproc diagnose: " + kind + " curve " + c.m.path};
    for (size_t i = 0; i < c.m.x.size(); ++i)
      t.rows.push_back({c.m.x[i] / c.m.x_factor, c.mean[i] / c.m.y_factor, c.n.sigma_mean[i] / c.m.y_factor,
                        i < base.size() ? base[i] / c.m.y_factor : NAN, i < impy.size() ? impy[i] / c.m.y_factor : NAN});
    const auto csv = dir / ("curves-" + stem(c.m.path) + ".csv");
    write_csv(csv.string(), t);
    written.push_back(csv.string());
    if (o.plots) {
      const auto png = dir / ("diagnose-" + stem(c.m.path) + ".png");
      plot(r, c, base, impy, w, png.string(),
           fmt::format("{} ({}): verdict {}{}", stem(c.m.path), kind, r.verdict.kind,
                       r.verdict.effects.empty() ? "" : " - " + fmt::format("{}", fmt::join(r.verdict.effects, ", "))));
      written.push_back(png.string());
    }
  };
  for (size_t k = 0; k < in.size(); ++k) {
    const Window* w = r.windows[k].p_adjusted < o.alpha ? &r.windows[k] : nullptr;
    curve_files(in[k], r.base_pred.ok ? r.base_pred.y[k] : std::vector<double>{},
                imp && imp->pred.ok ? imp->pred.y[k] : std::vector<double>{}, w, "in-sample");
  }
  for (size_t k = 0; k < held.size(); ++k)
    curve_files(held[k], r.base_held.ok && !r.base_held.y.empty() ? r.base_held.y[k] : std::vector<double>{},
                imp && imp->held_pred.ok && !imp->held_pred.y.empty() ? imp->held_pred.y[k] : std::vector<double>{},
                nullptr, "held-out");

  // report.md
  std::string md = "# Diagnosis\n\n";
  md += fmt::format("Scene `{}`; baseline parameters fitted: {}. Solver runs: {} ({} failed).\n\n", o.scene,
                    [&] {
                      std::string s;
                      for (const auto& p : r.base_ps)
                        s += (s.empty() ? "" : ", ") + fmt::format("`{}` in [{:g}, {:g}]", p.key, p.lo, p.hi);
                      return s;
                    }(),
                    r.runs, r.failures);
  md += "## Verdict\n\n";
  if (!at_bound.empty())
    md += fmt::format("**Note**: the baseline fit pressed `{}` against its bound: within the allowed range the model "
                      "may not reach the data (widen the range, or read the verdict below with that in mind).\n\n",
                      fmt::join(at_bound, "`, `"));
  if (r.verdict.kind == "none")
    md += "**No discrepancy**: the baseline fit is consistent with the noise and no region is flagged; no effect is named.\n\n";
  else if (r.verdict.kind == "named")
    md += fmt::format("**Named: `{}`** — {}.\n\n", r.verdict.effects[0], imp->cand.doc);
  else if (r.verdict.kind == "indistinguishable")
    md += fmt::format("**Indistinguishable: `{}`** — each explains the discrepancy and these data cannot tell them "
                      "apart (evidence within 6 of the best). A curve under other conditions (a different rate, a "
                      "different test) would.\n\n",
                      fmt::join(r.verdict.effects, "`, `"));
  else
    md += fmt::format("**Unattributed**: the model and the data disagree, but no candidate explains it{}.\n\n",
                      r.partial ? fmt::format(" (the best, `{}`, improves the fit but leaves it inconsistent with the noise)",
                                              r.partial->cand.name)
                                : "");
  md += "## Noise\n\n| curve | role | points | replicates | sigma = a + b abs(y) | rho (AR 1) | source | model spread (median SD of the packing mean) |\n|---|---|---|---|---|---|---|---|\n";
  for (const auto* set : {&in, &held})
    for (const auto& c : *set)
      md += fmt::format("| {} | {} | {} | {} | a = {:.3g} {}, b = {:.3g} | {:.2f} | {} | {:.3g} {} |\n", c.m.path,
                        c.m.holdout ? "held-out" : "in-sample", c.m.x.size(), c.n.replicates, c.n.a / c.m.y_factor,
                        c.m.y_unit, c.n.b, c.n.rho, c.n.source, c.n.model_sd / c.m.y_factor, c.m.y_unit);
  const Packings& pk = o.packings;
  if (pk.count > 1)
    md += fmt::format("\nSimulation spread over packing seeds: the model is the mean over {} packings ({} = {} to {}{}); "
                      "the variance of that mean at the starting values is added to each point's sigma (the column "
                      "above). The data's replicates carry the specimens' spread.\n\n",
                      pk.count, pk.seed_key, pk.first_seed, pk.first_seed + pk.count - 1,
                      pk.prepare_after.empty() ? "" : ", each prepared once per test condition up to the stage '" + pk.prepare_after +
                                                          "' and every model run started from it");
  else
    md += "\nSimulation spread over packing seeds: one packing (--packings 1): none added. For a granular scene give "
          "--packings N (and --prepare-after STAGE) so the model's own scatter joins the noise.\n\n";
  md += fmt::format("## Baseline fit\n\n{}; chi2/dof = {:.3f} (limit {:.3f}, {} dof).\n\n", params_text(r.base_ps, r.base),
                    r.base.chi2 / base_dof, r.limit, base_dof);
  md += "## Where model and data disagree\n\n| curve | window | sign | p (permutation) | p (Holm) | flagged |\n|---|---|---|---|---|---|\n";
  for (size_t k = 0; k < in.size(); ++k) {
    const auto& w = r.windows[k];
    const auto& c = in[k];
    md += fmt::format("| {} | {} {:.4g} to {:.4g} {} | model {} data | {:.3g} | {:.3g} | {} |\n", c.m.path, c.m.x_name,
                      c.m.x[w.a] / c.m.x_factor, c.m.x[w.b] / c.m.x_factor, c.m.x_unit, w.sign > 0 ? "above" : "below", w.p,
                      w.p_adjusted, w.p_adjusted < o.alpha ? "yes" : "no");
  }
  md += "\n## Candidates\n\nScore: the chi2 reduction available along the effect's sensitivity with the baseline "
        "parameters' sensitivities projected out (largest over its probe values).\n\n"
        "| rank | effect | score | explained | chi2/dof | LR | dBIC | held-out chi2 | clear of null | supported | consistent | parameters |\n"
        "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (size_t k = 0; k < r.outcomes.size(); ++k) {
    const auto& x = r.outcomes[k];
    md += fmt::format("| {} | {} | {:.1f} | {:.0f} % |", k + 1, x.cand.name, x.score, 100 * x.score / r.base.chi2);
    if (x.fitted)
      md += fmt::format(" {:.3f} | {:.1f} | {:.1f} | {} | {} | {} | {} | {} |\n", x.fr.chi2 / x.dof, x.lr, x.bic - r.base_bic,
                        held.empty() ? std::string("-") : fmt::format("{:.1f}", x.held_chi2), x.clear ? "yes" : "no",
                        x.supported ? "yes" : "no", x.consistent ? "yes" : "no", params_text(x.ps, x.fr));
    else if (!x.applicable)
      md += " - | - | - | - | - | - | - | not applicable: every probe run failed (it cannot act in this scene, e.g. a "
            "bond effect without bonds or from a prepared state) |\n";
    else
      md += " - | - | - | - | - | - | - | not refitted |\n";
  }
  md += "\n## Before and after\n\n| curve | region | points | RMSE baseline | RMSE improved | chi2/point baseline | chi2/point improved |\n|---|---|---|---|---|---|---|\n";
  auto rows = [&](const Curve& c, const std::vector<double>& b, const std::vector<double>& a, const Window* w) {
    std::vector<std::pair<std::string, std::pair<size_t, size_t>>> regions;
    if (w)
      regions = {{fmt::format("flagged {:.4g}-{:.4g}", c.m.x[w->a] / c.m.x_factor, c.m.x[w->b] / c.m.x_factor), {w->a, w->b}},
                 {"elsewhere", {w->a, w->b}}};
    else
      regions = {{"all", {1, 0}}};
    for (size_t k = 0; k < regions.size(); ++k) {
      const bool inside = w ? k == 0 : false;
      const auto gb = gap(c, b, regions[k].second.first, regions[k].second.second, inside);
      const auto ga = gap(c, a, regions[k].second.first, regions[k].second.second, inside);
      md += fmt::format("| {} | {} | {} | {:.4g} {} | {} | {:.2f} | {} |\n", c.m.path, regions[k].first, gb.n, gb.rmse,
                        c.m.y_unit, a.empty() ? std::string("-") : fmt::format("{:.4g} {}", ga.rmse, c.m.y_unit), gb.chi2,
                        a.empty() ? std::string("-") : fmt::format("{:.2f}", ga.chi2));
    }
  };
  for (size_t k = 0; k < in.size(); ++k)
    rows(in[k], r.base_pred.ok ? r.base_pred.y[k] : std::vector<double>{},
         imp && imp->pred.ok ? imp->pred.y[k] : std::vector<double>{},
         r.windows[k].p_adjusted < o.alpha ? &r.windows[k] : nullptr);
  for (size_t k = 0; k < held.size(); ++k)
    rows(held[k], r.base_held.ok ? r.base_held.y[k] : std::vector<double>{},
         imp && imp->held_pred.ok ? imp->held_pred.y[k] : std::vector<double>{}, nullptr);
  if (imp)
    md += fmt::format("\nImproved model (`{}`): {}; chi2/dof = {:.3f}.\n", imp->cand.name, params_text(imp->ps, imp->fr),
                      imp->fr.chi2 / imp->dof);
  md += "\n## Figures\n\n";
  for (const auto* set : {&in, &held})
    for (const auto& c : *set)
      md += fmt::format("![{}](diagnose-{}.png)\n", stem(c.m.path), stem(c.m.path));
  write_text(dir / "report.md", md, written);
}

} // namespace interlock::postproc::diagnose
