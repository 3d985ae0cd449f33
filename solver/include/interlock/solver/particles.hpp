#pragma once
// Sphere state as field arrays of padded vectors (one 32-byte load per field and sphere).
// Spheres are re-sorted in memory by position (cell order) now and then; `id` is each sphere's
// stable identity for histories, outputs and checkpoints.
#include "interlock/solver/state_array.hpp"
#include "interlock/solver/vec.hpp"

#include <cstdint>
#include <vector>

namespace interlock::solver {

struct Particles {
  StateArray<V4> pos;    // w: radius
  StateArray<V4> vel;    // w: inverse mass (0: fixed, or moved by its clump)
  StateArray<V4> omega;  // w: inverse moment of inertia
  StateArray<V4> force;  // w: unused
  StateArray<V4> torque; // w: unused
  StateArray<V4> fext;   // applied external force (loads), N
  StateArray<V4> rot;    // accumulated rotation, integral of omega dt (rad), as PFC reports it
  StateArray<double> inv_mass_c; // contact inverse mass (the clump's for members; 0 fixed)
  StateArray<std::int32_t> material;
  StateArray<std::int32_t> body;  // -1 free sphere, else clump index
  StateArray<std::int32_t> id;    // stable identity
  StateArray<std::uint8_t> flags; // kFixed, kGrid, kClamp

  static constexpr std::uint8_t kFixed = 1, kGrid = 2, kClamp = 4;

  size_t size() const { return pos.size(); }
  void add(const V4& p, double radius, double m, int material_id, int body_id, std::uint8_t f = 0);
  // Reorders every array by `order` (new index k holds old index order[k]), on up to `threads`.
  void permute(const std::vector<std::int32_t>& order, int threads = 1);
  // index_of[id] = current index (refreshed after each permutation)
  StateArray<std::int32_t> index_of;
  void refresh_index();
};

// Cell-order permutation: spheres sorted by the cell (of size `cell`) their centre lies in; a
// clump's members together, in the cell of their mean position.
std::vector<std::int32_t> spatial_order(const Particles& p, double cell);

} // namespace interlock::solver
