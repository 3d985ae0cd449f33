#pragma once
// Prepared specimens shared between runs (docs/protocols.md, "Prepared states"): a run with
// `[run] save_state` ends after the stage `save_state_after` and writes its complete state; a
// run with `[run] start_from` reads it and goes on with the next stage. The later run may differ
// from the preparing one only in what acts after the preparation: the contact laws, the contact
// effects, the protocol's loading keys (Protocol::test_keys, motion_keys, settings_motion_keys) and the
// output settings. Everything
// else is the state's identity and must agree, or the run is refused naming the first key that
// differs.
#include "interlock/solver/checkpoint.hpp"
#include "interlock/solver/scene.hpp"
#include "interlock/solver/setup.hpp"

#include <set>
#include <string>

namespace interlock::solver {

// One "key = value" line per thing the later run must share: protocol and its preparation keys,
// the run's physics keys, materials, bodies and their files, bond effects, the walls and the
// stages' names, and the stage the state was saved after (`saved_after`, an index); the
// protocol's loading keys too when that is at or past the stage they act from. With `known`
// (the line keys of a stored identity, before " = "), the lines of keys not among them that this
// scene leaves at their defaults are left out: a state saved by a build that did not know a key
// is accepted while the key keeps its default.
std::string preparation_identity(const Setup& st, const Scene& sc, int saved_after,
                                 const std::set<std::string>* known = nullptr);

// The stage index after which `[run] save_state_after` saves (-1: none); throws naming the key
// and the known stages when it names none of them.
int save_state_stage(const Setup& st, const Scene& sc);

// Reads the state into a freshly built setup: the engine and the report from the state, the
// contact table from this scene, the time step re-derived; the run's output starts afresh at
// the state's next stage.
void start_from_state(Setup& st, const Scene& sc, RunProgress& rp);

} // namespace interlock::solver
