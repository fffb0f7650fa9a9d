// Shared by the libFuzzer targets of test/fuzz (make fuzz, docs/hardening.md). The oracle of a
// loader: it returns a value or throws a std::exception whose message starts with the name of
// the file it was given (every refusal names its source, issue 13); a crash, a sanitizer report,
// another exception or a message without the file name is a finding (abort).
#pragma once

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <string>

namespace edgeloc_fuzz {

inline std::string text(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

/// The input written to a per-process file (for the loaders that take a path).
inline const std::string& writeInput(const std::uint8_t* data, std::size_t size) {
  static const std::string path = "/tmp/edgeloc_fuzz_" + std::to_string(::getpid()) + ".yaml";
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return path;
}

[[noreturn]] inline void finding(const std::string& what) {
  std::fprintf(stderr, "edgeloc fuzz finding: %s\n", what.c_str());
  std::abort();
}

/// Runs f; a std::exception must name `source` at the start of its message.
template <class F>
void expectNamedRefusal(const std::string& source, F&& f) {
  try {
    f();
  } catch (const std::exception& e) {
    const std::string w = e.what();
    if (w.compare(0, source.size(), source) != 0)
      finding("refusal without the file name '" + source + "': " + w);
  } catch (...) {
    finding("a non-std exception escaped the loader of " + source);
  }
}

}  // namespace edgeloc_fuzz
