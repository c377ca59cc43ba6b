#include "model/run/module_state.h"

#include "des/io/h5_util.h"
#include "des/io/particle_restart.h"

namespace tribofix::run {

void ModuleStateSection::write(hid_t group) const {
  for (const auto& [module_name, module] : modules_) {
    const std::vector<double> state = module->checkpoint();
    if (!state.empty()) des::io::write_restart_array(group, module_name, std::span<const double>(state), 1);
  }
}

void ModuleStateSection::read(hid_t group) {
  saved_.clear();
  for (const std::string& child : des::io::h5::child_names(group)) saved_[child] = des::io::read_restart_doubles(group, child);
}

std::span<const double> ModuleStateSection::saved(const std::string& module_name) const {
  const auto it = saved_.find(module_name);
  if (it == saved_.end()) return {};
  return it->second;
}

}  // namespace tribofix::run
