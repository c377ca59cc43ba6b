#include "model/run/plugin_builder.h"

#include <dlfcn.h>
#include <fcntl.h>
#include <spawn.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <ctime>
#include <fstream>
#include <map>
#include <optional>
#include <regex>
#include <sstream>
#include <string>
#include <system_error>
#include <utility>

#include "model/run/plugin_loader.h"
#include "tribofix/build_config.h"
#include "usr/tribofix_usr.h"

namespace tribofix::run {
namespace fs = std::filesystem;
namespace {

enum class Language { kCxx, kC, kFortran };

std::optional<Language> language_of(const fs::path& file) {
  const std::string name = file.filename().string();
  if (name.rfind("usr_", 0) != 0) return std::nullopt;
  const std::string ext = file.extension().string();
  if (ext == ".cpp") return Language::kCxx;
  if (ext == ".c") return Language::kC;
  if (ext == ".f90" || ext == ".F90") return Language::kFortran;
  return std::nullopt;
}

std::string errno_text(int err) { return std::error_code(err, std::generic_category()).message(); }

// ---- small POSIX RAII helpers ----

class UniqueFd {
 public:
  explicit UniqueFd(int fd = -1) : fd_(fd) {}
  UniqueFd(UniqueFd&& o) noexcept : fd_(std::exchange(o.fd_, -1)) {}
  UniqueFd& operator=(UniqueFd&& o) noexcept {
    if (this != &o) {
      reset();
      fd_ = std::exchange(o.fd_, -1);
    }
    return *this;
  }
  UniqueFd(const UniqueFd&) = delete;
  UniqueFd& operator=(const UniqueFd&) = delete;
  ~UniqueFd() { reset(); }
  int get() const { return fd_; }
  void reset() {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
  }

 private:
  int fd_;
};

// Exclusive flock for the duration of a build; released when the descriptor closes. The lock
// file itself stays: deleting it would let two builders lock two different inodes.
UniqueFd lock_build_dir(const fs::path& output_dir) {
  const fs::path lock_path = output_dir / ".usr_build.lock";
  UniqueFd fd(::open(lock_path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644));
  if (fd.get() < 0) {
    throw PluginError("cannot create the usr build lock " + lock_path.string() + ": " +
                      errno_text(errno));
  }
  while (::flock(fd.get(), LOCK_EX) != 0) {
    if (errno != EINTR) {
      throw PluginError("cannot lock " + lock_path.string() + ": " + errno_text(errno));
    }
  }
  return fd;
}

// A scratch directory (objects, Fortran .mod files of the case) removed however the build ends.
class ScratchDir {
 public:
  explicit ScratchDir(fs::path path) : path_(std::move(path)) {
    std::error_code ec;
    fs::remove_all(path_, ec);  // a leftover of a crashed build with a recycled pid
    fs::create_directories(path_, ec);
    if (ec) {
      throw PluginError("cannot create the usr build directory " + path_.string() + ": " +
                        ec.message());
    }
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  ~ScratchDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

void write_all(int fd, const std::string& text) {
  const char* p = text.data();
  std::size_t left = text.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      return;  // the log is a convenience; a full disk will fail the compiler anyway
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
}

std::string shell_quoted(const std::string& arg) {
  const bool plain = !arg.empty() && std::all_of(arg.begin(), arg.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) != 0 || std::strchr("_-+=/.,:@%", c) != nullptr;
  });
  if (plain) return arg;
  std::string q = "'";
  for (char c : arg) {
    if (c == '\'') {
      q += "'\\''";
    } else {
      q += c;
    }
  }
  return q + "'";
}

std::string command_line(const std::vector<std::string>& argv) {
  std::string line;
  for (const std::string& a : argv) {
    if (!line.empty()) line += ' ';
    line += shell_quoted(a);
  }
  return line;
}

struct CommandResult {
  int exit_status = 0;   // 0 = success
  std::string what;      // "exited with status 1", "was killed by signal 9"
  std::string output;    // what this command wrote (stdout + stderr)
};

// Runs argv (no shell: paths may hold spaces or quotes) with stdout and stderr appended to the
// log, and returns what it wrote there.
CommandResult run_logged(const std::vector<std::string>& argv, int log_fd) {
  write_all(log_fd, "$ " + command_line(argv) + "\n");
  const off_t begin = ::lseek(log_fd, 0, SEEK_CUR);

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_adddup2(&actions, log_fd, STDOUT_FILENO);
  posix_spawn_file_actions_adddup2(&actions, log_fd, STDERR_FILENO);

  std::vector<std::string> args = argv;  // posix_spawn wants char*, not const char*
  std::vector<char*> cargs;
  cargs.reserve(args.size() + 1);
  for (std::string& a : args) cargs.push_back(a.data());
  cargs.push_back(nullptr);

  pid_t pid = -1;
  const int rc = ::posix_spawnp(&pid, cargs[0], &actions, nullptr, cargs.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) {
    write_all(log_fd, "cannot run " + argv[0] + ": " + errno_text(rc) + "\n");
    throw PluginError("cannot run the compiler " + argv[0] + ": " + errno_text(rc));
  }

  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) throw PluginError("waiting for " + argv[0] + ": " + errno_text(errno));
  }

  CommandResult result;
  if (WIFEXITED(status)) {
    result.exit_status = WEXITSTATUS(status);
    result.what = "exited with status " + std::to_string(result.exit_status);
  } else {
    result.exit_status = 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
    result.what = WIFSIGNALED(status) ? "was killed by signal " + std::to_string(WTERMSIG(status))
                                      : "ended abnormally";
  }

  // The child advanced the shared file offset; read back what it appended.
  const off_t end = ::lseek(log_fd, 0, SEEK_END);
  if (begin >= 0 && end > begin) {
    result.output.resize(static_cast<std::size_t>(end - begin));
    const ssize_t n = ::pread(log_fd, result.output.data(), result.output.size(), begin);
    result.output.resize(n > 0 ? static_cast<std::size_t>(n) : 0U);
  }
  return result;
}

// The compiler's first error lines for the exception message: from a few lines before the first
// line mentioning "error" (gfortran prints the location and source line before "Error:").
std::string first_error_lines(const std::string& output) {
  std::vector<std::string> lines;
  std::istringstream in(output);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  if (lines.empty()) return "  (the compiler printed nothing)";
  std::size_t first = 0;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    std::string lower = lines[i];
    std::transform(lower.begin(), lower.end(), lower.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (lower.find("error") != std::string::npos) {
      first = i >= 4 ? i - 4 : 0;
      break;
    }
  }
  constexpr std::size_t kMaxLines = 15;
  std::string text;
  for (std::size_t i = first; i < lines.size() && i < first + kMaxLines; ++i) {
    text += "  " + lines[i] + "\n";
  }
  if (lines.size() > first + kMaxLines) text += "  ...\n";
  text.pop_back();  // the caller decides how the message ends
  return text;
}

// ---- Fortran compile order: a file that USEs a module must come after the file defining it ----

struct FortranUnits {
  std::vector<std::string> provides;  // lower-case module names
  std::vector<std::string> uses;
};

FortranUnits scan_fortran(const fs::path& file) {
  static const std::regex module_re(R"(^\s*module\s+([a-z_]\w*)\s*$)");
  static const std::regex use_re(R"(^\s*use\s*(,\s*(non_)?intrinsic\s*)?(::)?\s*([a-z_]\w*))");
  FortranUnits units;
  std::ifstream in(file);
  for (std::string line; std::getline(in, line);) {
    if (const auto bang = line.find('!'); bang != std::string::npos) line.erase(bang);
    std::transform(line.begin(), line.end(), line.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    std::smatch m;
    if (std::regex_search(line, m, module_re)) {
      const std::string name = m[1].str();
      if (name != "procedure") units.provides.push_back(name);  // "module procedure" lists
    } else if (std::regex_search(line, m, use_re)) {
      const bool intrinsic = m[1].matched && !m[2].matched;
      if (!intrinsic) units.uses.push_back(m[4].str());
    }
  }
  return units;
}

// Stable topological order (name order where free); cycles or unknown modules keep name order
// and leave the diagnosis to the compiler.
std::vector<fs::path> fortran_compile_order(const std::vector<fs::path>& files) {
  std::vector<FortranUnits> units;
  std::map<std::string, std::size_t> provider;
  for (std::size_t i = 0; i < files.size(); ++i) {
    units.push_back(scan_fortran(files[i]));
    for (const std::string& m : units.back().provides) provider.emplace(m, i);
  }
  std::vector<fs::path> order;
  std::vector<bool> done(files.size(), false);
  for (bool progress = true; progress && order.size() < files.size();) {
    progress = false;
    for (std::size_t i = 0; i < files.size(); ++i) {
      if (done[i]) continue;
      const bool ready = std::all_of(units[i].uses.begin(), units[i].uses.end(), [&](const auto& u) {
        const auto it = provider.find(u);
        return it == provider.end() || it->second == i || done[it->second];
      });
      if (ready) {
        done[i] = true;
        order.push_back(files[i]);
        progress = true;
        break;  // restart from the first name: keeps the order stable
      }
    }
  }
  for (std::size_t i = 0; i < files.size(); ++i) {
    if (!done[i]) order.push_back(files[i]);
  }
  return order;
}

// ---- what the library depends on ----

// libtribofix.so, found from an object inside it: a rebuilt solver rebuilds the plugins.
fs::path core_library_path() {
  static const int anchor = 0;
  Dl_info info{};
  if (::dladdr(&anchor, &info) != 0 && info.dli_fname != nullptr && info.dli_fname[0] != '\0') {
    std::error_code ec;
    fs::path p = fs::canonical(info.dli_fname, ec);
    if (!ec) return p;
  }
  return {};
}

std::vector<std::string> split_flags(const std::string& flags) {
  std::vector<std::string> out;
  std::istringstream in(flags);
  for (std::string f; in >> f;) out.push_back(f);
  return out;
}

std::string read_file(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void write_file_atomically(const fs::path& file, const std::string& text) {
  const fs::path tmp = file.string() + "." + std::to_string(::getpid()) + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << text;
    if (!out) return;  // the manifest only saves work; without it the next run rebuilds
  }
  std::error_code ec;
  fs::rename(tmp, file, ec);
  if (ec) fs::remove(tmp, ec);
}

bool is_up_to_date(const fs::path& library, const std::vector<fs::path>& dependencies,
                   const fs::path& manifest_file, const std::string& manifest) {
  std::error_code ec;
  const auto built = fs::last_write_time(library, ec);
  if (ec) return false;
  for (const fs::path& dep : dependencies) {
    const auto t = fs::last_write_time(dep, ec);
    if (!ec && t > built) return false;
  }
  return read_file(manifest_file) == manifest;
}

std::string timestamp() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  localtime_r(&now, &tm);
  char buf[64];
  std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M:%S", &tm);
  return buf;
}

// Absolute, normalised, without a trailing separator ("." -> "/abs/case", not "/abs/case/"):
// the paths appear in messages and the manifest.
fs::path normalized_dir(const fs::path& dir) {
  std::error_code ec;
  fs::path p = fs::absolute(dir, ec).lexically_normal();
  if (ec) p = dir.lexically_normal();
  if (!p.has_filename() && p.has_relative_path()) p = p.parent_path();
  return p;
}

}  // namespace

std::vector<fs::path> find_usr_sources(const fs::path& case_dir) {
  std::vector<fs::path> sources;
  std::error_code ec;
  for (const fs::directory_entry& e : fs::directory_iterator(case_dir, ec)) {
    std::error_code fec;
    if (e.is_regular_file(fec) && language_of(e.path())) sources.push_back(e.path());
  }
  std::sort(sources.begin(), sources.end());
  return sources;
}

PluginBuild build_case_plugin(const fs::path& case_dir_in, const fs::path& output_dir_in,
                              bool force) {
  namespace cfg = tribofix::build_config;
  std::error_code ec;
  const fs::path case_dir = normalized_dir(case_dir_in);
  const fs::path output_dir = normalized_dir(output_dir_in);
  if (!fs::is_directory(case_dir, ec)) {
    throw PluginError("case folder " + case_dir.string() + " does not exist");
  }

  PluginBuild build;
  build.library = output_dir / kPluginLibraryName;
  build.sources = find_usr_sources(case_dir);
  if (build.sources.empty()) {
    throw PluginError("CALL_USR = .T. but no usr_*.cpp, usr_*.c or usr_*.f90 in " +
                      case_dir.string());
  }

  std::vector<fs::path> cxx, c, fortran;
  for (const fs::path& s : build.sources) {
    switch (*language_of(s)) {
      case Language::kCxx: cxx.push_back(s); break;
      case Language::kC: c.push_back(s); break;
      case Language::kFortran: fortran.push_back(s); break;
    }
  }
  const fs::path fortran_lib = cfg::kFortranUsrLibrary;
  if (!fortran.empty()) {
    if (!cfg::kHaveFortran || std::string_view(cfg::kFortranCompiler).empty()) {
      throw PluginError("usr source " + fortran.front().string() +
                        " is Fortran, but this TriboFIX was built without a Fortran compiler "
                        "(TRIBOFIX_HAVE_FORTRAN is OFF): install gfortran, reconfigure and rebuild "
                        "TriboFIX, or write the hooks in C++ (usr_*.cpp)");
    }
    if (!fs::exists(fortran_lib, ec)) {
      throw PluginError("the Fortran usr module library " + fortran_lib.string() +
                        " is missing: build TriboFIX completely (target tribofix_usr_fortran)");
    }
  }
  fortran = fortran_compile_order(fortran);

  const fs::path source_root = cfg::kSourceRoot;
  const fs::path stamp_source = source_root / "usr" / "plugin_stamp.c";

  // Everything whose change must trigger a rebuild.
  std::vector<fs::path> dependencies = build.sources;
  for (const fs::directory_entry& e : fs::directory_iterator(case_dir, ec)) {
    const std::string ext = e.path().extension().string();
    if (ext == ".h" || ext == ".hpp" || ext == ".inc") dependencies.push_back(e.path());
  }
  dependencies.push_back(source_root / "usr" / "tribofix_usr.h");
  dependencies.push_back(stamp_source);
  if (const fs::path core = core_library_path(); !core.empty()) dependencies.push_back(core);
  if (!fortran.empty()) dependencies.push_back(fortran_lib);

  // The manifest catches what mtimes cannot: a source removed, another compiler, another ABI.
  std::string manifest = "abi " + std::to_string(TFX_ABI_VERSION) + "\ncxx " + cfg::kCxxCompiler +
                         "\ncc " + cfg::kCCompiler + "\nfc " + cfg::kFortranCompiler + "\nflags " + cfg::kPluginFlags + "\n";
  for (const fs::path& s : build.sources) manifest += "source " + s.string() + "\n";
  const fs::path manifest_file = output_dir / ".usr_build.manifest";

  // Fast path without the lock: the library only ever changes by an atomic rename, so what is
  // seen here is complete. It also lets a read-only folder with a current library run.
  if (!force && is_up_to_date(build.library, dependencies, manifest_file, manifest)) {
    build.rebuilt = false;
    return build;
  }

  fs::create_directories(output_dir, ec);
  if (std::error_code dir_ec; !fs::is_directory(output_dir, dir_ec)) {
    throw PluginError("cannot create the run folder " + output_dir.string() + ": " + ec.message());
  }

  const UniqueFd lock = lock_build_dir(output_dir);
  // Checked again under the lock: a concurrent run may just have built it.
  if (!force && is_up_to_date(build.library, dependencies, manifest_file, manifest)) {
    build.rebuilt = false;
    return build;
  }

  const fs::path log_path = output_dir / kPluginBuildLogName;
  // Read-write: run_logged reads each command's output back for the error message.
  const UniqueFd log(::open(log_path.c_str(), O_RDWR | O_CREAT | O_TRUNC | O_CLOEXEC, 0644));
  if (log.get() < 0) {
    throw PluginError("cannot write " + log_path.string() + ": " + errno_text(errno));
  }
  write_all(log.get(), "TriboFIX usr build, " + timestamp() + "\ncase folder: " +
                           case_dir.string() + "\noutput: " + build.library.string() + "\n\n");

  const std::string pid = std::to_string(::getpid());
  const ScratchDir scratch(output_dir / (".usr_build." + pid + ".d"));

  std::vector<std::string> objects;
  std::size_t counter = 0;
  auto compile = [&](const std::vector<std::string>& argv_head, const fs::path& source) {
    // The counter keeps usr_a.c and usr_a.cpp apart.
    const fs::path object =
        scratch.path() / (std::to_string(counter++) + "_" + source.filename().string() + ".o");
    std::vector<std::string> argv = argv_head;
    argv.insert(argv.end(), {"-c", source.string(), "-o", object.string()});
    const CommandResult r = run_logged(argv, log.get());
    if (r.exit_status != 0) {
      write_all(log.get(), "FAILED: " + source.string() + "\n");
      throw PluginError("cannot compile usr source " + source.string() + " (" + argv[0] + " " +
                        r.what + "); full output in " + log_path.string() + ":\n" +
                        first_error_lines(r.output));
    }
    objects.push_back(object.string());
  };

  // kPluginFlags: a sanitized solver (TRIBOFIX_SANITIZE) builds sanitized plugins.
  const std::vector<std::string> extra_flags = split_flags(cfg::kPluginFlags);
  std::vector<std::string> cxx_flags = {cfg::kCxxCompiler, "-std=c++20", "-O2", "-fPIC",
                                        "-I", source_root.string()};
  std::vector<std::string> c_flags = {cfg::kCCompiler, "-O2", "-fPIC", "-I", source_root.string()};
  // -J: the case's own modules go to the scratch folder (also searched by USE), never into the
  // shared module folder of the solver, which parallel builds would race on.
  std::vector<std::string> f_flags = {cfg::kFortranCompiler, "-O2", "-fPIC", "-I",
                                      cfg::kFortranModuleDir, "-J", scratch.path().string()};
  for (std::vector<std::string>* flags : {&cxx_flags, &c_flags, &f_flags})
    flags->insert(flags->end(), extra_flags.begin(), extra_flags.end());

  for (const fs::path& s : fortran) compile(f_flags, s);
  for (const fs::path& s : c) compile(c_flags, s);
  for (const fs::path& s : cxx) compile(cxx_flags, s);
  compile(c_flags, stamp_source);

  // Linked by the C++ driver (libstdc++ for C++ hooks); accessors stay undefined on purpose and
  // resolve against the solver at dlopen time.
  const fs::path tmp_library = output_dir / ("." + std::string(kPluginLibraryName) + "." + pid + ".tmp");
  std::vector<std::string> link = {cfg::kCxxCompiler, "-shared", "-fPIC", "-o", tmp_library.string()};
  link.insert(link.end(), extra_flags.begin(), extra_flags.end());
  link.insert(link.end(), objects.begin(), objects.end());
  if (!fortran.empty()) {
    link.push_back(fortran_lib.string());
    for (const std::string& f : split_flags(cfg::kFortranRuntimeLinkFlags)) link.push_back(f);
  }
  const CommandResult r = run_logged(link, log.get());
  if (r.exit_status != 0) {
    fs::remove(tmp_library, ec);
    std::string names;
    for (const fs::path& s : build.sources) names += (names.empty() ? "" : ", ") + s.filename().string();
    write_all(log.get(), "FAILED: link\n");
    throw PluginError("cannot link " + build.library.string() + " from " + names + " (" +
                      link[0] + " " + r.what + "); full output in " + log_path.string() + ":\n" +
                      first_error_lines(r.output));
  }

  // rename() is atomic: a run loading the library sees the old file or the new, never a mix.
  fs::rename(tmp_library, build.library, ec);
  if (ec) {
    const std::string why = ec.message();
    fs::remove(tmp_library, ec);
    throw PluginError("cannot move the built usr library into place at " + build.library.string() +
                      ": " + why);
  }
  write_file_atomically(manifest_file, manifest);
  write_all(log.get(), "\nbuilt " + build.library.string() + "\n");
  build.rebuilt = true;
  return build;
}

}  // namespace tribofix::run
