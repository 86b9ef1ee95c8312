// Atomic file writes (write to a temporary, then rename) and base64 for VTK binary arrays.
#pragma once
#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

namespace materia::io {

/// Write `content` to `path` atomically: a reader sees the old file or the whole new one.
void write_atomically(const std::string& path, const std::string& content);

/// Base64 encoding of a byte buffer (RFC 4648).
std::string base64(const std::uint8_t* data, std::size_t size);

/// A VTK XML "binary" inline array: base64 of a UInt64 byte count followed by the raw data.
template <class T>
std::string vtk_binary(const std::vector<T>& values) {
  const std::uint64_t bytes = values.size() * sizeof(T);
  std::vector<std::uint8_t> buf(sizeof(bytes) + bytes);
  std::copy_n(reinterpret_cast<const std::uint8_t*>(&bytes), sizeof(bytes), buf.data());
  if (bytes) std::copy_n(reinterpret_cast<const std::uint8_t*>(values.data()), bytes, buf.data() + sizeof(bytes));
  return base64(buf.data(), buf.size());
}

}  // namespace materia::io
