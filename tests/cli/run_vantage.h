#pragma once
// Runs the vantage binary (or another program of the build) as an operator would, for the tests
// of tests/cli/ and tests/examples/.

#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

struct Outcome {
  int code;         // exit code (-1 when killed by a signal)
  std::string out;  // standard output, plus standard error when asked
};

// Runs `binary args` (any program of the build), its standard input the given text.
inline Outcome runProgram(const std::string& binary, const std::string& args,
                          const std::string& stdin_text, bool with_stderr = true) {
  std::string cmd = binary + " " + args + (with_stderr ? " 2>&1" : " 2>/dev/null");
  // The input file is this process's own (ctest runs test programs side by side), removed after.
  const std::string input =
      testing::TempDir() + "/vantage_stdin_" + std::to_string(::getpid()) + ".txt";
  if (!stdin_text.empty()) {
    std::ofstream(input) << stdin_text;
    cmd += " < " + input;
  } else {
    cmd += " < /dev/null";
  }
  FILE* pipe = popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf{};
  while (std::size_t n = std::fread(buf.data(), 1, buf.size(), pipe)) out.append(buf.data(), n);
  const int status = pclose(pipe);
  if (!stdin_text.empty()) std::remove(input.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

inline Outcome runVantage(const std::string& args, const std::string& stdin_text,
                          bool with_stderr = true) {
  return runProgram(VANTAGE_BINARY, args, stdin_text, with_stderr);
}

inline Outcome runVantage(const std::string& args, bool with_stderr = true) {
  return runVantage(args, std::string(), with_stderr);
}
