// Contact effects on the contact table: pairs chosen by the roles of their materials.
#include "interlock/solver/effects/hooks.hpp"
#include "interlock/solver/setup.hpp"

namespace interlock::solver::effect_hooks {
namespace {
template <class F> void each_pair(Setup& st, F&& f) {
  auto& t = st.engine.table;
  for (int a = 0; a < t.n; ++a)
    for (int b = a; b < t.n; ++b) {
      auto p = t.get(a, b);
      if (f(a, b, p))
        t.set(a, b, p);
    }
}
bool agg(const MaterialRoles& r, int m) { return !r.grid[m] && !r.wall[m]; }
} // namespace

void rolling(Setup& st, const MaterialRoles& roles, const std::vector<double>& v) {
  each_pair(st, [&](int a, int b, contact::LinearParams& p) {
    if (!agg(roles, a) || !agg(roles, b))
      return false;
    p.rolling = 1; // elastic_plastic (contact/registry.cpp)
    p.mu_r = v[0];
    return true;
  });
}

void grid_friction(Setup& st, const MaterialRoles& roles, const std::vector<double>& v) {
  each_pair(st, [&](int a, int b, contact::LinearParams& p) {
    if (!((roles.grid[a] && agg(roles, b)) || (roles.grid[b] && agg(roles, a))))
      return false;
    p.mu *= v[0];
    return true;
  });
}

void wall_friction(Setup& st, const MaterialRoles& roles, const std::vector<double>& v) {
  each_pair(st, [&](int a, int b, contact::LinearParams& p) {
    if (roles.wall[a] == roles.wall[b])
      return false;
    p.mu = v[0];
    return true;
  });
}

} // namespace interlock::solver::effect_hooks
