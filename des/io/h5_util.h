// Small RAII layer over the HDF5 C API for the DEM's files (restart section, snapshots).
// Serial use with default property lists (style.md §D.2: the MPI-IO file access comes with the
// MPI issue). Every failure throws h5::Error with what was being done; no HDF5 error stack is
// printed (silence_errors()).
#pragma once

#include <hdf5.h>

#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace tribofix::des::io::h5 {

class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Owns one HDF5 identifier and closes it with the matching H5xclose.
class Handle {
 public:
  using Closer = herr_t (*)(hid_t);
  Handle() = default;
  Handle(hid_t id, Closer close) noexcept : id_(id), close_(close) {}
  ~Handle() { reset(); }
  Handle(Handle&& other) noexcept : id_(std::exchange(other.id_, H5I_INVALID_HID)), close_(other.close_) {}
  Handle& operator=(Handle&& other) noexcept {
    if (this != &other) {
      reset();
      id_ = std::exchange(other.id_, H5I_INVALID_HID);
      close_ = other.close_;
    }
    return *this;
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;

  hid_t get() const { return id_; }
  bool ok() const { return id_ >= 0; }
  void reset() noexcept {
    if (id_ >= 0 && close_ != nullptr) close_(id_);
    id_ = H5I_INVALID_HID;
  }

 private:
  hid_t id_ = H5I_INVALID_HID;
  Closer close_ = nullptr;
};

// Turns off HDF5's automatic error printing (we report errors ourselves).
void silence_errors();

Handle create_file(const std::string& path);          // truncates
Handle open_file_read_only(const std::string& path);
Handle create_group(hid_t where, const std::string& name);
Handle open_group(hid_t where, const std::string& name);
bool has_link(hid_t where, const std::string& name);  // a direct child of where
std::vector<std::string> child_names(hid_t group);    // in name order
std::string file_name(hid_t object);                  // the file an object lives in

// What a dataset holds.
struct DatasetShape {
  H5T_class_t type_class = H5T_NO_CLASS;
  std::size_t type_size = 0;
  bool is_signed = true;                // integers only
  std::vector<hsize_t> dims;
  std::size_t elements() const;
  std::string type_text() const;        // "float64", "int64", "uint64", "int32", ...
};
DatasetShape dataset_shape(hid_t where, const std::string& name);

// Creates a dataset of dims and writes data (contiguous, no filters); memory type = file type,
// so values are stored exactly as in memory (no conversion).
void write_dataset(hid_t where, const std::string& name, hid_t type, const void* data,
                   std::span<const hsize_t> dims);
// Reads a whole dataset into data (the caller sized it from dataset_shape).
void read_dataset(hid_t where, const std::string& name, hid_t memory_type, void* data);

template <class T> hid_t native_type();
template <> inline hid_t native_type<double>() { return H5T_NATIVE_DOUBLE; }
template <> inline hid_t native_type<std::int64_t>() { return H5T_NATIVE_INT64; }
template <> inline hid_t native_type<std::uint64_t>() { return H5T_NATIVE_UINT64; }
template <> inline hid_t native_type<std::int32_t>() { return H5T_NATIVE_INT32; }

// Scalar attributes.
void write_attribute(hid_t where, const char* name, double value);
void write_attribute(hid_t where, const char* name, std::int64_t value);
void write_attribute(hid_t where, const char* name, const std::string& value);
bool has_attribute(hid_t where, const char* name);
double read_double_attribute(hid_t where, const char* name);
std::int64_t read_int64_attribute(hid_t where, const char* name);
std::string read_string_attribute(hid_t where, const char* name);

}  // namespace tribofix::des::io::h5
