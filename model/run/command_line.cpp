#include "model/run/command_line.h"

#include <filesystem>
#include <fstream>
#include <iostream>
#include <set>
#include <string>
#include <vector>

#include "des/dem_setup.h"
#include "model/fluid/gas_settings.h"
#include "model/input/keyword_docs.h"
#include "model/input/mfix_parser.h"
#include "model/run/batch.h"
#include "model/run/dem_step.h"
#include "model/run/gas_step.h"
#include "model/run/module_table.h"
#include "model/run/plugin_builder.h"
#include "model/run/parallel_support.h"
#include "model/run/plugin_loader.h"
#include "model/run/run_loop.h"
#include "tribofix/build_config.h"

namespace tribofix::run {
namespace {

constexpr const char* kUsage =
    "usage: tribofix [-f FILE] [KEY=VALUE ...] [--check] [-l LEVEL] [-h] [-v] [-p]\n"
    "       tribofix --keywords [--format text|markdown] [--output FILE]\n"
    "       tribofix build-usr [DIR]\n"
    "       tribofix batch [-f FILE] --vary KEY=v1,v2[,...] [--jobs N] [--out DIR] [KEY=VALUE ...]\n"
    "\n"
    "  -f, --file FILE    input file (default: mfix.dat, or the one *.mfx in this folder)\n"
    "  KEY=VALUE          override a keyword after the file (same checks; quotes optional)\n"
    "  --check            validate, print the resolved keywords (defaults marked) and exit\n"
    "  -l, --log LEVEL    console messages: ERROR, WARNING, STATUS (default) or INFO\n"
    "  --keywords         print the keyword registry (all keywords TriboFIX and MFIX know)\n"
    "  build-usr [DIR]    build DIR's usr_*.cpp/.f90 hooks into DIR/libtribofix_usr.so\n"
    "  batch ...          run scenarios (the cross product of --vary) and compare them\n"
    "                     (tribofix batch --help)\n"
    "  -p, --print-flags  print how this tribofix was built\n"
    "  -v, --version      print the version\n"
    "  -h, --help         print this help\n"
    "Outputs go to the current folder. MFIX.STOP there ends a run after the current step.\n";

struct CommandLine {
  std::filesystem::path input_file;
  std::vector<std::string> overrides;
  std::vector<int> override_positions;
  bool check = false;
  bool keywords = false;
  input::DocFormat format = input::DocFormat::Text;
  std::filesystem::path output;
  bool build_usr = false;
  std::filesystem::path build_dir = ".";
  LogLevel level = LogLevel::Status;
};

int usage_error(const std::string& message) {
  std::cerr << "tribofix: " << message << "\n" << kUsage;
  return 2;
}

std::filesystem::path default_input_file(std::string& error) {
  if (std::filesystem::exists("mfix.dat")) return "mfix.dat";
  std::vector<std::filesystem::path> projects;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(".", ec))
    if (entry.path().extension() == ".mfx") projects.push_back(entry.path().filename());
  if (projects.size() == 1) return projects.front();
  error = projects.empty() ? "no input file: mfix.dat not found in " + std::filesystem::current_path().string() +
                                 " (give -f FILE)"
                           : "no mfix.dat and several .mfx files here; choose one with -f FILE";
  return {};
}

void print_resolved(const input::Deck& deck, const std::filesystem::path& file, std::ostream& out) {
  out << "# TriboFIX " << TRIBOFIX_VERSION << " --check of " << file.string()
      << ": the keywords the run will use (file, then command-line overrides, then defaults)\n"
      << "# given\n";
  std::set<std::string> given;
  for (const auto& [key, entry] : deck.entries()) {
    const input::Keyword* kw = deck.registry().find(key.first);
    std::string line = key.first + key.second.to_string(kw->dims.size()) + " = " + input::to_mfix_syntax(entry.value);
    if (line.size() < 40) line.resize(40, ' ');
    out << line << "  ! " << entry.where.to_string() << "\n";
    given.insert(key.first);
  }
  out << "# defaults (implemented keywords not given)\n";
  for (const input::Keyword* kw : deck.registry().sorted()) {
    if (given.count(kw->name) || kw->defaults.empty()) continue;
    if (kw->status() != TFX_KW_IMPLEMENTED && kw->status() != TFX_KW_TRIBOFIX) continue;
    std::string line = kw->name;
    if (!kw->dims.empty()) line += kw->shape_text();
    line += " =";
    if (kw->defaults.size() == 1 && !kw->dims.empty())
      line += " " + std::to_string(kw->element_count()) + "*" + input::to_mfix_syntax(kw->defaults.front());
    else
      for (const input::Value& v : kw->defaults) line += " " + input::to_mfix_syntax(v);
    if (line.size() < 40) line.resize(40, ' ');
    out << line << "  ! default\n";
  }
}

int build_usr_command(const std::filesystem::path& dir) {
  try {
    const PluginBuild build = build_case_plugin(dir, dir, true);
    std::cout << "built " << build.library.string() << " from";
    for (const auto& source : build.sources) std::cout << " " << source.filename().string();
    std::cout << "\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "tribofix build-usr: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace

int tribofix_main(int argc, char** argv) {
  if (argc > 1 && std::string_view(argv[1]) == "batch") return batch_main(argc, argv);
  CommandLine cl;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    const auto next = [&](const char* what) -> const char* {
      if (i + 1 >= argc) return nullptr;
      (void)what;
      return argv[++i];
    };
    if (arg == "-h" || arg == "--help") {
      std::cout << kUsage;
      return 0;
    } else if (arg == "-v" || arg == "--version") {
      std::cout << "tribofix " << TRIBOFIX_VERSION << "\n";
      return 0;
    } else if (arg == "-p" || arg == "--print-flags") {
      std::cout << "tribofix " << TRIBOFIX_VERSION << "\n"
                << "C++ compiler      " << build_config::kCxxCompiler << "\n"
                << "Fortran compiler  " << (build_config::kHaveFortran ? build_config::kFortranCompiler : "(none)") << "\n"
                << "usr headers       " << build_config::kSourceRoot << "/usr\n";
      return 0;
    } else if (arg == "-f" || arg == "--file") {
      const char* value = next("FILE");
      if (!value) return usage_error(arg + " needs a file name");
      cl.input_file = value;
    } else if (arg == "-l" || arg == "--log") {
      const char* value = next("LEVEL");
      if (!value || !parse_log_level(value, cl.level))
        return usage_error(arg + " needs ERROR, WARNING, STATUS or INFO");
    } else if (arg == "--check") {
      cl.check = true;
    } else if (arg == "--keywords") {
      cl.keywords = true;
    } else if (arg == "--format") {
      const char* value = next("FORMAT");
      if (!value) return usage_error("--format needs text or markdown");
      if (std::string(value) == "markdown") cl.format = input::DocFormat::Markdown;
      else if (std::string(value) == "text") cl.format = input::DocFormat::Text;
      else return usage_error(std::string("--format ") + value + ": expected text or markdown");
    } else if (arg == "--output") {
      const char* value = next("FILE");
      if (!value) return usage_error("--output needs a file name");
      cl.output = value;
    } else if (arg == "build-usr" && i == 1) {
      cl.build_usr = true;
      if (i + 1 < argc) cl.build_dir = argv[++i];
    } else if (arg.find('=') != std::string::npos && arg.front() != '-') {
      cl.overrides.push_back(arg);
      cl.override_positions.push_back(i);
    } else {
      return usage_error("unknown argument '" + arg + "'");
    }
  }
  if (cl.build_usr) return build_usr_command(cl.build_dir);

  const input::KeywordRegistry registry = build_registry();
  if (cl.keywords) {
    if (cl.output.empty()) {
      input::write_keyword_docs(registry, cl.format, std::cout);
      return 0;
    }
    // Temporary name + rename: a failed write never leaves a truncated docs file.
    const std::filesystem::path temporary = cl.output.string() + ".tmp";
    {
      std::ofstream out(temporary);
      if (!out) return usage_error("cannot write " + temporary.string());
      input::write_keyword_docs(registry, cl.format, out);
    }
    std::filesystem::rename(temporary, cl.output);
    return 0;
  }

  if (cl.input_file.empty()) {
    std::string error;
    cl.input_file = default_input_file(error);
    if (cl.input_file.empty()) return usage_error(error);
  }
  const std::string file_label = cl.input_file.string();
  input::Deck deck(registry);
  input::Diagnostics diagnostics;
  input::parse_mfix_file(cl.input_file, deck, diagnostics);
  for (std::size_t n = 0; n < cl.overrides.size(); ++n)
    input::parse_override(cl.overrides[n], cl.override_positions[n], deck, diagnostics);

  // Cross-keyword checks; a keyword whose own line was already wrong is not reported twice.
  validate_input(deck, file_label, diagnostics);
  // Every rank of a parallel run parses the same deck: rank 0 reports.
  const bool report = world_ranks().rank == 0;
  if (report) diagnostics.print(std::cerr);
  if (diagnostics.has_errors()) {
    if (report) std::cerr << "tribofix: " << diagnostics.error_count() << " error" << (diagnostics.error_count() == 1 ? "" : "s")
              << " in " << file_label << (cl.overrides.empty() ? "" : " and the command line")
              << "; nothing was run.\n";
    return 1;
  }
  if (cl.check) {
    print_resolved(deck, cl.input_file, std::cout);
    return 0;
  }
  RunOptions options;
  options.input_file = cl.input_file;
  options.run_dir = std::filesystem::current_path();
  options.console_level = cl.level;
  std::vector<std::unique_ptr<StepStage>> stages;
  // CFD-DEM: gas and particles share the coupling; the gas stage goes first (MFIX's order: the
  // fluid step, then the DEM substeps in the new gas field).
  std::shared_ptr<CfdDemLink> link;
  if (fluid::gas_requested(deck) && des::dem_requested(deck)) link = std::make_shared<CfdDemLink>(deck);
  if (auto gas = make_gas_step(deck, cl.input_file, options.run_dir, link)) {
    stages.push_back(std::move(gas));
    options.max_outer_iterations = 0;  // the gas stage bounds its iterations (MAX_NIT per try, DT retries)
  }
  if (auto dem = make_dem_step(deck, cl.input_file, options.run_dir, link)) stages.push_back(std::move(dem));
  return run_simulation(deck, options, std::move(stages));
}

}  // namespace tribofix::run
