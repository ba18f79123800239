#include "kme/diagnostics.hpp"

#include <algorithm>
#include <limits>
#include <unordered_map>

namespace kme {

std::string Diagnostic::to_string() const {
  std::string out = file.empty() ? std::string("<input>") : file;
  if (line > 0) out += ":" + std::to_string(line);
  out += severity == Severity::error ? ": error: " : ": warning: ";
  out += message;
  return out;
}

void Diagnostics::warn(std::string file, int line, std::string message) {
  items_.push_back({Severity::warning, std::move(file), line, std::move(message), {}, {}, {}});
}

void Diagnostics::error(std::string file, int line, std::string message) {
  items_.push_back({Severity::error, std::move(file), line, std::move(message), {}, {}, {}});
}

void Diagnostics::warn(std::string file, int line, std::string message, std::string group, std::string summary) {
  add_grouped({Severity::warning, std::move(file), line, std::move(message), std::move(group), std::move(summary), {}});
}

namespace {
// findings of one kind: the same group, file and severity
std::string kind_key(const Diagnostic& d) {
  return d.group + '\n' + d.file + (d.severity == Severity::error ? "\ne" : "\nw");
}
}  // namespace

void Diagnostics::add_grouped(Diagnostic d) {
  if (d.group.empty()) {
    items_.push_back(std::move(d));
    return;
  }
  Kind& kind = kinds_[kind_key(d)];
  if (kind.kept < kept_per_group) {
    ++kind.kept;
    items_.push_back(std::move(d));
  } else {
    kind.folded_lines.push_back(d.line);
    ++folded_count_;
  }
}

namespace {
// "7-54" / "3, 5, 9-12": line numbers in ranges; beyond kShownRanges the first ones, how many more
// and the last ("2-165, 238-479, ..., 9 more, 5893-6134"), so a message stays one readable line
constexpr std::size_t kShownRanges = 8;
std::string line_ranges(const std::vector<int>& lines) {
  std::vector<std::pair<int, int>> ranges;
  for (std::size_t i = 0; i < lines.size();) {
    std::size_t j = i;
    while (j + 1 < lines.size() && lines[j + 1] == lines[j] + 1) ++j;
    ranges.emplace_back(lines[i], lines[j]);
    i = j + 1;
  }
  auto words = [](std::pair<int, int> r) {
    return std::to_string(r.first) + (r.second > r.first ? "-" + std::to_string(r.second) : "");
  };
  std::string out;
  const bool cut = ranges.size() > kShownRanges + 2;
  for (std::size_t k = 0; k < ranges.size(); ++k) {
    if (cut && k == kShownRanges) {
      out += ", ... " + std::to_string(ranges.size() - kShownRanges - 1) + " more";
      k = ranges.size() - 1;
    }
    out += (out.empty() ? "" : ", ") + words(ranges[k]);
  }
  return out;
}
}  // namespace

Diagnostics Diagnostics::grouped(std::size_t min_count) const {
  // the members of each kind in one pass (a hash map: linear in the findings)
  std::unordered_map<std::string, std::vector<std::size_t>> members_of;
  std::vector<const std::vector<std::size_t>*> kind_of(items_.size(), nullptr);
  for (std::size_t i = 0; i < items_.size(); ++i)
    if (!items_[i].group.empty()) members_of[kind_key(items_[i])].push_back(i);
  for (const auto& [key, members] : members_of)
    for (auto k : members) kind_of[k] = &members;
  Diagnostics out;
  std::vector<bool> done(items_.size(), false);
  for (std::size_t i = 0; i < items_.size(); ++i) {
    if (done[i]) continue;
    const auto& d = items_[i];
    if (!kind_of[i]) {
      out.items_.push_back(d);
      continue;
    }
    const auto& members = *kind_of[i];
    const auto folded_it = kinds_.find(kind_key(d));
    const std::vector<int>* folded = folded_it == kinds_.end() ? nullptr : &folded_it->second.folded_lines;
    const std::size_t total = members.size() + (folded ? folded->size() : 0);
    if (total < std::max<std::size_t>(min_count, 2)) {
      out.items_.push_back(d);
      continue;
    }
    Diagnostic g = d;
    std::string summary = d.summary;
    for (auto k : members) {
      done[k] = true;
      if (items_[k].line > 0) g.lines.push_back(items_[k].line);
      if (summary.empty()) summary = items_[k].summary;
    }
    if (folded)
      for (int line : *folded)
        if (line > 0) g.lines.push_back(line);
    std::sort(g.lines.begin(), g.lines.end());
    g.lines.erase(std::unique(g.lines.begin(), g.lines.end()), g.lines.end());
    g.message = std::to_string(total) + " poses" + (g.lines.empty() ? "" : " (lines " + line_ranges(g.lines) + ")") +
                ": " + (summary.empty() ? d.message : summary);
    out.items_.push_back(std::move(g));
  }
  return out;
}

void Diagnostics::append(const Diagnostics& other) {
  items_.reserve(items_.size() + other.items_.size());
  for (const auto& d : other.items_) add_grouped(d);
  for (const auto& [key, kind] : other.kinds_) {
    if (kind.folded_lines.empty()) continue;
    Kind& mine = kinds_[key];
    mine.folded_lines.insert(mine.folded_lines.end(), kind.folded_lines.begin(), kind.folded_lines.end());
    folded_count_ += kind.folded_lines.size();
  }
}

void Diagnostics::sort_by_line() {
  std::stable_sort(items_.begin(), items_.end(), [](const Diagnostic& a, const Diagnostic& b) {
    const auto key = [](int line) { return line > 0 ? line : std::numeric_limits<int>::max(); };
    return key(a.line) < key(b.line);
  });
}

bool Diagnostics::has_errors() const { return error_count() > 0; }

std::size_t Diagnostics::error_count() const {
  std::size_t n = 0;
  for (const auto& d : items_) n += d.severity == Severity::error;
  return n;
}

std::size_t Diagnostics::warning_count() const { return items_.size() - error_count() + folded_count_; }

std::size_t Diagnostics::count() const { return items_.size() + folded_count_; }

std::string Diagnostics::first_error() const {
  for (const auto& d : items_)
    if (d.severity == Severity::error) return d.to_string();
  return {};
}

std::string Diagnostics::to_string() const {
  std::string out;
  for (const auto& d : items_) out += d.to_string() + "\n";
  if (folded_count_ > 0)
    out += std::to_string(folded_count_) + " more findings of kinds already shown (only their lines are kept)\n";
  return out;
}

}  // namespace kme
