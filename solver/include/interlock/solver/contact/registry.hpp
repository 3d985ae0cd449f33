#pragma once
// The contact parts, one row each: a scene names them ([contact.X] normal = "linear",
// tangential = "coulomb", rolling = "none" | "elastic_plastic"; bonds come from grid.h5 as
// "parallel_bond"). Adding a part is one file pair (contact/NAME.hpp) and one row here.
#include <string>
#include <vector>

namespace interlock::solver::contact {

enum class PartKind { Normal, Tangential, Rolling, Bond };

struct PartRow {
  const char* name;
  PartKind kind;
  int id;           // what the kernels switch on (per kind)
  const char* file; // where the law lives
  const char* doc;
};

const std::vector<PartRow>& parts();
// The id of the part `name` of `kind`; throws Error naming `where` and the known names.
int part_id(PartKind kind, const std::string& name, const std::string& where);

} // namespace interlock::solver::contact
