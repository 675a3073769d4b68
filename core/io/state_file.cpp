#include "core/io/state_file.hpp"

#include "core/error.hpp"
#include "core/io/hdf5_lock.hpp"

#include <hdf5.h>

namespace beatfield::io {

const std::vector<double>& StateArrays::get(const std::string& key, long size) const {
  const auto it = arrays_.find(key);
  if (it == arrays_.end()) throw FileError(source_, "no state array '" + key + "'");
  if (size >= 0 && static_cast<long>(it->second.size()) != size)
    throw FileError(source_, "state array '" + key + "' has " + std::to_string(it->second.size()) +
                                 " values where this run needs " + std::to_string(size) +
                                 " (saved from another model or settings?)");
  return it->second;
}

Eigen::VectorXd StateArrays::vector(const std::string& key, long size) const {
  const std::vector<double>& v = get(key, size);
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

std::vector<std::string> StateArrays::keys() const {
  std::vector<std::string> k;
  for (const auto& entry : arrays_) k.push_back(entry.first);
  return k;
}

void StateArrays::write(const std::filesystem::path& file) const {
  const std::lock_guard<std::recursive_mutex> lock(hdf5_mutex());
  const std::filesystem::path part = file.string() + ".part";
  const hid_t h5 = H5Fcreate(part.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (h5 < 0) throw FileError(part, "cannot create the state file");
  bool ok = true;
  for (const auto& [key, values] : arrays_) {
    const hsize_t n = values.size();
    const hid_t space = H5Screate_simple(1, &n, nullptr);
    const hid_t set = H5Dcreate2(h5, key.c_str(), H5T_NATIVE_DOUBLE, space, H5P_DEFAULT,
                                 H5P_DEFAULT, H5P_DEFAULT);
    ok = ok && set >= 0 &&
         (n == 0 ||
          H5Dwrite(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()) >= 0);
    if (set >= 0) H5Dclose(set);
    H5Sclose(space);
  }
  ok = H5Fclose(h5) >= 0 && ok;
  if (!ok) throw FileError(part, "cannot write the state arrays (disk full?)");
  std::filesystem::rename(part, file);
}

StateArrays StateArrays::read(const std::filesystem::path& file) {
  if (!std::filesystem::exists(file)) throw FileError(file, "no such state file");
  const std::lock_guard<std::recursive_mutex> lock(hdf5_mutex());
  const hid_t h5 = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (h5 < 0) throw FileError(file, "not an HDF5 state file");
  StateArrays out;
  out.source_ = file;
  hsize_t count = 0;
  H5G_info_t info;
  if (H5Gget_info(h5, &info) >= 0) count = info.nlinks;
  std::string failed;
  for (hsize_t i = 0; i < count && failed.empty(); ++i) {
    const ssize_t len =
        H5Lget_name_by_idx(h5, ".", H5_INDEX_NAME, H5_ITER_INC, i, nullptr, 0, H5P_DEFAULT);
    std::string key(static_cast<size_t>(std::max<ssize_t>(len, 0)), '\0');
    H5Lget_name_by_idx(h5, ".", H5_INDEX_NAME, H5_ITER_INC, i, key.data(), key.size() + 1,
                       H5P_DEFAULT);
    const hid_t set = H5Dopen2(h5, key.c_str(), H5P_DEFAULT);
    if (set < 0) {
      failed = key;
      break;
    }
    const hid_t space = H5Dget_space(set);
    const hssize_t n = H5Sget_simple_extent_npoints(space);
    std::vector<double> values(static_cast<size_t>(std::max<hssize_t>(n, 0)));
    if (n < 0 || (n > 0 && H5Dread(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT,
                                   values.data()) < 0))
      failed = key;
    H5Sclose(space);
    H5Dclose(set);
    out.arrays_[key] = std::move(values);
  }
  H5Fclose(h5);
  if (!failed.empty()) throw FileError(file, "cannot read state array '" + failed + "'");
  return out;
}

} // namespace beatfield::io
