#include "interlock/solver/protocols/protocol.hpp"

#include "interlock/core/error.hpp"

namespace interlock::solver {

const std::vector<Protocol>& protocols() {
  static const std::vector<Protocol> p = {
      {"rib-tension", declare_rib_tension,
       "single-rib (or multi-rib) tension, MD or CMD: force per rib and per metre against strain, J2% "
       "secant (ASTM D6637; seeds 002, 003)",
       build_rib_tension},
      {"pullout", declare_pullout,
       "pullout box with a front slot, servo normal stress on top, clamp pulled outside the box at a "
       "ramped then constant rate (seeds 000, 002, 003)",
       build_pullout},
  };
  return p;
}

const Protocol& find_protocol(const std::string& name, const std::string& where) {
  std::string known;
  for (const auto& p : protocols()) {
    if (name == p.name)
      return p;
    known += (known.empty() ? "" : ", ") + std::string(p.name);
  }
  fail(where + " [protocol]", "test", name, "unknown test (known: " + known + ")");
}

} // namespace interlock::solver
