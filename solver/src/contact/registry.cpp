#include "interlock/solver/contact/registry.hpp"

#include "interlock/core/error.hpp"

namespace interlock::solver::contact {

const std::vector<PartRow>& parts() {
  static const std::vector<PartRow> rows = {
      {"linear", PartKind::Normal, 0, "contact/linear.hpp",
       "linear spring k_n (direct or deformability form) + viscous dashpot, no tension"},
      {"coulomb", PartKind::Tangential, 0, "contact/linear.hpp",
       "incremental linear spring k_s with Coulomb slip mu F_n, history in the contact plane"},
      {"none", PartKind::Rolling, 0, "", "no rolling resistance"},
      {"elastic_plastic", PartKind::Rolling, 1, "contact/rolling.hpp",
       "rolling spring k_r = 2.25 mu_r^2 R^2 k_n capped at mu_r R F_n (Ai et al. 2011)"},
      {"parallel_bond", PartKind::Bond, 0, "contact/parallel_bond.hpp",
       "linear parallel bond with softening table and strengths (from grid.h5)"},
  };
  return rows;
}

int part_id(PartKind kind, const std::string& name, const std::string& where) {
  std::string known;
  for (const auto& r : parts()) {
    if (r.kind != kind)
      continue;
    if (name == r.name)
      return r.id;
    known += (known.empty() ? "" : ", ") + std::string(r.name);
  }
  fail(where, "part", name, "unknown contact part (known: " + known + ")");
}

} // namespace interlock::solver::contact
