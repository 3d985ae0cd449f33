#include "interlock/solver/prepared_state.hpp"

#include "interlock/core/error.hpp"
#include "interlock/solver/effects.hpp"
#include "interlock/solver/protocols/protocol.hpp"

#include <algorithm>
#include <cstdio>
#include <set>
#include <sstream>

namespace interlock::solver {
namespace {

// The keys of an identity's lines (what comes before " = ").
std::set<std::string> line_keys(const std::string& identity) {
  std::istringstream in(identity);
  std::set<std::string> keys;
  for (std::string l; std::getline(in, l);)
    keys.insert(l.substr(0, l.find(" = ")));
  return keys;
}

// Whether a line keyed `name` for the parameter `key` of `p` is left out as one that a state of
// an earlier build cannot hold: not among `known` (that state's line keys; none when null), and
// left at its default in this scene.
bool unknown_default(const std::set<std::string>* known, const std::string& name, const ParamSet& p,
                     const std::string& key) {
  return known && known->count(name) == 0 && !p.is_set(key);
}

// The lines of `p.to_toml()` prefixed with `prefix`, leaving out the keys in `skip` and those
// `unknown_default` leaves out.
std::string lines(const std::string& prefix, const ParamSet& p, const std::vector<std::string>& skip = {},
                  const std::set<std::string>* known = nullptr) {
  std::istringstream in(p.to_toml());
  std::string out;
  for (std::string l; std::getline(in, l);) {
    const auto q = l.find('"', 1);
    const std::string key = q == std::string::npos ? l : l.substr(1, q - 1);
    const std::string line = prefix + l;
    if (std::find(skip.begin(), skip.end(), key) == skip.end() &&
        !unknown_default(known, line.substr(0, line.find(" = ")), p, key))
      out += line + "\n";
  }
  return out;
}

std::vector<std::string> words(const std::string& s) {
  std::istringstream in(s);
  std::vector<std::string> w;
  for (std::string x; in >> x;)
    w.push_back(x);
  return w;
}

// The protocol's keys that have not acted yet in a run saved after stage `saved_after`.
std::vector<std::string> free_keys(const Setup& st, const Scene& sc, int saved_after) {
  std::vector<std::string> free;
  if (sc.protocol.empty())
    return free;
  const Protocol& pr = find_protocol(sc.protocol, sc.path);
  auto index = [&](const std::string& name) {
    for (size_t k = 0; k < st.stages.size(); ++k)
      if (st.stages[k].name == name)
        return static_cast<int>(k);
    return static_cast<int>(st.stages.size());
  };
  if (saved_after < index(pr.test_from))
    free = words(pr.test_keys);
  if (saved_after < index(pr.motion_from)) {
    for (auto& w : words(pr.motion_keys))
      free.push_back(std::move(w));
    if (pr.settings_motion_keys)
      for (auto& w : words(pr.settings_motion_keys(sc.protocol_params)))
        free.push_back(std::move(w));
  }
  return free;
}

// `identity` without the lines of the protocol keys in `keys` and of the stages after `last`
// (1-based; a state written by an earlier build lists every stage).
std::string without(const std::string& identity, const std::vector<std::string>& keys, int last) {
  std::istringstream in(identity);
  std::string out;
  for (std::string l; std::getline(in, l);) {
    bool drop = false;
    for (const auto& k : keys)
      drop = drop || l.rfind("protocol.\"" + k + "\"", 0) == 0;
    int k = 0;
    drop = drop || (std::sscanf(l.c_str(), "stage %d =", &k) == 1 && k > last);
    if (!drop)
      out += l + "\n";
  }
  return out;
}

} // namespace

std::string preparation_identity(const Setup& st, const Scene& sc, int saved_after,
                                 const std::set<std::string>* known) {
  std::string id = "saved after stage = " + std::to_string(saved_after + 1) + "\n";
  id += "protocol = " + sc.protocol + "\n";
  if (!sc.protocol.empty())
    id += lines("protocol.", sc.protocol_params, free_keys(st, sc, saved_after), known);
  id += lines("run.", sc.run,
              {"duration", "threads", "frame_interval", "series_interval", "checkpoint_interval", "save_state",
               "save_state_after", "start_from"},
              known);
  for (const auto& s : sc.sections)
    if (s.kind != "contact")
      id += lines(s.kind + "." + s.name + ".", s.params, {}, known);
  for (const auto& r : effects())
    if (r.on_grid)
      for (const auto& q : r.params)
        if (!unknown_default(known, "effects." + std::string(q.key), sc.effects, q.key))
          id += "effects." + std::string(q.key) + " = " + sc.effects.value_text(q.key) + "\n";
  std::string walls;
  for (const auto& w : st.engine.walls)
    walls += " " + w.name;
  id += "walls =" + walls + "\n";
  // The stages run and the one the state goes on with; those after it are the continuing
  // run's (made by its keys: the identity's, or free ones such as the triaxial's cycles).
  const size_t shown = std::min(st.stages.size(), static_cast<size_t>(saved_after) + 2);
  for (size_t k = 0; k < shown; ++k)
    id += "stage " + std::to_string(k + 1) + " = " + st.stages[k].name + "\n";
  return id;
}

int save_state_stage(const Setup& st, const Scene& sc) {
  const std::string name = sc.run.get_text("save_state_after");
  const bool has_file = !sc.run.get_text("save_state").empty();
  if (name.empty() != !has_file)
    fail(sc.path + " [run]", has_file ? "save_state_after" : "save_state", "",
         "save_state (the file) and save_state_after (the stage) go together");
  if (name.empty())
    return -1;
  std::string known;
  for (size_t k = 0; k < st.stages.size(); ++k) {
    if (st.stages[k].name == name)
      return static_cast<int>(k);
    known += (known.empty() ? "" : ", ") + st.stages[k].name;
  }
  fail(sc.path + " [run]", "save_state_after", name, "no such stage in this run (stages: " + known + ")");
}

void start_from_state(Setup& st, const Scene& sc, RunProgress& rp) {
  const std::string path = sc.run.get_text("start_from");
  const ContactTable table = st.engine.table; // this scene's laws and contact effects
  RunProgress saved;
  const std::string stored = state_identity(path);
  int after = -1;
  if (std::sscanf(stored.c_str(), "saved after stage = %d", &after) != 1)
    fail(path, "a prepared state without its stage line: not written by this build");
  // A state saved by a build that let fewer keys differ holds lines of keys free here: they may
  // differ. One saved by a build that did not know some keys lacks their lines: it is this
  // scene's when those keys are left at their defaults here.
  const std::string identity = preparation_identity(st, sc, after - 1);
  const std::set<std::string> known = line_keys(stored);
  const std::string ours = without(stored, free_keys(st, sc, after - 1), after + 1);
  const bool agree = ours == identity || ours == preparation_identity(st, sc, after - 1, &known);
  load_state(path, st.engine, saved, agree ? stored : identity);
  if (saved.stage >= static_cast<int>(st.stages.size()))
    fail(path, "a state after the last stage: nothing left to run");
  // Continuing with the state's own laws is the uninterrupted run, bit for bit; other laws keep
  // the state's step unless they need a shorter one.
  const bool same = table == st.engine.table;
  st.engine.table = table;
  st.report = saved.report;
  if (!same) {
    st.engine.dt = std::min(st.engine.dt, st.dt_fixed > 0 ? st.dt_fixed : st.engine.critical_dt(st.dt_safety));
    report_set(st.report, "start_from.dt [s]", st.engine.dt);
  }
  rp.stage = saved.stage;
  rp.stage_entered = false;
  rp.step = 0;
  rp.frames = 0;
  // The series and frames keep the saved run's schedule, so a continued run's rows fall where
  // the uninterrupted run's do (a shorter series_interval than the saved run's starts sooner).
  rp.next_series = std::min(saved.next_series, st.engine.time + st.series_dt);
  rp.next_frame = saved.next_frame;
  rp.next_checkpoint = st.engine.time;
}

} // namespace interlock::solver
