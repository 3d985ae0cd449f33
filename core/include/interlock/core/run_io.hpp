#pragma once
// Frames of run.h5 (docs/formats.md): one definition of their layout, written by the solver
// and read by postproc (and written by the tests' synthetic runs).
#include "interlock/core/specimen.hpp"

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace interlock {

class H5File;

struct RunFrame {
  double time = 0, step = 0;
  // Spheres, indexed by id.
  std::vector<Vec3> pos, vel, omega, rot; // rot: accumulated rotation (rad)
  std::vector<double> radius;
  std::vector<std::int32_t> material, body;
  std::vector<std::int8_t> flags;
  // Contacts: ids (two sphere ids, or sphere id and wall index), kind 0 sphere-sphere / 1 wall.
  std::vector<std::array<std::int32_t, 2>> cids;
  std::vector<std::int8_t> ckind;
  std::vector<Vec3> cpoint, cnormal, cfs;
  std::vector<double> cfn;
  // Bonds.
  std::vector<std::array<std::int32_t, 2>> bids;
  std::vector<std::int8_t> bclass, bbroken;
  std::vector<double> bstrain, bfn, bmt;
  std::vector<Vec3> bfs, bmb;
  // Walls.
  std::vector<Vec3> wpoint, wforce;
};

std::string frame_group(long index); // "/frames/NNNNNN"
// Missing per-sphere arrays (velocity, flags, ...) are written as zeros (body as -1).
void write_run_frame(H5File& f, long index, const RunFrame& fr);
RunFrame read_run_frame(const H5File& f, long index);
RunFrame read_run_frame(const H5File& f, const std::string& group);
// The file's frame groups in order ("/frames/000000", ...): every member of /frames named by its
// six-digit index, so a file whose numbering has gaps still lists what it holds.
std::vector<std::string> run_frame_groups(const H5File& f);

} // namespace interlock
