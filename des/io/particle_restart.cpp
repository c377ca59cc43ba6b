#include "des/io/particle_restart.h"

#include <set>
#include <type_traits>

#include "des/io/h5_util.h"

namespace tribofix::des::io {
namespace {

constexpr const char* kRealGroup = "real";
constexpr const char* kIntGroup = "int";

std::string where_text(hid_t group) {
  return h5::file_name(group);
}

std::string group_path(hid_t group) {
  const ssize_t length = H5Iget_name(group, nullptr, 0);
  if (length <= 0) return "?";
  std::string name(static_cast<std::size_t>(length) + 1, '\0');
  H5Iget_name(group, name.data(), name.size());
  name.resize(static_cast<std::size_t>(length));
  return name;
}

void check_dataset_name(std::string_view name, std::string_view what) {
  if (name.empty() || name.find('/') != std::string_view::npos || name == "." || name == "..")
    throw tribofix::io::RestartError(std::string(what) + " name '" + std::string(name) +
                            "' cannot name an HDF5 dataset (empty, '.', '..' or containing '/')");
}

template <class T>
void write_array(hid_t group, std::string_view name, std::span<const T> values, std::size_t width) {
  check_dataset_name(name, "restart array");
  if (width == 0 || values.size() % width != 0)
    throw tribofix::io::RestartError("restart array '" + std::string(name) + "': " + std::to_string(values.size()) +
                            " values do not split into rows of " + std::to_string(width));
  try {
    if (width == 1) {
      const hsize_t dims[1] = {values.size()};
      h5::write_dataset(group, std::string(name), h5::native_type<T>(), values.data(), dims);
    } else {
      const hsize_t dims[2] = {values.size() / width, width};
      h5::write_dataset(group, std::string(name), h5::native_type<T>(), values.data(), dims);
    }
  } catch (const h5::Error& e) {
    throw tribofix::io::RestartError("restart group " + group_path(group) + ": " + e.what());
  }
}

template <class T>
void check_type(const h5::DatasetShape& shape, const std::string& what, const std::string& expected) {
  const bool matches = std::is_floating_point_v<T>
                           ? shape.type_class == H5T_FLOAT && shape.type_size == sizeof(T)
                           : shape.type_class == H5T_INTEGER && shape.type_size == sizeof(T) &&
                                 shape.is_signed == std::is_signed_v<T>;
  if (!matches) throw tribofix::io::RestartError(what + " is stored as " + shape.type_text() + ", expected " + expected);
}

template <class T>
std::vector<T> read_array(hid_t group, std::string_view name, std::size_t width, const char* expected) {
  const std::string what = where_text(group) + ": restart array " + group_path(group) + "/" + std::string(name);
  if (!h5::has_link(group, std::string(name))) throw tribofix::io::RestartError(what + " is missing");
  try {
    const h5::DatasetShape shape = h5::dataset_shape(group, std::string(name));
    check_type<T>(shape, what, expected);
    const std::size_t stored_width = shape.dims.size() == 2 ? static_cast<std::size_t>(shape.dims[1]) : 1;
    if (shape.dims.empty() || shape.dims.size() > 2 || stored_width != width)
      throw tribofix::io::RestartError(what + " has rows of " + std::to_string(stored_width) + " values, expected " +
                              std::to_string(width));
    std::vector<T> values(shape.elements());
    h5::read_dataset(group, std::string(name), h5::native_type<T>(), values.data());
    return values;
  } catch (const h5::Error& e) {
    throw tribofix::io::RestartError(what + ": " + e.what());
  }
}

// The columns of one kind in the file, checked against the store's.
struct ColumnCheck {
  const char* kind;       // "real" / "integer"
  const char* dtype;      // "float64" / "int64"
  std::vector<std::string> expected;
};

void check_columns(hid_t columns, const ColumnCheck& check, std::size_t count, const std::string& file,
                   const std::string& section) {
  const std::vector<std::string> stored = h5::child_names(columns);
  const std::set<std::string> stored_set(stored.begin(), stored.end());
  const std::set<std::string> expected_set(check.expected.begin(), check.expected.end());
  for (const std::string& name : check.expected) {
    if (!stored_set.count(name))
      throw tribofix::io::RestartError(file + ": restart group /" + section + " has no " + check.kind + " column '" +
                              name + "', which this run has (added by a module or by DES_USR_VAR_SIZE): the "
                              "restart was written by a run with other particle columns; use the same "
                              "modules and DES_USR_VAR_SIZE as that run, or start a NEW run");
  }
  for (const std::string& name : stored) {
    if (!expected_set.count(name))
      throw tribofix::io::RestartError(file + ": restart group /" + section + " has the " + check.kind + " column '" +
                              name + "', which this run does not have: select the module (or "
                              "DES_USR_VAR_SIZE) that adds it, as in the run that wrote the restart, or "
                              "start a NEW run");
    const h5::DatasetShape shape = h5::dataset_shape(columns, name);
    const std::string what = file + ": restart column /" + section + "/" + name;
    if (shape.type_text() != check.dtype)
      throw tribofix::io::RestartError(what + " is stored as " + shape.type_text() + ", this run expects " + check.dtype);
    if (shape.dims.size() != 1 || shape.dims[0] != count)
      throw tribofix::io::RestartError(what + " holds " + std::to_string(shape.elements()) + " values, but the restart "
                              "says " + std::to_string(count) + " particles (a damaged file)");
  }
}

}  // namespace

ParticleRestartSection::ParticleRestartSection(ParticleStore& store, std::string group_name)
    : store_(store), name_(std::move(group_name)) {
  check_dataset_name(name_, "restart group");
}

void ParticleRestartSection::add_part(tribofix::io::RestartSection& part) {
  const std::string part_name = part.name();
  check_dataset_name(part_name, "restart part");
  if (part_name == kRealGroup || part_name == kIntGroup)
    throw tribofix::io::RestartError("restart part name '" + part_name + "' is reserved for the particle columns");
  for (const tribofix::io::RestartSection* existing : parts_)
    if (part_name == existing->name()) throw tribofix::io::RestartError("restart part '" + part_name + "' added twice");
  parts_.push_back(&part);
}

void ParticleRestartSection::write(hid_t group) const {
  const std::size_t n = store_.size();
  try {
    h5::write_attribute(group, "format_version", static_cast<std::int64_t>(kParticleRestartVersion));
    h5::write_attribute(group, "count", static_cast<std::int64_t>(n));
    h5::write_attribute(group, "next_id", store_.next_id());
    const hsize_t dims[1] = {n};
    {
      h5::Handle reals = h5::create_group(group, kRealGroup);
      for (std::size_t c = 0; c < store_.real_column_count(); ++c) {
        const std::string& column = store_.real_column_name(c);
        check_dataset_name(column, "particle column");
        h5::write_dataset(reals.get(), column, H5T_NATIVE_DOUBLE, store_.column(c), dims);
        h5::Handle dataset(H5Dopen2(reals.get(), column.c_str(), H5P_DEFAULT), H5Dclose);
        h5::write_attribute(dataset.get(), "dtype", std::string("float64"));
        h5::write_attribute(dataset.get(), "index", static_cast<std::int64_t>(c));
      }
    }
    {
      h5::Handle ints = h5::create_group(group, kIntGroup);
      for (std::size_t c = 0; c < store_.int_column_count(); ++c) {
        const std::string& column = store_.int_column_name(c);
        check_dataset_name(column, "particle column");
        h5::write_dataset(ints.get(), column, H5T_NATIVE_INT64, store_.integer(static_cast<Int>(c)), dims);
        h5::Handle dataset(H5Dopen2(ints.get(), column.c_str(), H5P_DEFAULT), H5Dclose);
        h5::write_attribute(dataset.get(), "dtype", std::string("int64"));
        h5::write_attribute(dataset.get(), "index", static_cast<std::int64_t>(c));
      }
    }
  } catch (const h5::Error& e) {
    throw tribofix::io::RestartError("restart group /" + name_ + ": " + e.what());
  }
  for (const tribofix::io::RestartSection* part : parts_) {
    h5::Handle sub;
    try {
      sub = h5::create_group(group, part->name());
    } catch (const h5::Error& e) {
      throw tribofix::io::RestartError("restart group /" + name_ + ": " + e.what());
    }
    part->write(sub.get());
  }
}

void ParticleRestartSection::read(hid_t group) {
  const std::string file = where_text(group);
  std::size_t count = 0;
  try {
    if (!h5::has_attribute(group, "format_version"))
      throw tribofix::io::RestartError(file + ": restart group /" + name_ + " has no format_version (not written by "
                              "this TriboFIX)");
    const std::int64_t version = h5::read_int64_attribute(group, "format_version");
    if (version != kParticleRestartVersion)
      throw tribofix::io::RestartError(file + ": restart group /" + name_ + " has format " + std::to_string(version) +
                              ", this tribofix reads " + std::to_string(kParticleRestartVersion));
    const std::int64_t stored_count = h5::read_int64_attribute(group, "count");
    if (stored_count < 0) throw tribofix::io::RestartError(file + ": restart group /" + name_ + ": negative count");
    count = static_cast<std::size_t>(stored_count);
    for (const char* sub : {kRealGroup, kIntGroup})
      if (!h5::has_link(group, sub))
        throw tribofix::io::RestartError(file + ": restart group /" + name_ + " has no '" + sub + "' columns group");

    h5::Handle real_group = h5::open_group(group, kRealGroup);
    h5::Handle int_group = h5::open_group(group, kIntGroup);
    // Runtime columns (wall springs, integrator state, a module's charge, user variables) are
    // created by the run as it goes, after a restart is read: take them from the file. The
    // fixed columns must all be there, and nothing the store has may be missing.
    for (const std::string& stored : h5::child_names(real_group.get()))
      if (!store_.find_column(stored)) store_.add_column(stored);
    ColumnCheck reals{"real", "float64", {}};
    for (std::size_t c = 0; c < store_.real_column_count(); ++c) reals.expected.push_back(store_.real_column_name(c));
    ColumnCheck ints{"integer", "int64", {}};
    for (std::size_t c = 0; c < store_.int_column_count(); ++c) ints.expected.push_back(store_.int_column_name(c));
    check_columns(real_group.get(), reals, count, file, name_ + "/" + kRealGroup);
    check_columns(int_group.get(), ints, count, file, name_ + "/" + kIntGroup);
    for (const tribofix::io::RestartSection* part : parts_)
      if (!h5::has_link(group, part->name()))
        throw tribofix::io::RestartError(file + ": restart group /" + name_ + " has no part '" + part->name() +
                                "' (written by a run without it)");

    // Everything matches: now fill the store.
    store_.resize(count);
    for (std::size_t c = 0; c < store_.real_column_count(); ++c)
      h5::read_dataset(real_group.get(), store_.real_column_name(c), H5T_NATIVE_DOUBLE, store_.column(c));
    for (std::size_t c = 0; c < store_.int_column_count(); ++c)
      h5::read_dataset(int_group.get(), store_.int_column_name(c), H5T_NATIVE_INT64,
                       store_.integer(static_cast<Int>(c)));
    store_.set_next_id(h5::read_int64_attribute(group, "next_id"));
  } catch (const h5::Error& e) {
    throw tribofix::io::RestartError(file + ": restart group /" + name_ + ": " + e.what());
  }
  for (tribofix::io::RestartSection* part : parts_) {
    h5::Handle sub;
    try {
      sub = h5::open_group(group, part->name());
    } catch (const h5::Error& e) {
      throw tribofix::io::RestartError(file + ": restart group /" + name_ + ": " + e.what());
    }
    part->read(sub.get());
  }
}

void write_restart_array(hid_t group, std::string_view name, std::span<const double> values, std::size_t width) {
  write_array(group, name, values, width);
}
void write_restart_array(hid_t group, std::string_view name, std::span<const std::int64_t> values,
                         std::size_t width) {
  write_array(group, name, values, width);
}
void write_restart_array(hid_t group, std::string_view name, std::span<const std::uint64_t> values,
                         std::size_t width) {
  write_array(group, name, values, width);
}

std::vector<double> read_restart_doubles(hid_t group, std::string_view name, std::size_t width) {
  return read_array<double>(group, name, width, "float64");
}
std::vector<std::int64_t> read_restart_int64s(hid_t group, std::string_view name, std::size_t width) {
  return read_array<std::int64_t>(group, name, width, "int64");
}
std::vector<std::uint64_t> read_restart_uint64s(hid_t group, std::string_view name, std::size_t width) {
  return read_array<std::uint64_t>(group, name, width, "uint64");
}

bool restart_has(hid_t group, std::string_view name) {
  const std::string text(name);
  return h5::has_link(group, text) || h5::has_attribute(group, text.c_str());
}

void write_restart_value(hid_t group, std::string_view name, double value) {
  try {
    h5::write_attribute(group, std::string(name).c_str(), value);
  } catch (const h5::Error& e) {
    throw tribofix::io::RestartError("restart group " + group_path(group) + ": " + e.what());
  }
}

void write_restart_value(hid_t group, std::string_view name, std::int64_t value) {
  try {
    h5::write_attribute(group, std::string(name).c_str(), value);
  } catch (const h5::Error& e) {
    throw tribofix::io::RestartError("restart group " + group_path(group) + ": " + e.what());
  }
}

namespace {
template <class T, class Read>
T read_value(hid_t group, std::string_view name, Read read, bool want_float) {
  const std::string text(name);
  const std::string what = where_text(group) + ": restart value " + group_path(group) + "/" + text;
  if (!h5::has_attribute(group, text.c_str())) throw tribofix::io::RestartError(what + " is missing");
  h5::Handle attribute(H5Aopen(group, text.c_str(), H5P_DEFAULT), H5Aclose);
  h5::Handle type(H5Aget_type(attribute.get()), H5Tclose);
  const H5T_class_t type_class = H5Tget_class(type.get());
  if (type_class != (want_float ? H5T_FLOAT : H5T_INTEGER))
    throw tribofix::io::RestartError(what + " is stored as " + (type_class == H5T_FLOAT ? "a real" : "a non-real") +
                            ", expected " + (want_float ? "a real" : "an integer"));
  try {
    return read(group, text.c_str());
  } catch (const h5::Error& e) {
    throw tribofix::io::RestartError(what + ": " + e.what());
  }
}
}  // namespace

double read_restart_real(hid_t group, std::string_view name) {
  return read_value<double>(group, name, h5::read_double_attribute, true);
}

std::int64_t read_restart_integer(hid_t group, std::string_view name) {
  return read_value<std::int64_t>(group, name, h5::read_int64_attribute, false);
}

}  // namespace tribofix::des::io
