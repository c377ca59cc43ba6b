#include "des/io/h5_util.h"

namespace tribofix::des::io::h5 {

void silence_errors() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }

Handle create_file(const std::string& path) {
  silence_errors();
  Handle file(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose);
  if (!file.ok()) throw Error("cannot create the HDF5 file " + path);
  return file;
}

Handle open_file_read_only(const std::string& path) {
  silence_errors();
  Handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  if (!file.ok()) throw Error(path + " is not a readable HDF5 file");
  return file;
}

Handle create_group(hid_t where, const std::string& name) {
  Handle group(H5Gcreate2(where, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
  if (!group.ok()) throw Error("cannot create the HDF5 group '" + name + "'");
  return group;
}

Handle open_group(hid_t where, const std::string& name) {
  if (!has_link(where, name)) throw Error("no group '" + name + "'");
  Handle group(H5Gopen2(where, name.c_str(), H5P_DEFAULT), H5Gclose);
  if (!group.ok()) throw Error("cannot open the HDF5 group '" + name + "'");
  return group;
}

bool has_link(hid_t where, const std::string& name) {
  if (name.empty() || name.find('/') != std::string::npos) return false;
  return H5Lexists(where, name.c_str(), H5P_DEFAULT) > 0;
}

namespace {
#if H5_VERSION_GE(1, 12, 0)
using LinkInfo = H5L_info2_t;
#define TFX_H5_LITERATE H5Literate2
#else
using LinkInfo = H5L_info_t;
#define TFX_H5_LITERATE H5Literate
#endif

herr_t collect_name(hid_t, const char* name, const LinkInfo*, void* data) {
  static_cast<std::vector<std::string>*>(data)->emplace_back(name);
  return 0;
}
}  // namespace

std::vector<std::string> child_names(hid_t group) {
  std::vector<std::string> names;
  hsize_t position = 0;
  if (TFX_H5_LITERATE(group, H5_INDEX_NAME, H5_ITER_INC, &position, collect_name, &names) < 0)
    throw Error("cannot list an HDF5 group");
  return names;
}

std::string file_name(hid_t object) {
  const ssize_t length = H5Fget_name(object, nullptr, 0);
  if (length <= 0) return "<hdf5 file>";
  std::string name(static_cast<std::size_t>(length) + 1, '\0');
  H5Fget_name(object, name.data(), name.size());
  name.resize(static_cast<std::size_t>(length));
  return name;
}

std::size_t DatasetShape::elements() const {
  std::size_t n = 1;
  for (hsize_t d : dims) n *= static_cast<std::size_t>(d);
  return n;
}

std::string DatasetShape::type_text() const {
  const std::string bits = std::to_string(type_size * 8);
  switch (type_class) {
    case H5T_FLOAT: return "float" + bits;
    case H5T_INTEGER: return (is_signed ? "int" : "uint") + bits;
    case H5T_STRING: return "string";
    default: return "non-numeric";
  }
}

DatasetShape dataset_shape(hid_t where, const std::string& name) {
  if (!has_link(where, name)) throw Error("no dataset '" + name + "'");
  Handle dataset(H5Dopen2(where, name.c_str(), H5P_DEFAULT), H5Dclose);
  if (!dataset.ok()) throw Error("'" + name + "' is not a dataset");
  Handle type(H5Dget_type(dataset.get()), H5Tclose);
  Handle space(H5Dget_space(dataset.get()), H5Sclose);
  if (!type.ok() || !space.ok()) throw Error("cannot inspect the dataset '" + name + "'");
  DatasetShape shape;
  shape.type_class = H5Tget_class(type.get());
  shape.type_size = H5Tget_size(type.get());
  if (shape.type_class == H5T_INTEGER) shape.is_signed = H5Tget_sign(type.get()) == H5T_SGN_2;
  const int rank = H5Sget_simple_extent_ndims(space.get());
  if (rank < 0) throw Error("cannot read the shape of the dataset '" + name + "'");
  shape.dims.resize(static_cast<std::size_t>(rank));
  if (rank > 0) H5Sget_simple_extent_dims(space.get(), shape.dims.data(), nullptr);
  return shape;
}

void write_dataset(hid_t where, const std::string& name, hid_t type, const void* data,
                   std::span<const hsize_t> dims) {
  Handle space(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr), H5Sclose);
  if (!space.ok()) throw Error("cannot create the dataspace of '" + name + "'");
  Handle dataset(H5Dcreate2(where, name.c_str(), type, space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                 H5Dclose);
  if (!dataset.ok()) throw Error("cannot create the dataset '" + name + "'");
  hsize_t elements = 1;
  for (hsize_t d : dims) elements *= d;
  if (elements > 0 && H5Dwrite(dataset.get(), type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0)
    throw Error("cannot write the dataset '" + name + "' (disk full?)");
}

void read_dataset(hid_t where, const std::string& name, hid_t memory_type, void* data) {
  Handle dataset(H5Dopen2(where, name.c_str(), H5P_DEFAULT), H5Dclose);
  if (!dataset.ok()) throw Error("cannot open the dataset '" + name + "'");
  Handle space(H5Dget_space(dataset.get()), H5Sclose);
  if (H5Sget_simple_extent_npoints(space.get()) == 0) return;
  if (H5Dread(dataset.get(), memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0)
    throw Error("cannot read the dataset '" + name + "'");
}

namespace {
void write_scalar_attribute(hid_t where, const char* name, hid_t type, const void* value) {
  if (H5Aexists(where, name) > 0) H5Adelete(where, name);
  Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  Handle attribute(H5Acreate2(where, name, type, space.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  if (!attribute.ok() || H5Awrite(attribute.get(), type, value) < 0)
    throw Error(std::string("cannot write the HDF5 attribute '") + name + "'");
}

Handle open_attribute(hid_t where, const char* name) {
  if (H5Aexists(where, name) <= 0) throw Error(std::string("attribute '") + name + "' missing");
  Handle attribute(H5Aopen(where, name, H5P_DEFAULT), H5Aclose);
  if (!attribute.ok()) throw Error(std::string("cannot open the attribute '") + name + "'");
  return attribute;
}

template <class T>
T read_numeric_attribute(hid_t where, const char* name, hid_t type) {
  Handle attribute = open_attribute(where, name);
  Handle file_type(H5Aget_type(attribute.get()), H5Tclose);
  const H5T_class_t type_class = H5Tget_class(file_type.get());
  if (type_class != H5T_INTEGER && type_class != H5T_FLOAT)
    throw Error(std::string("attribute '") + name + "' is not a number");
  T value{};
  if (H5Aread(attribute.get(), type, &value) < 0)
    throw Error(std::string("cannot read the attribute '") + name + "'");
  return value;
}
}  // namespace

void write_attribute(hid_t where, const char* name, double value) {
  write_scalar_attribute(where, name, H5T_NATIVE_DOUBLE, &value);
}

void write_attribute(hid_t where, const char* name, std::int64_t value) {
  write_scalar_attribute(where, name, H5T_NATIVE_INT64, &value);
}

void write_attribute(hid_t where, const char* name, const std::string& value) {
  Handle type(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(type.get(), value.size() + 1);
  H5Tset_strpad(type.get(), H5T_STR_NULLTERM);
  write_scalar_attribute(where, name, type.get(), value.c_str());
}

bool has_attribute(hid_t where, const char* name) { return H5Aexists(where, name) > 0; }

double read_double_attribute(hid_t where, const char* name) {
  return read_numeric_attribute<double>(where, name, H5T_NATIVE_DOUBLE);
}

std::int64_t read_int64_attribute(hid_t where, const char* name) {
  return read_numeric_attribute<std::int64_t>(where, name, H5T_NATIVE_INT64);
}

std::string read_string_attribute(hid_t where, const char* name) {
  Handle attribute = open_attribute(where, name);
  Handle file_type(H5Aget_type(attribute.get()), H5Tclose);
  if (H5Tget_class(file_type.get()) != H5T_STRING || H5Tis_variable_str(file_type.get()) > 0)
    throw Error(std::string("attribute '") + name + "' is not a fixed-length string");
  const std::size_t size = H5Tget_size(file_type.get());
  std::string value(size, '\0');
  Handle memory_type(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(memory_type.get(), size);
  if (H5Aread(attribute.get(), memory_type.get(), value.data()) < 0)
    throw Error(std::string("cannot read the attribute '") + name + "'");
  value.resize(value.find('\0') == std::string::npos ? value.size() : value.find('\0'));
  return value;
}

}  // namespace tribofix::des::io::h5
