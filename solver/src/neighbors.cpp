#include "interlock/solver/neighbors.hpp"

#include "interlock/core/error.hpp"

#include <algorithm>
#include <cmath>
#include <omp.h>

namespace interlock::solver {

bool NeighborList::stale(const Particles& p, const ThreadRanges& r) const {
  if (pos0_.size() != p.size())
    return true;
  const double lim = 0.25 * skin * skin;
  const int n = static_cast<int>(p.size());
  int moved = 0;
  on_ranges(r, n, [&](int, int lo, int hi) {
    int mine = 0;
    for (int i = lo; i < hi; ++i) {
      const V4 d = p.pos[i] - pos0_[i];
      mine |= dot(d, d) > lim;
    }
    if (mine) {
#pragma omp atomic write
      moved = 1;
    }
  });
  return moved != 0;
}

namespace {
// How far (a fraction of the step's neighbour entries) the threads' shares may drift before a
// cut moves: half a per cent of the work against the lines of the spheres a move hands over.
constexpr double kHold = 0.005;
} // namespace

void NeighborList::balance(int threads, ThreadRanges& r) const {
  const int n = start.empty() ? 0 : static_cast<int>(start.size()) - 1;
  threads = std::max(1, std::min(threads, n));
  const size_t nt = static_cast<size_t>(threads);
  if (r.rate.size() != nt)
    r.rate.assign(nt, 0.0);
  if (r.busy.size() == nt && r.work.size() == nt)
    for (size_t q = 0; q < nt; ++q)
      if (r.busy[q] > 0 && r.work[q] > 0) {
        const double now = r.work[q] / r.busy[q];
        r.rate[q] = r.rate[q] > 0 ? 0.95 * r.rate[q] + 0.05 * now : now;
      }
  double total = 0;
  for (double x : r.rate)
    total += x;
  const bool known = std::all_of(r.rate.begin(), r.rate.end(), [](double x) { return x > 0; });
  // A cut moves only when the threads' shares are off by more than kHold of a step's work: each
  // move hands the spheres across it (their lines) to the other core. (Cut q is read as it was
  // before it is set: the loop sets them in order.)
  const bool kept = r.cut.size() == nt + 1 && r.cut.back() == n;
  if (!kept)
    r.cut.assign(nt + 1, n);
  r.cut[0] = 0;
  const double entries = n > 0 ? start[n] : 0;
  const double slack = kHold * entries;
  double share = 0;
  for (size_t q = 1; q < nt; ++q) {
    share += known ? r.rate[q - 1] / total : 1.0 / static_cast<double>(nt);
    const auto target = static_cast<std::int32_t>(entries * share);
    if (kept && r.cut[q] >= r.cut[q - 1] && std::abs(start[r.cut[q]] - target) <= slack)
      continue;
    r.cut[q] = static_cast<int>(std::lower_bound(start.begin() + r.cut[q - 1], start.begin() + n, target) -
                                start.begin());
  }
}

void NeighborList::build(const Particles& p, const std::function<bool(int, int)>& excluded,
                         int threads, const ThreadRanges* ranges) {
  const size_t n = p.size();
  // Histories of pairs in contact, by stable ids (spheres may have been re-sorted): the old list
  // stays as it is until the new one is made, and a pair's old entry is in the old row of its
  // lower old index (a row has a few entries).
  const bool carry = pos0_.size() == n && !start.empty();
  std::vector<std::int32_t> old_at; // stable id -> index at the last build, or -1
  if (carry) {
    std::int32_t top = -1;
    for (std::int32_t id : old_id_)
      top = std::max(top, id);
    old_at.assign(static_cast<size_t>(top) + 1, -1);
    for (size_t i = 0; i < n; ++i)
      old_at[old_id_[i]] = static_cast<std::int32_t>(i);
  }
  auto history = [&](std::int32_t ida, std::int32_t idb, V4& h, V4& m) {
    h = m = V4{};
    if (!carry || static_cast<size_t>(std::max(ida, idb)) >= old_at.size())
      return;
    std::int32_t a = old_at[ida], b = old_at[idb];
    if (a < 0 || b < 0)
      return;
    if (a > b)
      std::swap(a, b);
    for (std::int32_t k = start[a]; k < start[a + 1]; ++k)
      if (j[k] == b) {
        if (fs[k].w != 0) {
          h = fs[k];
          m = k < static_cast<std::int32_t>(mr.size()) ? mr[k] : V4{};
        }
        return;
      }
  };

  double rmax = 0;
  double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
  for (const auto& q : p.pos) {
    rmax = std::max(rmax, q.w);
    lo[0] = std::min(lo[0], q.x), hi[0] = std::max(hi[0], q.x);
    lo[1] = std::min(lo[1], q.y), hi[1] = std::max(hi[1], q.y);
    lo[2] = std::min(lo[2], q.z), hi[2] = std::max(hi[2], q.z);
  }
  for (int k = 0; k < 3; ++k)
    if (!std::isfinite(lo[k]) || !std::isfinite(hi[k]))
      fail("solver",
           "the run diverged: a sphere's position is not finite (step too long for the stiffest "
           "contact or bond: lower [run] dt_safety or set a smaller dt)");
  // Cells at least the interaction range; larger (still correct, only slower) when the spheres
  // are spread so thinly that the grid would dwarf their number.
  double cell = 2 * rmax + skin;
  long dim[3];
  for (;;) {
    double cells = 1;
    for (int k = 0; k < 3; ++k) {
      dim[k] = std::max(1L, static_cast<long>(std::min((hi[k] - lo[k]) / cell, 1e9)) + 1);
      cells *= static_cast<double>(dim[k]);
    }
    if (cells <= 64.0 * static_cast<double>(n) + 4096)
      break;
    cell *= 2;
  }
  const size_t ncell = static_cast<size_t>(dim[0] * dim[1] * dim[2]);
  std::vector<std::int32_t> cstart(ncell + 1, 0), cof(n), members(n);
  for (size_t i = 0; i < n; ++i) {
    const auto& q = p.pos[i];
    const long cx = std::min(dim[0] - 1, static_cast<long>((q.x - lo[0]) / cell));
    const long cy = std::min(dim[1] - 1, static_cast<long>((q.y - lo[1]) / cell));
    const long cz = std::min(dim[2] - 1, static_cast<long>((q.z - lo[2]) / cell));
    cof[i] = static_cast<std::int32_t>((cz * dim[1] + cy) * dim[0] + cx);
    ++cstart[cof[i] + 1];
  }
  for (size_t c = 0; c < ncell; ++c)
    cstart[c + 1] += cstart[c];
  {
    std::vector<std::int32_t> fill(cstart.begin(), cstart.end() - 1);
    for (size_t i = 0; i < n; ++i)
      members[fill[cof[i]]++] = static_cast<std::int32_t>(i);
  }
  // Rows in blocks, one per thread, each into its own arrays, then laid end to end in block
  // order: the same list whatever the thread count. The old list is read (histories) until
  // every block is made; then each thread copies its block into place.
  const int nt = std::max(1, std::min(threads, static_cast<int>(n / 256) + 1));
  blocks_.resize(static_cast<size_t>(nt));
  std::vector<size_t> first_entry(static_cast<size_t>(nt) + 1, 0);
  // The step's ranges when they fit (each core reads the old rows it last wrote), else equal.
  const bool same = ranges && ranges->threads() == nt && ranges->size() == static_cast<int>(n);
  auto first = [&](int t) { return same ? static_cast<size_t>(ranges->cut[t]) : n * t / nt; };
  auto make_rows = [&](int t) {
    const size_t lo = first(t), hi = first(t + 1);
    RowBlock& b = blocks_[t];
    b.j.clear();
    b.count.clear();
    b.fs.clear();
    b.mr.clear();
    std::vector<std::int32_t> row;
    for (size_t i = lo; i < hi; ++i) {
      const auto& q = p.pos[i];
      const long c = cof[i];
      const long cx = c % dim[0], cy = (c / dim[0]) % dim[1], cz = c / (dim[0] * dim[1]);
      row.clear();
      for (long dz = -1; dz <= 1; ++dz)
        for (long dy = -1; dy <= 1; ++dy)
          for (long dx = -1; dx <= 1; ++dx) {
            const long x = cx + dx, y = cy + dy, z = cz + dz;
            if (x < 0 || y < 0 || z < 0 || x >= dim[0] || y >= dim[1] || z >= dim[2])
              continue;
            const long cc = (z * dim[1] + y) * dim[0] + x;
            // A cell's members are in index order: a cell of only earlier spheres (every cell
            // before i's own, once the spheres are sorted by cell) is passed over at once.
            const std::int32_t m1 = cstart[cc + 1];
            if (m1 == cstart[cc] || members[m1 - 1] <= static_cast<std::int32_t>(i))
              continue;
            std::int32_t m = cstart[cc];
            while (members[m] <= static_cast<std::int32_t>(i))
              ++m;
            for (; m < m1; ++m) {
              const std::int32_t o = members[m];
              const V4 d = p.pos[o] - q;
              const double cut = q.w + p.pos[o].w + skin;
              if (dot(d, d) < cut * cut && !excluded(static_cast<int>(i), o))
                row.push_back(o);
            }
          }
      std::sort(row.begin(), row.end());
      for (std::int32_t o : row) {
        b.j.push_back(o);
        V4 h, m;
        history(p.id[i], p.id[o], h, m);
        b.fs.push_back(h);
        b.mr.push_back(m);
      }
      b.count.push_back(static_cast<std::int32_t>(row.size()));
    }
  };
  auto place_rows = [&](int t) {
    RowBlock& b = blocks_[t];
    const size_t e = first_entry[t], lo = first(t);
    if (nt == 1) { // the whole list: the arrays trade places (the old ones are the next build's)
      j.swap(b.j);
      fs.swap(b.fs);
      mr.swap(b.mr);
    } else {
      std::copy(b.j.begin(), b.j.end(), j.begin() + e);
      std::copy(b.fs.begin(), b.fs.end(), fs.begin() + e);
      std::copy(b.mr.begin(), b.mr.end(), mr.begin() + e);
    }
    std::int32_t at = static_cast<std::int32_t>(e);
    for (size_t r = 0; r < b.count.size(); ++r) {
      at += b.count[r];
      start[lo + r + 1] = at;
    }
  };
#pragma omp parallel num_threads(nt) if (nt > 1)
  { // (a smaller team than asked for, nested or limited, takes the blocks in turn)
    for (int t = omp_get_thread_num(); t < nt; t += omp_get_num_threads())
      make_rows(t);
#pragma omp barrier
#pragma omp single
    {
      for (int u = 0; u < nt; ++u)
        first_entry[u + 1] = first_entry[u] + blocks_[u].j.size();
      if (nt > 1) {
        j.resize(first_entry[nt]);
        fs.resize(first_entry[nt]);
        mr.resize(first_entry[nt]);
      }
      start.resize(n + 1);
      start[0] = 0;
    } // (its barrier: the list's arrays have their new size)
    for (int t = omp_get_thread_num(); t < nt; t += omp_get_num_threads())
      place_rows(t);
  }
  forget_derived();
  pos0_ = p.pos;
  old_id_ = p.id;
  ++builds;
}

} // namespace interlock::solver
