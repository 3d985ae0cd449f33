#pragma once
// A thin HDF5 wrapper: datasets of double / int32 / int8 with up to two dimensions, string and
// number attributes on groups. The HDF5 headers stay inside h5.cpp.
#include <cstdint>
#include <string>
#include <vector>

namespace interlock {

class H5File {
public:
  static H5File create(const std::string& path);
  static H5File open(const std::string& path);
  static H5File open_rw(const std::string& path);
  void remove(const std::string& path); // unlink a dataset or group if present
  void flush();                         // everything written so far onto the disk
  H5File(H5File&& o) noexcept;
  H5File& operator=(H5File&&) = delete;
  H5File(const H5File&) = delete;
  ~H5File();

  void group(const std::string& path); // creates intermediate groups
  bool exists(const std::string& path) const;

  void write(const std::string& path, const std::vector<double>& v, size_t cols = 1);
  void write(const std::string& path, const std::vector<std::int32_t>& v, size_t cols = 1);
  void write(const std::string& path, const std::vector<std::int8_t>& v, size_t cols = 1);
  void attr(const std::string& obj, const std::string& name, const std::string& value);
  void attr(const std::string& obj, const std::string& name, double value);

  // Reading; `cols` receives the second dimension (1 for vectors). Throw Error naming the file
  // and dataset when missing or of the wrong shape.
  std::vector<double> read_f64(const std::string& path, size_t* cols = nullptr) const;
  std::vector<std::int32_t> read_i32(const std::string& path, size_t* cols = nullptr) const;
  std::vector<std::int8_t> read_i8(const std::string& path, size_t* cols = nullptr) const;
  std::string attr_text(const std::string& obj, const std::string& name) const;
  double attr_number(const std::string& obj, const std::string& name) const;
  bool has_attr(const std::string& obj, const std::string& name) const;
  std::vector<std::string> attr_names(const std::string& obj) const;
  // The names of a group's members in name order; empty when the group does not exist.
  std::vector<std::string> members(const std::string& group) const;

  const std::string& path() const { return path_; }

private:
  H5File(std::int64_t id, std::string path) : id_(id), path_(std::move(path)) {}
  std::int64_t id_ = -1;
  std::string path_;
};

} // namespace interlock
