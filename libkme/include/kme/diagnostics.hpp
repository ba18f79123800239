// Diagnostics: what went wrong or looks odd in an input, and where.
#pragma once

#include <cstddef>
#include <string>
#include <unordered_map>
#include <vector>

namespace kme {

enum class Severity { warning, error };

// one finding in a file or message; line 0 means "the whole input"
struct Diagnostic {
  Severity severity = Severity::error;
  std::string file;
  int line = 0;
  std::string message;
  // findings of one kind in many places (the same joint off its limit in 48 poses) share a group
  // key and say what they have in common in `summary`; "" = a finding of its own
  std::string group, summary;
  // set by Diagnostics::grouped(): the lines of every finding a grouped one stands for
  std::vector<int> lines;

  // "file:line: error: message"
  std::string to_string() const;
};

class Diagnostics {
 public:
  void warn(std::string file, int line, std::string message);
  void error(std::string file, int line, std::string message);
  // a warning of a kind that may repeat: `group` identifies the kind, `summary` says it for all.
  // The first kept_per_group of a kind (per file) are kept whole; beyond them only the line is
  // kept, so a file with a million findings of one kind costs 4 bytes for each, not a message
  // (grouped() and the counts include them; all() holds the kept ones)
  void warn(std::string file, int line, std::string message, std::string group, std::string summary);
  static constexpr std::size_t kept_per_group = 100;
  void append(const Diagnostics& other);
  // findings in the order of their lines (stable; whole-input findings, line 0, last)
  void sort_by_line();

  bool has_errors() const;
  std::size_t error_count() const;
  std::size_t warning_count() const;  // kept and folded
  std::size_t count() const;          // every finding: kept (all()) and folded
  const std::vector<Diagnostic>& all() const& { return items_; }
  // of a temporary (`for (auto& d : check_motion(...).all())`): the findings themselves, never a
  // reference into a dead object
  std::vector<Diagnostic> all() && { return std::move(items_); }
  bool empty() const { return items_.empty(); }
  std::size_t folded() const { return folded_count_; }  // findings of which only the line is kept

  // the same findings, each group of at least `min_count` findings told once at its first place:
  // "file:7: warning: 48 poses (lines 7-54): RHipYawPitch ..."; the others as they are. Beyond 10
  // ranges of lines the message names the first 8, how many more and the last (`lines` has all)
  Diagnostics grouped(std::size_t min_count = 3) const;

  // first error as one line, or "" when there is none
  std::string first_error() const;
  // all findings, one per line
  std::string to_string() const;

 private:
  std::vector<Diagnostic> items_;
  // per kind (file + group): how many are kept whole, and the lines of those folded beyond them
  struct Kind {
    std::size_t kept = 0;
    std::vector<int> folded_lines;
  };
  std::unordered_map<std::string, Kind> kinds_;
  std::size_t folded_count_ = 0;
  void add_grouped(Diagnostic d);
};

}  // namespace kme
