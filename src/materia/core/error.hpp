// The two kinds of failure a user sees: bad input (exit code 2) and a failure during a run (exit 1).
#pragma once
#include <cstddef>
#include <stdexcept>
#include <string>

namespace materia {

/// Bad input: a malformed scene, an unknown key, a bad command line. Exit code 2, no output.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A failure during a run (NaN, particle leaving the grid, J <= 0, time step below its floor).
/// Exit code 1; the output written so far stays valid.
class RunError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// `text` as a message may quote it: control characters and bytes outside printable ASCII as '?',
/// and at most `max` characters, with the length of what was left out.
inline std::string excerpt(const std::string& text, std::size_t max = 80) {
  std::string out;
  for (std::size_t i = 0; i < text.size() && i < max; ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    out += c >= 0x20 && c < 0x7f ? static_cast<char>(c) : '?';
  }
  if (text.size() > max) out += "... (" + std::to_string(text.size()) + " characters)";
  return out;
}

/// A message as it may reach the terminal: control characters (but the newline) as '?', and at
/// most `max` characters. The backstop of every "error:" line: a value quoted raw from a scene
/// cannot move the cursor, recolour the terminal or fill it.
inline std::string printable(const std::string& message, std::size_t max = 2000) {
  std::string out;
  for (std::size_t i = 0; i < message.size() && i < max; ++i) {
    const auto c = static_cast<unsigned char>(message[i]);
    out += (c < 0x20 && c != '\n') || c == 0x7f ? '?' : static_cast<char>(c);
  }
  if (message.size() > max) out += "... (" + std::to_string(message.size()) + " characters)";
  return out;
}

}  // namespace materia
