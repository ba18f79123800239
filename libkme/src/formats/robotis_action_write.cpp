// ROBOTIS action files, writing: a motion as page 1 of a fresh file (and the pages after it,
// chained by next), or one motion into an existing file, every other page kept byte for byte
// (robotis_action.cpp describes the format).
#include <set>

#include "kme/numbers.hpp"
#include "robotis_action.hpp"

namespace kme::detail::robotis {

namespace {

constexpr unsigned kWriteSpeed = 32;      // ROBOTIS's default: a time byte is a cycle
constexpr long long kShortest = 4;        // cycles: time 1, and the player's 3
constexpr long long kLongest = 255 + 3;   // cycles: time 255 (2.064 s)
constexpr double kResamplePeriod = 0.04;  // s: other kinds become linear steps this long (25 Hz)

struct Step { std::array<unsigned, kIds> position{}; unsigned time = 1, pause = 0; };
// what the writer rounded, clamped or split, for the loss report
struct WriteCounts { int values_rounded = 0, clamped = 0, times_rounded = 0, lengthened = 0, split = 0; };

// a blank page as ROBOTIS's editor resets one: time base, repeat 1, speed 32, accel 32, gains 0x55,
// every position INVALID, no steps
void blank_page(std::string& bytes, std::size_t page) {
  char* p = bytes.data() + page * kPageBytes;
  std::fill(p, p + kPageBytes, '\0');
  p[kRepeat] = 1;
  p[kSchedule] = static_cast<char>(kTimeBase);
  p[kSpeed] = static_cast<char>(kWriteSpeed);
  p[kAccel] = 32;
  std::fill(p + kGains, p + kGains + kGainCount, static_cast<char>(0x55));
  for (std::size_t s = 0; s < kMaxSteps; ++s)
    for (std::size_t id = 0; id < kIds; ++id) p[kHeaderBytes + s * kStepBytes + 2 * id + 1] = 0x40;  // INVALID
}

void seal_page(std::string& bytes, int page) {
  bytes[static_cast<std::size_t>(page) * kPageBytes + kChecksum] = 0;
  bytes[static_cast<std::size_t>(page) * kPageBytes + kChecksum] = static_cast<char>(0xff - Page(bytes, page).sum());
}

// the steps into these pages in turn (blank ones), chained by next: accel 0, so that each step
// moves at constant speed (the player's middle section alone), which is KME's linear transition;
// each page sealed with its checksum
void write_steps(std::string& bytes, const std::vector<Step>& steps, const std::vector<int>& pages) {
  for (std::size_t i = 0; i < pages.size(); ++i) {
    char* page = bytes.data() + static_cast<std::size_t>(pages[i]) * kPageBytes;
    const std::size_t first = i * kMaxSteps, count = std::min<std::size_t>(kMaxSteps, steps.size() - first);
    page[kStepnum] = static_cast<char>(count);
    page[kAccel] = 0;
    page[kNext] = static_cast<char>(i + 1 < pages.size() ? pages[i + 1] : 0);
    for (std::size_t s = 0; s < count; ++s) {
      char* out = page + kHeaderBytes + s * kStepBytes;
      const Step& step = steps[first + s];
      for (std::size_t id = 0; id < kIds; ++id) {
        out[2 * id] = static_cast<char>(step.position[id] & 0xff);
        out[2 * id + 1] = static_cast<char>(step.position[id] >> 8);
      }
      out[62] = static_cast<char>(step.pause);
      out[63] = static_cast<char>(step.time);
    }
  }
  for (int p : pages) seal_page(bytes, p);
}

// a pose's ticks per id (unset: none), rounded and clamped to the servo's range
Ticks pose_ticks(const Pose& pose, const std::array<int, kIds>& column, WriteCounts& n) {
  Ticks ticks{};
  for (std::size_t id = 0; id < ticks.size(); ++id) {
    const int c = column[id];
    if (c < 0 || static_cast<std::size_t>(c) >= pose.values.size() || !pose.values[static_cast<std::size_t>(c)]) continue;
    const double v = *pose.values[static_cast<std::size_t>(c)];
    const double exact = kCentre + v * kCentre / std::numbers::pi;
    if (exact < -0.5 || exact > kMaxTick + 0.5) ++n.clamped;
    ticks[id] = tick_of(v);
    if (std::abs(radians_of(*ticks[id]) - v) > 1e-9) ++n.values_rounded;
  }
  return ticks;
}

// a pose as steps: a hold after a step becomes its pause; a transition longer than a step
// takes is split into equal linear steps (a joint's first value, whose start is where the robot
// is, is in each of them: it gets there in the first)
void add_steps(std::vector<Step>& steps, Ticks& held, const Ticks& ticks, double seconds, WriteCounts& n) {
  long long cycles = std::llround(seconds / kCycle);
  if (std::abs(static_cast<double>(cycles) * kCycle - seconds) > 1e-9) ++n.times_rounded;
  bool moves = false;
  for (std::size_t id = 0; id < ticks.size(); ++id) moves = moves || (ticks[id] && ticks[id] != held[id]);
  if (!moves && !steps.empty() && steps.back().pause == 0 && cycles >= 2 && cycles <= 256) {
    steps.back().pause = static_cast<unsigned>(cycles - 1);  // pause p: p cycles and the one leaving it
    return;
  }
  if (cycles < kShortest) {
    ++n.lengthened;
    cycles = kShortest;
  }
  const long long pieces = (cycles + kLongest - 1) / kLongest;
  if (pieces > 1) ++n.split;
  for (long long i = 0; i < pieces; ++i) {
    Step step;
    step.time = static_cast<unsigned>(cycles * (i + 1) / pieces - cycles * i / pieces - 3);
    for (std::size_t id = 0; id < ticks.size(); ++id) {
      step.position[id] = kInvalid;
      if (!ticks[id]) continue;
      const double from = held[id] ? *held[id] : *ticks[id];
      const double at = from + (*ticks[id] - from) * static_cast<double>(i + 1) / static_cast<double>(pieces);
      step.position[id] = static_cast<unsigned>(std::lround(at));
    }
    steps.push_back(step);
  }
  for (std::size_t id = 0; id < ticks.size(); ++id)
    if (ticks[id]) held[id] = ticks[id];
}

std::vector<std::string> losses_of_writing(const WriteCounts& n, const std::string& dropped) {
  std::vector<std::string> out;
  const auto count = [](int k, const char* what) { return std::to_string(k) + " " + what + (k == 1 ? "" : "s"); };
  if (!dropped.empty()) out.push_back("the joints no servo id of the file drives (" + dropped + ")");
  if (n.clamped > 0) out.push_back(count(n.clamped, "value") + " outside the servo's 0..4095 ticks (clamped)");
  if (n.values_rounded > 0)
    out.push_back("exact values (" + count(n.values_rounded, "value") + " rounded to the servo's ticks of 0.088 degrees)");
  if (n.times_rounded > 0)
    out.push_back("exact times (" + count(n.times_rounded, "time") + " rounded to 8 ms control cycles)");
  if (n.lengthened > 0)
    out.push_back(count(n.lengthened, "transition") +
                  " shorter than 32 ms (written 32 ms long: a step takes at least 4 control cycles)");
  if (n.split > 0)
    out.push_back(count(n.split, "transition") +
                  " longer than 2.064 s (split into linear steps; the player holds a control cycle between steps)");
  return out;
}

// the motion as the player's steps (linear: other kinds resampled), and what was lost; nullopt
// with the error in `out` when it cannot be written
std::optional<std::vector<Step>> steps_of(const Motion& given, const RobotDescription* robot, WriteResult& out) {
  Motion motion = given;
  // the player's steps are linear here: other kinds become linear steps
  if (!make_linear_for_writing(motion, robot, kResamplePeriod, "a ROBOTIS action file", out)) return std::nullopt;
  std::array<int, kIds> column{};
  column.fill(-1);
  int found = 0;
  for (std::size_t id = 1; id < kJointOfId.size(); ++id) {
    const auto it = std::find(motion.joints.begin(), motion.joints.end(), kJointOfId[id]);
    if (it != motion.joints.end()) column[id] = static_cast<int>(it - motion.joints.begin()), ++found;
  }
  std::string dropped;
  for (const auto& j : motion.joints)
    if (std::find(kJointOfId.begin(), kJointOfId.end(), j) == kJointOfId.end()) dropped += (dropped.empty() ? "" : ", ") + j;
  if (found == 0) {
    out.diagnostics.error("", 0, "the motion has none of the OP3's joints (r_sho_pitch .. head_tilt) that a ROBOTIS action "
                                 "file's servo ids 1..20 drive; nothing written");
    return std::nullopt;
  }
  std::vector<Step> steps;
  Ticks held{};
  WriteCounts n;
  for (std::size_t p = 0; p < motion.poses.size(); ++p) {
    const Pose& pose = motion.poses[p];
    const bool numbers = std::all_of(pose.values.begin(), pose.values.end(), [](auto v) { return !v || std::isfinite(*v); });
    if (!numbers || !(pose.time >= 0 && pose.time <= max_transition_time)) {
      out.diagnostics.error("", 0, "pose " + std::to_string(p + 1) + ": a value or the time is not a number or out of "
                                   "range; nothing written");
      return std::nullopt;
    }
    add_steps(steps, held, pose_ticks(pose, column, n), pose.time, n);
    if (steps.size() > kLastPage * kMaxSteps) {
      out.diagnostics.error("", 0, "pose " + std::to_string(p + 1) + ": the motion needs more than the 1,785 steps "
                                   "a ROBOTIS action file holds (255 pages of 7); nothing written (split the motion)");
      return std::nullopt;
    }
  }
  out.losses = losses_of_writing(n, dropped);
  return steps;
}

}  // namespace

WriteResult write_robotis(const Motion& given, const RobotDescription* robot) {
  WriteResult out;
  const auto steps = steps_of(given, robot, out);
  if (!steps) return out;
  std::vector<int> pages;
  for (std::size_t p = 1; p <= (steps->size() + kMaxSteps - 1) / kMaxSteps; ++p) pages.push_back(static_cast<int>(p));
  out.text = std::string(kFileBytes, '\0');
  for (std::size_t p = 0; p < kPages; ++p) blank_page(out.text, p);
  write_steps(out.text, *steps, pages);
  out.diagnostics.warn("", 0, "a fresh action file: the motion is page 1 (and the pages after it, chained by next), "
                              "every other page blank (kme convert --into NAME writes into an existing one)");
  return out;
}

namespace {

// the pages no motion uses: not played (no steps, or repeat 0) with a good checksum, and no
// page's next or exit leads to them; page 0 is never one
std::vector<int> free_pages(std::string_view bytes) {
  std::set<int> led_to;
  for (int p = 0; p <= kLastPage; ++p) {
    const Page page(bytes, p);
    led_to.insert(page.next());
    led_to.insert(static_cast<int>(page.byte(kExit)));
  }
  std::vector<int> out;
  for (int p = 1; p <= kLastPage; ++p) {
    const Page page(bytes, p);
    if (page.checksum_ok() && !page.playable() && !led_to.count(p)) out.push_back(p);
  }
  return out;
}

}  // namespace

// the motion `name` of an existing action file replaced: written into its page (the steps beyond
// that page's 7 into free pages, chained by next), the page's name, exit and gains kept; a name
// the file does not hold goes into a free page of that name. Every other page is kept byte for byte
WriteResult write_robotis_into(std::string_view existing, const std::string& file, const std::string& name,
                               const Motion& given, const RobotDescription* robot) {
  WriteResult out;
  auto& diags = out.diagnostics;
  if (existing.size() != kFileBytes) {
    diags.error(file, 0, "not a ROBOTIS action file KME can write into (" + with_commas(existing.size()) +
                             " bytes, not 131,072); write to a new file");
    return out;
  }
  const auto steps = steps_of(given, robot, out);
  if (!steps) return out;
  if (steps->empty()) {
    diags.error(file, 0, "the motion has no poses; nothing written");
    return out;
  }
  const auto listed = motions_of(existing);
  int page = 0;
  for (const auto& l : listed)
    if (l.label == name) page = l.page;
  if (page == 0 && (is_number(name) || looks_like_page(name))) {
    Diagnostics ignored;
    page = chosen_page(existing, listed, name, file, ignored);  // a page by its number, if it plays
  }
  std::vector<int> spare = free_pages(existing);
  const bool adding = page == 0;
  if (adding) {
    if (name.empty() || name.size() > kNameBytes - 1 || looks_like_page(name) ||
        !std::all_of(name.begin(), name.end(), [](char c) { return c >= 0x20 && c <= 0x7e; })) {
      diags.error(file, 0, "no motion '" + excerpt(name) + "' in this file (it holds " + list_of(listed) + "), and '" +
                               excerpt(name) + "' cannot name a new page (1 to 13 printable characters, not a number)");
      return out;
    }
    if (spare.empty()) {
      diags.error(file, 0, "no motion '" + excerpt(name) + "' in this file, and no free page to add it to");
      return out;
    }
    page = spare.front();
    spare.erase(spare.begin());
  }
  const std::size_t needed = (steps->size() + kMaxSteps - 1) / kMaxSteps;
  if (needed - 1 > spare.size()) {
    diags.error(file, 0, "the motion needs " + std::to_string(needed) + " pages of 7 steps; the file has " +
                             std::to_string(spare.size() + 1) + " for it (its page and the free ones); nothing written");
    return out;
  }
  std::vector<int> pages{page};
  pages.insert(pages.end(), spare.begin(), spare.begin() + static_cast<std::ptrdiff_t>(needed - 1));
  out.text = std::string(existing);
  // the page keeps its name, exit and gains; the overflow pages are fresh
  const Page old(existing, page);
  const std::string old_name = adding ? name : std::string(existing.substr(static_cast<std::size_t>(page) * kPageBytes, kNameBytes));
  const unsigned old_exit = adding ? 0 : old.byte(kExit);
  std::string gains(existing.substr(static_cast<std::size_t>(page) * kPageBytes + kGains, kGainCount));
  for (int p : pages) blank_page(out.text, static_cast<std::size_t>(p));
  char* head = out.text.data() + static_cast<std::size_t>(page) * kPageBytes;
  std::copy(old_name.begin(), old_name.end(), head);
  head[kExit] = static_cast<char>(old_exit);
  if (!adding) std::copy(gains.begin(), gains.end(), head + kGains);
  write_steps(out.text, *steps, pages);
  std::string where = "page " + std::to_string(page);
  for (std::size_t i = 1; i < pages.size(); ++i) where += (i == 1 ? " (then " : ", ") + std::to_string(pages[i]);
  if (pages.size() > 1) where += ", free pages chained by next)";
  const int others = static_cast<int>(listed.size()) - (adding ? 0 : 1);
  diags.warn(file, 0, "motion '" + name + "' " + (adding ? "added as " : "written into ") + where + "; the file's other " +
                          std::to_string(others) + " motions and every other page are kept as they were" +
                          (!adding && old.next() != 0 ? "; the pages its next chain played before (from page " +
                                                            std::to_string(old.next()) + ") are kept, no longer played after it"
                                                      : ""));
  return out;
}

}  // namespace kme::detail::robotis
