// Reading a restart file's arrays as raw bytes, for bit-identity tests of continued runs.
#pragma once

#include <gtest/gtest.h>
#include <hdf5.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace tribofix::testing {

using RestartArrays = std::vector<std::pair<std::string, std::vector<char>>>;

// Every dataset under /particles, by path, as raw bytes.
inline void collect(hid_t group, const std::string& path, std::vector<std::pair<std::string, std::vector<char>>>& out) {
  hsize_t count = 0;
  H5Gget_num_objs(group, &count);
  for (hsize_t k = 0; k < count; ++k) {
    char name[256];
    H5Gget_objname_by_idx(group, k, name, sizeof name);
    const std::string child = path + "/" + name;
    if (H5Gget_objtype_by_idx(group, k) == H5G_GROUP) {
      const hid_t sub = H5Gopen2(group, name, H5P_DEFAULT);
      collect(sub, child, out);
      H5Gclose(sub);
    } else {
      const hid_t set = H5Dopen2(group, name, H5P_DEFAULT);
      const hid_t type = H5Dget_type(set);
      const hid_t space = H5Dget_space(set);
      const auto bytes = static_cast<std::size_t>(H5Sget_simple_extent_npoints(space)) * H5Tget_size(type);
      std::vector<char> data(bytes);
      if (bytes) H5Dread(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data());
      out.emplace_back(child, std::move(data));
      H5Sclose(space);
      H5Tclose(type);
      H5Dclose(set);
    }
  }
}

// Every dataset under /<group> of the restart file, sorted by path.
inline RestartArrays particle_arrays(const std::filesystem::path& restart, const std::string& group_name = "particles") {
  std::vector<std::pair<std::string, std::vector<char>>> out;
  const hid_t file = H5Fopen(restart.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  EXPECT_GE(file, 0) << restart;
  if (file < 0) return out;
  const hid_t group = H5Gopen2(file, group_name.c_str(), H5P_DEFAULT);
  EXPECT_GE(group, 0) << group_name;
  if (group < 0) {
    H5Fclose(file);
    return out;
  }
  collect(group, "/" + group_name, out);
  H5Gclose(group);
  H5Fclose(file);
  std::sort(out.begin(), out.end());
  return out;
}


}  // namespace tribofix::testing
