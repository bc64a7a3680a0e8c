#pragma once
// Internal: the CSV writers' one quoting rule for free text (RFC 4180).
#include <string>

namespace morphfq::detail {

/// A text cell as written: double-quoted, inner quotes doubled, when it holds a comma, a quote
/// or a line break; as is otherwise.
inline std::string csv_text(const std::string& text) {
  if (text.find_first_of(",\"\n\r") == std::string::npos) return text;
  std::string quoted = "\"";
  for (const char ch : text) {
    if (ch == '"') quoted += '"';
    quoted += ch;
  }
  return quoted + "\"";
}

}  // namespace morphfq::detail
