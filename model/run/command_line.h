// The tribofix command line (MFIX's, plus TriboFIX's tools):
//   tribofix [-f FILE] [KEY=VALUE ...] [--check] [-l LEVEL] [-h] [-v] [-p]
//   tribofix --keywords [--format text|markdown] [--output FILE]
//   tribofix build-usr [DIR]
#pragma once

namespace tribofix::run {

// Exit codes: 0 success, 1 bad input or failed run, 2 bad command line.
int tribofix_main(int argc, char** argv);

}  // namespace tribofix::run
