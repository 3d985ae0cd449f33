#include "interlock/postproc/diagnose/forward.hpp"

#include "interlock/core/error.hpp"
#include "interlock/postproc/run_file.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fmt/format.h>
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
                           std::string work_dir, int jobs)
    : solver_(std::move(solver)), scene_(std::move(scene)), xs_(std::move(x_series)), ys_(std::move(y_series)),
      dir_(std::move(work_dir)), jobs_(std::max(1, jobs)) {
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
} // namespace

std::vector<double> ForwardModel::run_one(const Sets& sets, const Measured& c) {
  Sets all = sets;
  all.insert(all.end(), c.conditions.begin(), c.conditions.end());
  std::string key = c.path;
  for (const auto& s : all)
    key += "\n" + s;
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
  std::string cmd = quote(solver_) + " " + quote(scene_) + " -o " + quote(out) + " -q --threads 1";
  for (const auto& s : all)
    cmd += " --set " + quote(s);
  cmd += " >/dev/null 2>" + quote(out + ".err");
  std::vector<double> y;
  if (std::system(cmd.c_str()) == 0) {
    try {
      const auto s = RunFile(out).series();
      const std::string xs = c.x_series.empty() ? xs_ : c.x_series, ys = c.y_series.empty() ? ys_ : c.y_series;
      auto col = [&](const std::string& n) {
        for (const auto& h : s.names)
          if (h == n || h.rfind(n + " [", 0) == 0)
            return s.column(h, out);
        fail(out, "series", n, "not in the run");
      };
      y = sample(col(xs), col(ys), c.x);
    } catch (const Error&) {
      y.clear();
    }
  }
  std::error_code ec;
  if (!y.empty())
    fs::remove(out + ".err", ec);
  fs::remove(out, ec);
  std::lock_guard<std::mutex> lock(mu_);
  if (y.empty())
    ++failures_;
  cache_[key] = y;
  return y;
}

Prediction ForwardModel::predict(const Sets& params, const std::vector<Measured>& curves) {
  return predict_batch({params}, curves).front();
}

std::vector<Prediction> ForwardModel::predict_batch(const std::vector<Sets>& params, const std::vector<Measured>& curves) {
  std::vector<Prediction> out(params.size());
  for (auto& p : out)
    p.y.resize(curves.size());
  const size_t jobs = params.size() * curves.size();
  std::atomic<size_t> next{0};
  auto worker = [&] {
    for (size_t j; (j = next++) < jobs;) {
      const size_t p = j / curves.size(), c = j % curves.size();
      out[p].y[c] = run_one(params[p], curves[c]);
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < std::min<int>(jobs_, static_cast<int>(jobs)); ++t)
    pool.emplace_back(worker);
  worker();
  for (auto& t : pool)
    t.join();
  for (auto& p : out)
    for (const auto& y : p.y)
      if (y.empty() || std::any_of(y.begin(), y.end(), [](double v) { return !std::isfinite(v); }))
        p.ok = false;
  return out;
}

} // namespace interlock::postproc::diagnose
