#pragma once
// Shared by the libFuzzer targets (docs/testing.md "Fuzzing"): the readers that take a file get the input through
// a private file in /dev/shm (or TMPDIR), rewritten for every input.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>

namespace aramis::fuzz {

inline const std::filesystem::path& inputFile(const char* ext) {
  static const std::filesystem::path file = [ext] {
    const std::filesystem::path dir = std::filesystem::exists("/dev/shm") ? std::filesystem::path("/dev/shm")
                                                                          : std::filesystem::temp_directory_path();
    return dir / ("aramis_fuzz_" + std::to_string(::getpid()) + ext);
  }();
  return file;
}

inline const std::filesystem::path& writeInput(const std::uint8_t* data, std::size_t size, const char* ext) {
  const std::filesystem::path& f = inputFile(ext);
  std::FILE* out = std::fopen(f.c_str(), "wb");
  if (out) {
    if (size) std::fwrite(data, 1, size, out);
    std::fclose(out);
  }
  return f;
}

inline std::string text(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);  // NOLINT: bytes as characters
}

}  // namespace aramis::fuzz
