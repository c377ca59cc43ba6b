// Compiling a case's usr_* sources into a plugin the solver loads (model/run/plugin_loader.h).
//
// MFIX users rebuild the solver for their case (build_mfixsolver); TriboFIX instead compiles
// only the case's hooks, with the toolchain the solver was built with (tribofix/build_config.h),
// into <output_dir>/libtribofix_usr.so, and does so only when something changed.
#pragma once

#include <filesystem>
#include <vector>

namespace tribofix::run {

inline constexpr const char* kPluginLibraryName = "libtribofix_usr.so";
inline constexpr const char* kPluginBuildLogName = "usr_build.log";

struct PluginBuild {
  std::filesystem::path library;                // <output_dir>/libtribofix_usr.so (absolute)
  bool rebuilt = false;                         // false: the existing library was up to date
  std::vector<std::filesystem::path> sources;   // the usr sources compiled in, by name (absolute)
};

// The case's hook sources: usr_*.cpp, usr_*.c, usr_*.f90, usr_*.F90 directly in case_dir (not
// in subfolders), sorted by name. Empty when there are none.
std::vector<std::filesystem::path> find_usr_sources(const std::filesystem::path& case_dir);

// Builds <output_dir>/libtribofix_usr.so from find_usr_sources(case_dir) plus the ABI stamp
// usr/plugin_stamp.c; C++ as -std=c++20, Fortran against the tribofix_usr module.
//
// Up to date (nothing is run) when the library exists, is not older than any source, any header
// (*.h, *.hpp, *.inc) of case_dir, the usr ABI header, libtribofix.so and, for Fortran, the
// Fortran module library, and was built from the same source list and compilers; force = true
// rebuilds anyway (`tribofix build-usr`).
//
// Safe for simultaneous runs sharing output_dir (MPI ranks, batch jobs): builders take an flock
// on <output_dir>/.usr_build.lock, and the library is linked under a temporary name and renamed
// into place, so a loader never sees a half-written file. Compiler output goes to
// <output_dir>/usr_build.log.
//
// Throws PluginError (plugin_loader.h) when there are no sources, a Fortran source meets a
// solver built without Fortran, or a compiler fails (the message names the file and quotes the
// compiler's first error lines).
PluginBuild build_case_plugin(const std::filesystem::path& case_dir,
                              const std::filesystem::path& output_dir, bool force = false);

}  // namespace tribofix::run
