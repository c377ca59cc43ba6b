// Where the wall time of a CFD-DEM step goes: the gas solver (SIMPLE outer iterations), the DEM
// substeps, and the coupling (volume-fraction deposition, the gas-side drag exchange, the
// particle-side interpolation + drag + pressure force, the cell-centred gas fields). Runs the
// real tribofix on each case and reads RUN_NAME_timing.csv (cumulative wall seconds per stage,
// model/run/gas_step.cpp), differencing the row after the warm-up steps and the last row.
//
// Cases: a 2-D-ish fluidized bed of ~21k of the seed's PE particles (24 x 40 x 2 mm, 1 mm cells,
// LSD, 0.1 m/s = 4 u_mf), and the reduced Sippola column (tutorials/sippola_column/mfix.dat with
// IC_DES_NP(2,1) = 35100, DES_ES_MODEL = NONE) at three grids (2, 1, 0.5 mm cells) for the fluid
// step's cost against the grid size. Writes bench/results/cfd_dem_split.{md,json}.
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

struct Case {
  std::string name;
  std::string deck;                    // written as mfix.dat (empty: copy `copy_from`)
  std::string copy_from;
  std::vector<std::string> overrides;  // KEY=VALUE on the command line
  int warm_up = 5;                     // fluid steps left out of the averages
  std::string run_name;
};

const char* const kBed = R"(RUN_NAME = 'BED'
RUN_TYPE = 'NEW'
TIME = 0.0  TSTOP = 0.012  DT = 2.0E-4  DT_FAC = 1.0
X_MIN = 0.0  X_MAX = 0.024  Y_MIN = 0.0  Y_MAX = 0.040  Z_MIN = 0.0  Z_MAX = 0.002
IMAX = 24  JMAX = 40  KMAX = 2
RO_G0 = 1.204  MU_G0 = 1.81E-5
IC_X_W(1) = 0.0  IC_X_E(1) = 0.024  IC_Y_S(1) = 0.0  IC_Y_N(1) = 0.040  IC_Z_B(1) = 0.0  IC_Z_T(1) = 0.002
IC_EP_G(1) = 1.0  IC_U_G(1) = 0.0  IC_V_G(1) = 0.1  IC_W_G(1) = 0.0
IC_X_W(2) = 0.0  IC_X_E(2) = 0.024  IC_Y_S(2) = 0.0  IC_Y_N(2) = 0.016  IC_Z_B(2) = 0.0  IC_Z_T(2) = 0.002
IC_EP_G(2) = 0.7  IC_EP_S(2,1) = 0.3  IC_U_G(2) = 0.0  IC_V_G(2) = 0.1  IC_W_G(2) = 0.0  IC_DES_RAND(2,1) = 0.3
GENER_PART_CONFIG = .T.
BC_X_W(1) = 0.0  BC_X_E(1) = 0.024  BC_Y_S(1) = 0.0  BC_Y_N(1) = 0.0  BC_Z_B(1) = 0.0  BC_Z_T(1) = 0.002
BC_TYPE(1) = 'MI'  BC_EP_G(1) = 1.0  BC_U_G(1) = 0.0  BC_V_G(1) = 0.1  BC_W_G(1) = 0.0
BC_PO_APPLY_TO_DES(1) = .F.
BC_X_W(2) = 0.0  BC_X_E(2) = 0.024  BC_Y_S(2) = 0.040  BC_Y_N(2) = 0.040  BC_Z_B(2) = 0.0  BC_Z_T(2) = 0.002
BC_TYPE(2) = 'PO'  BC_P_G(2) = 0.0
MMAX = 1  SOLIDS_MODEL(1) = 'DEM'  D_P0(1) = 276.0E-6  RO_S0(1) = 960.0
DES_COLL_MODEL = 'LSD'  KN = 50.0  KN_W = 50.0  DES_EN_INPUT(1) = 0.9  DES_EN_WALL_INPUT(1) = 0.9
MEW = 0.3  MEW_W = 0.3
DRAG_TYPE = 'WEN_YU'
)";

std::string shell_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

std::vector<std::vector<std::string>> read_csv(const fs::path& file) {
  std::vector<std::vector<std::string>> rows;
  std::ifstream in(file);
  std::string line, cell;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> row;
    for (std::istringstream s(line); std::getline(s, cell, ',');) row.push_back(cell);
    rows.push_back(row);
  }
  return rows;
}

struct Split {
  double steps = 0, fluid = 0, volume_fraction = 0, gas_exchange = 0, particle_forces = 0, gas_fields = 0, dem = 0,
         output = 0, other = 0, outer = 0;
  double coupling() const { return volume_fraction + gas_exchange + particle_forces + gas_fields; }
  double total() const { return fluid + coupling() + dem + output + other; }
};

bool measure(const Case& c, Split& split, std::string& info) {
  const fs::path dir = fs::temp_directory_path() / ("cfd_dem_split_" + std::to_string(std::hash<std::string>{}(c.name)));
  fs::remove_all(dir);
  fs::create_directories(dir);
  if (!c.copy_from.empty()) fs::copy_file(c.copy_from, dir / "mfix.dat");
  else std::ofstream(dir / "mfix.dat") << c.deck;
  std::string command = "cd " + shell_quote(dir.string()) + " && " + shell_quote(TRIBOFIX_EXE) + " -l WARNING";
  for (const std::string& o : c.overrides) command += " " + shell_quote(o);
  command += " > run.out 2>&1";
  if (std::system(command.c_str()) != 0) {
    std::fprintf(stderr, "%s: tribofix failed, see %s/run.out\n", c.name.c_str(), dir.c_str());
    return false;
  }
  const auto rows = read_csv(dir / (c.run_name + "_timing.csv"));
  if (rows.size() < 3) return false;
  std::map<std::string, std::size_t> column;
  for (std::size_t k = 0; k < rows[0].size(); ++k) column[rows[0][k]] = k;
  const auto value = [&](const std::vector<std::string>& row, const char* name) { return std::stod(row.at(column.at(name))); };
  const std::vector<std::string>* first = nullptr;
  for (std::size_t r = 1; r < rows.size(); ++r)
    if (value(rows[r], "fluid_steps") >= c.warm_up) {
      first = &rows[r];
      break;
    }
  const std::vector<std::string>& last = rows.back();
  if (!first || first == &last) return false;
  const auto diff = [&](const char* name) { return value(last, name) - value(*first, name); };
  split.steps = diff("fluid_steps");
  split.fluid = diff("wall_fluid_s");
  split.volume_fraction = diff("wall_coupling_volume_fraction_s");
  split.gas_exchange = diff("wall_coupling_gas_exchange_s");
  split.particle_forces = diff("wall_coupling_particle_forces_s");
  split.gas_fields = diff("wall_coupling_gas_fields_s");
  split.dem = diff("wall_dem_s");
  split.output = diff("wall_gas_output_s");
  split.other = diff("wall_other_s");
  split.outer = diff("outer_iterations_total");
  // The log's setup lines: grid, particles, DTSOLID.
  std::ifstream log(dir / (c.run_name + ".LOG"));
  std::string line;
  std::smatch m;
  const std::regex cells(R"(gas: (\d+) x (\d+) x (\d+) cells)"), dem(R"(DEM: (\d+) particles, DTSOLID = ([0-9.E+-]+))");
  while (std::getline(log, line)) {
    if (std::regex_search(line, m, cells)) info += "cells " + m[1].str() + "x" + m[2].str() + "x" + m[3].str() + ", ";
    if (std::regex_search(line, m, dem)) info += m[1].str() + " particles, DTSOLID " + m[2].str();
  }
  fs::remove_all(dir);
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  bool quick = false;
  for (int i = 1; i < argc; ++i)
    if (std::string(argv[i]) == "--quick") quick = true;
  const std::string sippola = std::string(TRIBOFIX_SOURCE_DIR) + "/tutorials/sippola_column/mfix.dat";
  const std::vector<std::string> reduced = {"IC_DES_NP(2,1)=35100", "DES_ES_MODEL=NONE", "TSTOP=0.003"};
  std::vector<Case> cases;
  cases.push_back({"fluidized bed 24x40x2 mm, ~21k PE, LSD", kBed, "", {}, 10, "BED"});
  const auto sippola_case = [&](const char* name, int i, int j, int k) {
    Case c{name, "", sippola, reduced, 5, "SIPPOLA"};
    c.overrides.push_back("IMAX=" + std::to_string(i));
    c.overrides.push_back("JMAX=" + std::to_string(j));
    c.overrides.push_back("KMAX=" + std::to_string(k));
    cases.push_back(c);
  };
  sippola_case("reduced Sippola, 1 mm cells (the tutorial's grid)", 10, 60, 10);
  if (!quick) {
    sippola_case("reduced Sippola, 2 mm cells", 5, 30, 5);
    sippola_case("reduced Sippola, 0.5 mm cells", 20, 120, 20);
  }

  std::string md =
      "# cfd_dem_split: where a CFD-DEM step's wall time goes\n\nBuild: " TRIBOFIX_BENCH_BUILD
      ", one core (pinned), the real `tribofix` per case; RUN_NAME_timing.csv differenced between the row after the "
      "warm-up steps and the last row. ms per fluid step. fluid = SIMPLE outer iterations (momentum, pressure "
      "correction, Krylov solves); DEM = the substeps without the coupling inside them; coupling: eps = binning + "
      "weights + volume fraction (before the gas step and after every substep), gas drag = drag law per particle + "
      "deposition of the exchange terms, particle forces = interpolation + drag law + -V_p grad p every substep, "
      "fields = cell-centred u_g, grad p; out = gas monitor/snapshots; other = DEM outputs, restart, log.\n\n"
      "| case | setup | steps | outer it./step | fluid | DEM | coupling: eps | gas drag | particle forces | fields | out | other | "
      "total | fluid share | coupling share |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  std::string json = "{\n  \"benchmark\": \"cfd_dem_split\",\n  \"cases\": [\n";
  bool first_json = true;
  for (const Case& c : cases) {
    Split s;
    std::string info;
    std::fprintf(stderr, "running: %s\n", c.name.c_str());
    if (!measure(c, s, info)) return 1;
    const double per = 1e3 / s.steps;
    char row[900];
    std::snprintf(row, sizeof row,
                  "| %s | %s | %.0f | %.2f | %.2f | %.2f | %.2f | %.2f | %.2f | %.2f | %.2f | %.2f | %.2f | %.1f %% | %.1f %% |\n",
                  c.name.c_str(), info.c_str(), s.steps, s.outer / s.steps, s.fluid * per, s.dem * per,
                  s.volume_fraction * per, s.gas_exchange * per, s.particle_forces * per, s.gas_fields * per,
                  s.output * per, s.other * per, s.total() * per, 100.0 * s.fluid / s.total(),
                  100.0 * s.coupling() / s.total());
    md += row;
    std::printf("%s", row);
    std::snprintf(row, sizeof row,
                  "%s    {\"case\": \"%s\", \"setup\": \"%s\", \"steps\": %.0f, \"outer_iterations_per_step\": %.3f, "
                  "\"ms_per_step\": {\"fluid\": %.4f, \"dem\": %.4f, \"coupling_volume_fraction\": %.4f, "
                  "\"coupling_gas_exchange\": %.4f, \"coupling_particle_forces\": %.4f, \"coupling_gas_fields\": %.4f, "
                  "\"gas_output\": %.4f, \"other\": %.4f, \"total\": %.4f}, \"fluid_share\": %.4f, \"coupling_share\": %.4f}",
                  first_json ? "" : ",\n", c.name.c_str(), info.c_str(), s.steps, s.outer / s.steps, s.fluid * per,
                  s.dem * per, s.volume_fraction * per, s.gas_exchange * per, s.particle_forces * per,
                  s.gas_fields * per, s.output * per, s.other * per, s.total() * per, s.fluid / s.total(),
                  s.coupling() / s.total());
    json += row;
    first_json = false;
  }
  json += "\n  ]\n}\n";
  std::ofstream(std::string(TRIBOFIX_BENCH_RESULTS_DIR) + "/cfd_dem_split.md") << md;
  std::ofstream(std::string(TRIBOFIX_BENCH_RESULTS_DIR) + "/cfd_dem_split.json") << json;
  return 0;
}
