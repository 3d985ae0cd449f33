#pragma once
// What the protocols do with a grid before it enters the engine: find it, measure it, choose
// its clamp (what sticks out of a box, or the grips of a tension test), cut it to a width.
#include "interlock/core/specimen.hpp"
#include "interlock/solver/setup.hpp"

#include <functional>
#include <vector>

namespace interlock::solver {

// The scene's [grid.NAME] called `name` (empty: the only one). Throws Error otherwise.
size_t grid_index(const Setup& st, const std::string& name, const std::string& where);

struct GridBox {
  Vec3 lo{}, hi{}; // of the sphere surfaces, m
};
GridBox grid_box(const Specimen& s);

// Tags as clamp exactly the spheres whose centre satisfies `in_clamp`; returns their indices.
std::vector<int> set_clamp(Specimen& s, const std::function<bool(const Vec3&)>& in_clamp);

// The clamp of grid `g` (indices into its specimen) once in the engine: the sum of the forces on
// its spheres (the grid's pull on the clamp), their mean displacement from the inserted
// position, and a prescribed velocity for all of them (angular velocity kept).
V4 clamp_force(const Setup& st, size_t g, const std::vector<int>& clamp);
V4 clamp_displacement(const Setup& st, size_t g, const std::vector<int>& clamp);
void set_clamp_velocity(Setup& st, size_t g, const std::vector<int>& clamp, const V4& v);
// An upper bound of the stiffness holding the clamp to the rest of the grid: (k_n + k_s) A
// summed over the intact bonds with one end in the clamp, N/m.
double clamp_stiffness(const Setup& st, size_t g, const std::vector<int>& clamp);

// Keeps only the spheres `keep` accepts, with the bonds between them (a specimen cut from a
// roll, as a laboratory cuts a single rib).
Specimen cut(const Specimen& s, const std::function<bool(size_t)>& keep);

} // namespace interlock::solver
