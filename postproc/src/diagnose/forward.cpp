#include "interlock/postproc/diagnose/forward.hpp"

#include "interlock/core/error.hpp"
#include "interlock/core/hash.hpp"
#include "interlock/postproc/run_file.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fmt/format.h>
#include <cstdint>
#include <fstream>
#include <iterator>
#include <set>
#include <thread>
#include <unistd.h>

namespace interlock::postproc::diagnose {
namespace fs = std::filesystem;

std::string default_solver() {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (!ec)
    for (const fs::path& p : {self.parent_path().parent_path() / "solver" / "solver", self.parent_path() / "solver"})
      if (fs::exists(p))
        return p.string();
  return "solver";
}

ForwardModel::ForwardModel(std::string solver, std::string scene, std::string x_series, std::string y_series,
                           std::string work_dir, int jobs, Packings packings)
    : solver_(std::move(solver)), scene_(std::move(scene)), xs_(std::move(x_series)), ys_(std::move(y_series)),
      dir_(std::move(work_dir)), jobs_(std::max(1, jobs)), pk_(std::move(packings)) {
  if (pk_.count < 1)
    fail("--packings", "count", std::to_string(pk_.count), "at least one packing");
  fs::create_directories(dir_);
}

namespace {
std::string quote(const std::string& s) {
  std::string q = "'";
  for (char c : s)
    q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// y at each x on the run's curve (x increasing along the run; rows where x falls back are
// skipped). Beyond its end 0: a protocol run ends early only at rupture, after which the
// specimen carries nothing (the rib-tension record goes on at zero force).
std::vector<double> sample(const std::vector<double>& X, const std::vector<double>& Y, const std::vector<double>& at) {
  std::vector<double> xs, ys;
  for (size_t k = 0; k < X.size(); ++k)
    if (xs.empty() || X[k] > xs.back())
      xs.push_back(X[k]), ys.push_back(Y[k]);
  std::vector<double> out;
  for (double x : at) {
    if (xs.empty()) {
      out.push_back(NAN);
      continue;
    }
    const auto it = std::lower_bound(xs.begin(), xs.end(), x);
    if (it == xs.begin())
      out.push_back(ys.front());
    else if (it == xs.end())
      out.push_back(0.0);
    else {
      const size_t j = static_cast<size_t>(it - xs.begin());
      const double t = (x - xs[j - 1]) / (xs[j] - xs[j - 1]);
      out.push_back(ys[j - 1] + t * (ys[j] - ys[j - 1]));
    }
  }
  return out;
}
std::string join(const Sets& s) {
  std::string k;
  for (const auto& x : s)
    k += x + "\n";
  return k;
}

// f(0) .. f(n - 1) on `jobs` threads.
template <class F> void parallel_for(size_t n, int jobs, F&& f) {
  std::atomic<size_t> next{0};
  auto worker = [&] {
    for (size_t j; (j = next++) < n;)
      f(j);
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < std::min<int>(jobs, static_cast<int>(n)); ++t)
    pool.emplace_back(worker);
  worker();
  for (auto& t : pool)
    t.join();
}

// The solver command for `out` with overrides `all`, its stderr to out.err.
std::string command(const std::string& solver, const std::string& scene, const std::string& out, const Sets& all) {
  std::string cmd = quote(solver) + " " + quote(scene) + " -o " + quote(out) + " -q --threads 1";
  for (const auto& s : all)
    cmd += " --set " + quote(s);
  return cmd + " >/dev/null 2>" + quote(out + ".err");
}

std::string slurp(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(f), {});
}

std::string first_line(const std::string& path) {
  std::ifstream f(path);
  std::string l;
  std::getline(f, l);
  return l;
}
} // namespace

void ForwardModel::setup(const Sets& sets, const std::vector<Measured>& curves) {
  std::set<std::string> names;
  std::map<std::string, Sets> conds; // distinct condition sets
  for (const auto& c : curves) {
    names.insert(c.x_series.empty() ? xs_ : c.x_series);
    names.insert(c.y_series.empty() ? ys_ : c.y_series);
    conds[join(c.conditions)] = c.conditions;
  }
  names_.assign(names.begin(), names.end());
  if (pk_.prepare_after.empty())
    return;
  struct Prep {
    std::string key, state;
    Sets all;
  };
  std::vector<Prep> preps;
  for (const auto& [ck, cs] : conds)
    for (int k = 0; k < pk_.count; ++k) {
      Prep p;
      p.key = ck + std::to_string(k);
      p.all = sets;
      p.all.insert(p.all.end(), cs.begin(), cs.end());
      p.all.push_back(fmt::format("{}={}", pk_.seed_key, pk_.first_seed + k));
      p.all.push_back("run.save_state_after=" + pk_.prepare_after);
      // Named by what made it, so a kept state is found again (the solver checks its identity).
      const std::string made = slurp(scene_) + "\n" + join(p.all);
      const fs::path dir = pk_.states_dir.empty() ? fs::path(dir_) : fs::path(pk_.states_dir);
      p.state = (dir / fmt::format("packing-{:016x}.state", fnv1a(made))).string();
      p.all.push_back("run.save_state=" + p.state);
      preps.push_back(p);
    }
  if (!pk_.states_dir.empty())
    fs::create_directories(pk_.states_dir);
  std::vector<int> rc(preps.size());
  parallel_for(preps.size(), jobs_, [&](size_t j) {
    if (fs::exists(preps[j].state))
      return; // kept from an earlier diagnosis
    const std::string out = preps[j].state + ".h5";
    rc[j] = std::system(command(solver_, scene_, out, preps[j].all).c_str());
    std::error_code ec;
    fs::remove(out, ec);
    if (rc[j] == 0)
      fs::remove(out + ".err", ec);
  });
  for (size_t j = 0; j < preps.size(); ++j) {
    if (rc[j] != 0 || !fs::exists(preps[j].state))
      fail(scene_, "preparing packing", fmt::format("{}", fmt::join(preps[j].all, " ")),
           "failed: " + first_line(preps[j].state + ".h5.err"));
    states_[preps[j].key] = preps[j].state;
  }
}

Sets ForwardModel::specimen(int k, const Sets& conditions) const {
  if (pk_.count == 1 && pk_.prepare_after.empty())
    return {};
  Sets s{fmt::format("{}={}", pk_.seed_key, pk_.first_seed + k)};
  if (!pk_.prepare_after.empty()) {
    const auto it = states_.find(join(conditions) + std::to_string(k));
    if (it == states_.end())
      fail(scene_, "diagnose", join(conditions), "a condition that was not prepared (ForwardModel::setup)");
    s.push_back("run.start_from=" + it->second);
  }
  return s;
}

const ForwardModel::Columns& ForwardModel::run(const Sets& all) {
  const std::string key = join(all);
  {
    std::lock_guard<std::mutex> lock(mu_);
    if (auto it = cache_.find(key); it != cache_.end())
      return it->second;
  }
  long id;
  {
    std::lock_guard<std::mutex> lock(mu_);
    id = ++serial_;
    ++runs_;
  }
  const std::string out = (fs::path(dir_) / fmt::format("run{}.h5", id)).string();
  Columns cols;
  if (std::system(command(solver_, scene_, out, all).c_str()) == 0) {
    try {
      const auto s = RunFile(out).series();
      for (const auto& n : names_) {
        bool found = false;
        for (const auto& h : s.names)
          if (!found && (h == n || h.rfind(n + " [", 0) == 0)) {
            cols[n] = s.column(h, out);
            found = true;
          }
        if (!found)
          fail(out, "series", n, "not in the run");
      }
    } catch (const Error&) {
      cols.clear();
    }
  }
  std::error_code ec;
  if (!cols.empty())
    fs::remove(out + ".err", ec);
  fs::remove(out, ec);
  std::lock_guard<std::mutex> lock(mu_);
  if (cols.empty())
    ++failures_;
  return cache_.emplace(key, std::move(cols)).first->second; // std::map: references stay valid
}

Prediction ForwardModel::predict(const Sets& params, const std::vector<Measured>& curves) {
  return predict_batch({params}, curves).front();
}

std::vector<Prediction> ForwardModel::predict_batch(const std::vector<Sets>& params, const std::vector<Measured>& curves) {
  if (names_.empty())
    setup({}, curves);
  // Every run the batch needs, once: curves of one condition share their runs.
  auto overrides = [&](size_t p, size_t c, int k) {
    Sets all = params[p];
    all.insert(all.end(), curves[c].conditions.begin(), curves[c].conditions.end());
    const auto sp = specimen(k, curves[c].conditions);
    all.insert(all.end(), sp.begin(), sp.end());
    return all;
  };
  std::vector<Sets> jobs;
  std::set<std::string> seen;
  for (size_t p = 0; p < params.size(); ++p)
    for (size_t c = 0; c < curves.size(); ++c)
      for (int k = 0; k < pk_.count; ++k) {
        auto all = overrides(p, c, k);
        if (seen.insert(join(all)).second)
          jobs.push_back(std::move(all));
      }
  parallel_for(jobs.size(), jobs_, [&](size_t j) { run(jobs[j]); });
  std::vector<Prediction> out(params.size());
  for (size_t p = 0; p < params.size(); ++p) {
    out[p].y.resize(curves.size());
    out[p].var.resize(curves.size());
    for (size_t c = 0; c < curves.size(); ++c) {
      const auto& m = curves[c];
      std::vector<std::vector<double>> ys;
      for (int k = 0; k < pk_.count; ++k) {
        const Columns& cols = run(overrides(p, c, k)); // cached
        if (cols.empty()) {
          ys.clear();
          break;
        }
        ys.push_back(sample(cols.at(m.x_series.empty() ? xs_ : m.x_series), cols.at(m.y_series.empty() ? ys_ : m.y_series), m.x));
      }
      if (ys.empty()) {
        out[p].ok = false;
        continue;
      }
      const size_t n = m.x.size(), K = ys.size();
      std::vector<double> mean(n, 0.0), var(n, 0.0);
      for (const auto& y : ys)
        for (size_t i = 0; i < n; ++i)
          mean[i] += y[i] / static_cast<double>(K);
      if (K > 1)
        for (const auto& y : ys)
          for (size_t i = 0; i < n; ++i)
            var[i] += (y[i] - mean[i]) * (y[i] - mean[i]) / static_cast<double>((K - 1) * K);
      out[p].y[c] = std::move(mean);
      out[p].var[c] = std::move(var);
      if (std::any_of(out[p].y[c].begin(), out[p].y[c].end(), [](double v) { return !std::isfinite(v); }))
        out[p].ok = false;
    }
  }
  return out;
}

} // namespace interlock::postproc::diagnose
