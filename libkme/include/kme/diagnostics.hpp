// Diagnostics: what went wrong or looks odd in an input, and where.
#pragma once

#include <string>
#include <vector>

namespace kme {

enum class Severity { warning, error };

// one finding in a file or message; line 0 means "the whole input"
struct Diagnostic {
  Severity severity = Severity::error;
  std::string file;
  int line = 0;
  std::string message;

  // "file:line: error: message"
  std::string to_string() const;
};

class Diagnostics {
 public:
  void warn(std::string file, int line, std::string message);
  void error(std::string file, int line, std::string message);
  void append(const Diagnostics& other);

  bool has_errors() const;
  std::size_t error_count() const;
  std::size_t warning_count() const;
  const std::vector<Diagnostic>& all() const { return items_; }
  bool empty() const { return items_.empty(); }

  // first error as one line, or "" when there is none
  std::string first_error() const;
  // all findings, one per line
  std::string to_string() const;

 private:
  std::vector<Diagnostic> items_;
};

}  // namespace kme
