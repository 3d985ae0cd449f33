#pragma once
// Reading run.h5 (docs/formats.md) for the analyses: frames, series, the grids' tags.
// Also the writer of synthetic run files that the tests and benchmarks use, so that both
// directions share one definition of the layout.
#include "interlock/core/run_io.hpp"
#include "interlock/core/specimen.hpp"

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace interlock::postproc {

using Frame = RunFrame; // core/run_io.hpp: the one frame layout

struct GridTags {
  std::string name;
  int first_id = 0;
  std::vector<SphereTags> tags; // grid sphere k is run id first_id + k
  std::vector<Vec3> junction_centre;
  std::vector<Rib> ribs;
};

struct Series {
  std::vector<std::string> names;
  std::vector<double> values; // rows x names
  std::vector<std::string> stages; // names behind the "stage [-]" column (protocol runs)
  size_t rows() const { return names.empty() ? 0 : values.size() / names.size(); }
  // A series by its name with or without its unit ("triaxial.deviator" is
  // "triaxial.deviator [Pa]", not "triaxial.deviator_target [Pa]"); throws naming the source.
  std::vector<double> column(const std::string& name, const std::string& source) const;
  const std::string& full_name(const std::string& name, const std::string& source) const;

private:
  size_t index(const std::string& name, const std::string& source) const;
};

class RunFile {
public:
  explicit RunFile(const std::string& path);
  const std::string& path() const { return path_; }
  size_t frames() const { return frame_names_.size(); }
  double frame_time(size_t k) const;
  Frame frame(size_t k) const;          // throws naming the file and frame
  size_t frame_at(double time) const;   // the frame nearest a time
  Series series() const;
  std::vector<std::string> material_names() const;
  std::vector<GridTags> grids() const;  // empty when the run has no grid
  GridTags grid(const std::string& name) const; // "" = the only one; throws if absent
  // The figures the run's stages measured (/report: achieved density, peak force, ...); empty
  // for runs without one.
  std::vector<std::pair<std::string, double>> report() const;

private:
  std::string path_;
  std::vector<std::string> frame_names_;
};

// Writes a run file with the given frames, series and grids (tests, benchmarks, examples).
void write_run_file(const std::string& path, const std::vector<Frame>& frames, const Series& s,
                    const std::vector<GridTags>& grids, const std::vector<std::string>& materials);

} // namespace interlock::postproc
