// The modules' own restart state (usr::Module::checkpoint / restore): one dataset per module in
// the restart group "modules", named after the module's table entry.
#pragma once

#include <map>
#include <span>
#include <string>
#include <vector>

#include "model/io/restart_section.h"
#include "usr/tribofix_module.h"

namespace tribofix::run {

class ModuleStateSection final : public io::RestartSection {
 public:
  const char* name() const override { return "modules"; }
  void add(std::string module_name, const usr::Module* module) { modules_.emplace_back(std::move(module_name), module); }
  void write(hid_t group) const override;
  void read(hid_t group) override;
  // What the restart file holds for a module (empty when nothing).
  std::span<const double> saved(const std::string& module_name) const;

 private:
  std::vector<std::pair<std::string, const usr::Module*>> modules_;
  std::map<std::string, std::vector<double>> saved_;
};

}  // namespace tribofix::run
