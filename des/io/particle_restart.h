// The particles in the run's restart file RUN_NAME_RES.h5 (issue 3 item 6).
//
// Group /particles (a tribofix::io::RestartSection):
//   attributes  format_version (1), count, next_id
//   real/<name> one float64 dataset per real column (fixed and runtime), attribute dtype, index
//   int/<name>  one int64 dataset per integer column
//   <part>/     the group of every part added with add_part (e.g. the contact history)
// Values are stored as native double / int64 with no conversion, so a continued run starts from
// bit-identical particle state. Reading first adds the runtime columns the file has and the store
// lacks (they are created as a run goes, after its restart is read), then checks that the file
// holds exactly the store's columns (same names, dtype, count) before it fills them, and names
// the first difference.
//
// Other DEM state goes in the same file through the array helpers below, usable in any restart
// group (the neighbour list's pair payloads, integrator state, counters).
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "des/particle_store.h"
#include "model/io/restart_section.h"

namespace tribofix::des::io {

inline constexpr int kParticleRestartVersion = 1;

class ParticleRestartSection final : public tribofix::io::RestartSection {
 public:
  // store must outlive the section. The group is "particles" unless another name is given.
  explicit ParticleRestartSection(ParticleStore& store, std::string group_name = "particles");

  const char* name() const override { return name_.c_str(); }
  // Throws tribofix::io::RestartError on any HDF5 failure.
  void write(hid_t group) const override;
  // Throws tribofix::io::RestartError naming the file and the column when the columns differ.
  void read(hid_t group) override;

  // Saves and restores part in the subgroup part.name() of this group (written after the columns,
  // read after them, so a part may rely on the restored store). part must outlive the section.
  void add_part(tribofix::io::RestartSection& part);

 private:
  ParticleStore& store_;
  std::string name_;
  std::vector<tribofix::io::RestartSection*> parts_;
};

// ---- named arrays in a restart group (throw tribofix::io::RestartError naming the dataset) ----
// width > 1 stores a (size / width, width) dataset, e.g. a 3-wide tangential spring per pair.
void write_restart_array(hid_t group, std::string_view name, std::span<const double> values,
                         std::size_t width = 1);
void write_restart_array(hid_t group, std::string_view name, std::span<const std::int64_t> values,
                         std::size_t width = 1);
void write_restart_array(hid_t group, std::string_view name, std::span<const std::uint64_t> values,
                         std::size_t width = 1);
// Reading checks dtype and width.
std::vector<double> read_restart_doubles(hid_t group, std::string_view name, std::size_t width = 1);
std::vector<std::int64_t> read_restart_int64s(hid_t group, std::string_view name, std::size_t width = 1);
std::vector<std::uint64_t> read_restart_uint64s(hid_t group, std::string_view name, std::size_t width = 1);
bool restart_has(hid_t group, std::string_view name);  // a dataset, group or attribute of that name

// Single values (attributes of the group): counters, flags, the integrator's first-step flag.
void write_restart_value(hid_t group, std::string_view name, double value);
void write_restart_value(hid_t group, std::string_view name, std::int64_t value);
double read_restart_real(hid_t group, std::string_view name);
std::int64_t read_restart_integer(hid_t group, std::string_view name);

}  // namespace tribofix::des::io
