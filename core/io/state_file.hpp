#pragma once
#include <Eigen/Core>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace beatfield::io {

// Named arrays of doubles: a solver's state to restart from, stored as one HDF5 dataset per name.
class StateArrays {
public:
  void put(const std::string& key, std::vector<double> values) { arrays_[key] = std::move(values); }
  void put(const std::string& key, const Eigen::VectorXd& v) {
    arrays_[key] = std::vector<double>(v.data(), v.data() + v.size());
  }
  void put(const std::string& key, double value) { arrays_[key] = {value}; }
  // The array under `key`, of `size` values unless size < 0; a FileError naming the file and the
  // key when it is missing or of another size.
  const std::vector<double>& get(const std::string& key, long size = -1) const;
  Eigen::VectorXd vector(const std::string& key, long size = -1) const;
  double scalar(const std::string& key) const { return get(key, 1)[0]; }
  bool contains(const std::string& key) const { return arrays_.count(key) > 0; }
  std::vector<std::string> keys() const; // in order

  // Written to file.part and renamed, so a run killed while writing keeps the previous file.
  void write(const std::filesystem::path& file) const;
  static StateArrays read(const std::filesystem::path& file);

private:
  std::filesystem::path source_; // the file read from, for errors
  std::map<std::string, std::vector<double>> arrays_;
};

} // namespace beatfield::io
