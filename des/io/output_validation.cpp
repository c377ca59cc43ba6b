#include "des/io/output_validation.h"

#include <cctype>
#include <cstdio>
#include <map>
#include <vector>

#include "model/input/validation.h"

namespace tribofix::des::io {
namespace {

using input::Index;
using input::location_of;

std::string show(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%G", value);
  return buffer;
}

std::string element(const std::string& name, int l) { return name + "(" + std::to_string(l) + ")"; }

bool safe_base_name(const std::string& name) {
  if (name.empty() || name.size() > 200 || name.front() == '.' || name.front() == '-') return false;
  for (char c : name)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.')) return false;
  return true;
}

// VTK regions that the input mentions: l of every explicitly set VTK_*(l, ...) / FRAME(l).
std::map<int, std::string> mentioned_regions(const input::Deck& deck) {
  std::map<int, std::string> regions;  // l -> first keyword seen
  for (const auto& [key, entry] : deck.entries()) {
    const std::string& name = key.first;
    if (name.rfind("VTK_", 0) != 0 && name != "FRAME") continue;
    const input::Keyword* keyword = deck.registry().find(name);
    if (!keyword || keyword->dims.empty() || keyword->dims[0].lower != 0 || keyword->dims[0].upper != 100) continue;
    regions.emplace(key.second.at[0], name);
  }
  return regions;
}

// A gas phase exists (fluid::gas_requested, not reachable from des/): RO_G0 non-zero, or MW_AVG.
bool gas_phase(const input::Deck& deck) {
  if (deck.defined("RO_G0")) return deck.real("RO_G0") != 0.0;
  return deck.defined("MW_AVG");
}

const char* kind_text(const std::string& data) {
  if (data == "C") return "cell fields (.vtu)";
  if (data == "G") return "STL geometry";
  if (data == "F") return "force chains";
  if (data == "N") return "glued particles";
  return "this kind";
}

}  // namespace

void validate_particle_output(const input::Deck& deck, const std::string& file, input::Diagnostics& diagnostics) {
  const auto error = [&](const std::string& keyword, const Index& index, const std::string& text) {
    diagnostics.error(location_of(deck, keyword, file, index), keyword, text);
  };
  const auto warning = [&](const std::string& keyword, const Index& index, const std::string& text) {
    diagnostics.warning(location_of(deck, keyword, file, index), keyword, text);
  };

  // ---- VTK regions ----
  const std::map<int, std::string> regions = mentioned_regions(deck);
  const bool write_vtk = deck.logical("WRITE_VTK_FILES");
  if (!write_vtk && !regions.empty()) {
    const auto& [l, name] = *regions.begin();
    warning(name, Index(l), "VTK region " + std::to_string(l) + " is given but WRITE_VTK_FILES = .F., so no VTK "
                            "files are written; set WRITE_VTK_FILES = .T. to write them");
  }
  if (write_vtk) {
    const long usr_size = deck.integer("DES_USR_VAR_SIZE");
    const input::Keyword* usr_var = deck.registry().find("VTK_PART_USR_VAR");
    const int usr_max = usr_var && usr_var->dims.size() == 2 ? usr_var->dims[1].upper : 0;
    std::map<std::string, int> bases;
    for (const auto& [l, first] : regions) {
      const std::string data = deck.string("VTK_DATA", l);
      const bool cells = data == "C";  // the gas cells (.vtu, model/fluid/gas_vtk.h)
      if (cells && !gas_phase(deck)) {
        const bool given = deck.find("VTK_DATA", l) != nullptr;
        error(given ? "VTK_DATA" : first, Index(l),
              "VTK region " + std::to_string(l) + " has VTK_DATA(" + std::to_string(l) + ") = 'C'" +
                  (given ? "" : " (the default)") + ", the gas cell fields, but this run has no gas phase (RO_G0 = 0): "
                  "set VTK_DATA(" + std::to_string(l) + ") = 'P' for particles or remove the region");
        continue;
      }
      if (data != "P" && !cells) {
        const bool given = deck.find("VTK_DATA", l) != nullptr;
        error(given ? "VTK_DATA" : first, Index(l),
              "VTK region " + std::to_string(l) + " has VTK_DATA" + "(" + std::to_string(l) + ") = '" + data + "'" +
                  (given ? "" : " (the default)") + ", " + kind_text(data) +
                  ", which TriboFIX does not write yet; only particle (VTK_DATA = 'P', .vtp) and gas cell "
                  "(VTK_DATA = 'C', .vtu) regions are written: set VTK_DATA(" + std::to_string(l) +
                  ") = 'P' or 'C', or remove the region");
        continue;
      }
      if (!deck.defined("VTK_DT", l))
        error("VTK_DATA", Index(l), std::string(cells ? "cell" : "particle") + " VTK region " + std::to_string(l) + " has no interval: give " +
                                        element("VTK_DT", l) + ", e.g. " + element("VTK_DT", l) + " = 0.01");
      if (!deck.defined("VTK_FILEBASE", l)) {
        error("VTK_DATA", Index(l), std::string(cells ? "cell" : "particle") + " VTK region " + std::to_string(l) + " has no file name: give " +
                                        element("VTK_FILEBASE", l) + ", e.g. " + element("VTK_FILEBASE", l) +
                                        " = 'PARTICLES'");
      } else {
        const std::string base = deck.string("VTK_FILEBASE", l);
        if (!safe_base_name(base))
          error("VTK_FILEBASE", Index(l), "'" + base + "' cannot name output files; expected letters, digits, "
                                          "'_', '-' or '.', not starting with '.' or '-' (use VTU_DIR for a folder)");
        const auto [it, inserted] = bases.emplace(base, l);
        if (!inserted)
          error("VTK_FILEBASE", Index(l), "VTK regions " + std::to_string(it->second) + " and " + std::to_string(l) +
                                          " both write '" + base + "'; give each region its own VTK_FILEBASE");
      }
      const char* faces[3][2] = {{"VTK_X_W", "VTK_X_E"}, {"VTK_Y_S", "VTK_Y_N"}, {"VTK_Z_B", "VTK_Z_T"}};
      for (const auto& pair : faces) {
        const auto lo = deck.real_if_defined(pair[0], l);
        const auto hi = deck.real_if_defined(pair[1], l);
        if (lo && hi && *lo > *hi)
          error(pair[1], Index(l), element(pair[1], l) + " = " + show(*hi) + " is below " + element(pair[0], l) +
                                       " = " + show(*lo) + "; expected " + element(pair[0], l) + " <= " +
                                       element(pair[1], l));
      }
      const auto t0 = deck.real_if_defined("VTK_T_START", l);
      const auto t1 = deck.real_if_defined("VTK_T_END", l);
      if (t0 && t1 && *t0 > *t1)
        error("VTK_T_END", Index(l), element("VTK_T_END", l) + " = " + show(*t1) + " is before " +
                                         element("VTK_T_START", l) + " = " + show(*t0) + ", so nothing is written");
      for (int i = 1; i <= usr_max; ++i) {
        if (!deck.logical("VTK_PART_USR_VAR", Index(l, i)) || i <= usr_size) continue;
        error("VTK_PART_USR_VAR", Index(l, i),
              "VTK_PART_USR_VAR(" + std::to_string(l) + "," + std::to_string(i) + ") asks for DES_USR_VAR(" +
                  std::to_string(i) + ") but DES_USR_VAR_SIZE = " + std::to_string(usr_size) +
                  "; raise DES_USR_VAR_SIZE to at least " + std::to_string(i));
      }
    }
    if (regions.empty())
      error("WRITE_VTK_FILES", Index(), "WRITE_VTK_FILES = .T. but no VTK region is given; TriboFIX writes "
                                        "particle regions: add e.g. VTK_DATA(1) = 'P', VTK_FILEBASE(1) = "
                                        "'PARTICLES', VTK_DT(1) = 0.01 (or set WRITE_VTK_FILES = .F.)");
  }

  // ---- legacy particle files and SPX_DT ----
  const bool print_des = deck.logical("PRINT_DES_DATA");
  if (print_des && deck.string("DES_OUTPUT_TYPE") != "PARAVIEW")
    error("DES_OUTPUT_TYPE", Index(), "DES_OUTPUT_TYPE = '" + deck.string("DES_OUTPUT_TYPE") +
                                          "' (Tecplot files) is not implemented; use 'PARAVIEW' (.vtp + .pvd) or "
                                          "a VTK particle region");
  if (print_des && !deck.defined("SPX_DT", 1))
    error("PRINT_DES_DATA", Index(), "PRINT_DES_DATA = .T. writes the particle files every SPX_DT(1), which is "
                                     "undefined; give e.g. SPX_DT(1) = 0.01");
  // SPX_DT elements that set nothing: with a gas phase, SPX_DT(1..3) set the gas snapshots.
  const bool gas = (deck.defined("RO_G0") && deck.real("RO_G0") != 0.0) || (!deck.defined("RO_G0") && deck.defined("MW_AVG"));
  std::vector<Index> idle;
  for (const auto& [key, entry] : deck.entries())
    if (key.first == "SPX_DT" && !(key.second.at[0] == 1 && print_des) && !(gas && key.second.at[0] <= 3))
      idle.push_back(key.second);
  if (!idle.empty()) {
    std::string list;
    for (const Index& index : idle) list += (list.empty() ? "" : ", ") + element("SPX_DT", index.at[0]);
    warning("SPX_DT", idle.front(),
            list + (idle.size() == 1 ? " has" : " have") + " no effect: TriboFIX writes no SPx files; SPX_DT(1) "
            "only sets the interval of the PRINT_DES_DATA particle files (use PART_SNAPSHOT_DT or a VTK particle "
            "region for particle output)");
  }
}

}  // namespace tribofix::des::io
