#pragma once
#include <mutex>

namespace beatfield::io {

// Debian's HDF5 is built without thread safety, and the dynamic beat writes its torso frames on a
// second thread: every entry into HDF5 holds this lock.
inline std::recursive_mutex& hdf5_mutex() {
  static std::recursive_mutex m;
  return m;
}

} // namespace beatfield::io
