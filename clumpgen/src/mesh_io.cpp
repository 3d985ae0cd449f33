// Mesh input through assimp; ASCII STL output; a file hash for provenance.
#include "interlock/clumpgen/mesh.hpp"
#include "interlock/core/atomic_file.hpp"
#include "interlock/core/error.hpp"

#include <algorithm>
#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <cstdio>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>

namespace interlock::clumpgen {

Mesh load_mesh(const std::string& path) {
  namespace fs = std::filesystem;
  if (!fs::exists(path))
    fail(path, "no such file");
  if (fs::is_directory(path))
    fail(path, "is a folder, expected a mesh file");
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  if (ext != ".stl" && ext != ".obj" && ext != ".ply")
    fail(path, "format", ext.empty() ? "(none)" : ext, "unknown mesh format (expected .stl, .obj or .ply)");
  Assimp::Importer imp;
  const aiScene* sc = imp.ReadFile(path, aiProcess_Triangulate);
  if (!sc || !sc->mRootNode)
    fail(path, std::string("cannot read mesh: ") + imp.GetErrorString());
  Mesh m;
  for (unsigned k = 0; k < sc->mNumMeshes; ++k) {
    const aiMesh* am = sc->mMeshes[k];
    const int base = static_cast<int>(m.v.size());
    for (unsigned i = 0; i < am->mNumVertices; ++i)
      m.v.push_back({am->mVertices[i].x, am->mVertices[i].y, am->mVertices[i].z});
    for (unsigned i = 0; i < am->mNumFaces; ++i) {
      const aiFace& f = am->mFaces[i];
      if (f.mNumIndices != 3)
        continue; // points and lines carry no volume
      m.f.push_back({base + static_cast<int>(f.mIndices[0]), base + static_cast<int>(f.mIndices[1]),
                     base + static_cast<int>(f.mIndices[2])});
    }
  }
  if (m.f.empty())
    fail(path, "empty mesh: no triangles");
  for (const auto& p : m.v)
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
      fail(path, "vertex", fmt::format("{} {} {}", p[0], p[1], p[2]), "not finite");
  return m;
}

void transform(Mesh& m, double scale, const Vec3& shift) {
  for (auto& p : m.v)
    for (int k = 0; k < 3; ++k)
      p[k] = scale * p[k] + shift[k];
}

void write_stl(const std::string& path, const Mesh& m) {
  AtomicPath out(path);
  {
    std::ofstream f(out.tmp());
    f << "solid interlock\n";
    for (const auto& t : m.f) {
      const auto &a = m.v[t[0]], &b = m.v[t[1]], &c = m.v[t[2]];
      const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
      const double w[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
      double n[3] = {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]};
      const double l = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
      for (double& x : n)
        x = l > 0 ? x / l : 0;
      f << fmt::format("facet normal {:.9g} {:.9g} {:.9g}\n outer loop\n", n[0], n[1], n[2]);
      for (const auto* p : {&a, &b, &c})
        f << fmt::format("  vertex {:.12g} {:.12g} {:.12g}\n", (*p)[0], (*p)[1], (*p)[2]);
      f << " endloop\nendfacet\n";
    }
    f << "endsolid interlock\n";
    if (!f)
      fail(path, "write failed");
  }
  out.commit();
}

void write_stl_binary(const std::string& path, const Mesh& m) {
  AtomicPath out(path);
  {
    std::ofstream f(out.tmp(), std::ios::binary);
    char header[80] = "interlock binary STL";
    f.write(header, 80);
    const auto n = static_cast<std::uint32_t>(m.f.size());
    f.write(reinterpret_cast<const char*>(&n), 4);
    for (const auto& t : m.f) {
      float v[12] = {0, 0, 0}; // normal left zero: readers recompute it from the winding
      for (int k = 0; k < 3; ++k)
        for (int j = 0; j < 3; ++j)
          v[3 + 3 * k + j] = static_cast<float>(m.v[t[k]][j]);
      f.write(reinterpret_cast<const char*>(v), 48);
      const std::uint16_t attr = 0;
      f.write(reinterpret_cast<const char*>(&attr), 2);
    }
    if (!f)
      fail(path, "write failed");
  }
  out.commit();
}

std::string file_hash(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::uint64_t h = 1469598103934665603ull;
  char buf[65536];
  while (in.read(buf, sizeof buf) || in.gcount() > 0) {
    for (std::streamsize i = 0; i < in.gcount(); ++i) {
      h ^= static_cast<unsigned char>(buf[i]);
      h *= 1099511628211ull;
    }
    if (!in)
      break;
  }
  return fmt::format("fnv1a64:{:016x}", h);
}

} // namespace interlock::clumpgen
