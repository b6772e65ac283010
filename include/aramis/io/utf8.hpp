#pragma once
// UTF-8 validation of names that reach a store or a JSON document (both hold UTF-8 text only).
#include <cstddef>
#include <string>

namespace aramis::io {

// The offset of the first byte that is not part of a well-formed, non-NUL UTF-8 sequence (no overlong
// forms, no surrogates, nothing above U+10FFFF), or s.size() when there is none.
std::size_t firstInvalidUtf8(const std::string& s);
bool validUtf8(const std::string& s);

}  // namespace aramis::io
