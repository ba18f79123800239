// ROBOTIS OP3 / Darwin-OP action files (motion_4095.bin, motion_4096.bin): read, and a motion
// written as page 1 of a fresh file. What ROBOTIS's action module takes (docs/formats.md "ROBOTIS"):
//  - exactly 256 pages of 512 bytes; a page is a 64-byte header (name[14], repeat 15, schedule 16,
//    stepnum 20, speed 22, accel 24, next 25, exit 26, checksum 31, pgain/slope 32..62) and 7
//    steps of 64 bytes (uint16 LE position[31] indexed by servo id, pause 62, time 63); the
//    page's 512 bytes sum to 0xFF. Page 0 is never played (a next of 0 ends a motion);
//  - position: servo ticks 0..4095, 2048 = 0 rad, pi/2048 rad a tick; 0x4000 (INVALID) = the
//    joint is not in this step (it holds its target), 0x2000 = captured with the torque off;
//  - a step moves for (time * speed) >> 5 control cycles of 8 ms (time base) or as long as its
//    largest move takes at that speed (speed base), then pauses (pause << 5) / speed cycles; the
//    player spends one more cycle starting the step and one between each of its sections, and
//    one leaving a pause; a page plays `repeat` times, then its `next` page.
// A motion of the file is a page with its next chain, as the player plays it (`exit`, played
// only when stopped, is not part of it); steps are numbered 0..6, as ROBOTIS's editors show them
// (STP0..STP6). Each step is a linear KME pose: the player's profile (an `accel`-cycle ramp, a
// constant-speed middle, a ramp out that is skipped where a joint keeps its direction into the
// next step) is none of KME's kinds; linear keeps where each step arrives and when, which is what
// the file says. A pause is a hold pose. A chosen page failing its checksum is an error (the
// player's loader resets such a page to empty and will not play it) and is read as it is; a
// chained one ends the motion, as in the player.
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <numeric>
#include <set>
#include <utility>

#include "formats_internal.hpp"
#include "kme/numbers.hpp"

namespace kme::detail {

namespace {

constexpr std::size_t kPageBytes = 512, kPages = 256, kFileBytes = kPageBytes * kPages;
constexpr std::size_t kHeaderBytes = 64, kStepBytes = 64, kNameBytes = 14;
constexpr std::size_t kMaxSteps = 7, kIds = 31;
constexpr int kLastPage = 255;
constexpr unsigned kInvalid = 0x4000, kTorqueOff = 0x2000, kMaxTick = 4095, kCentre = 2048;
constexpr unsigned kSpeedBase = 0x00, kTimeBase = 0x0a;
constexpr double kCycle = 0.008;  // s: the action module's control cycle (OP3.robot, Darwin TIME_UNIT)
// header byte offsets
constexpr std::size_t kRepeat = 15, kSchedule = 16, kStepnum = 20, kSpeed = 22, kAccel = 24, kNext = 25, kExit = 26,
                      kChecksum = 31, kGains = 32, kGainCount = 31;

// The joint each servo id drives (op3_manager/config/OP3.robot; the Darwin-OP numbers its
// servos the same way). Checked against data/robots/op3.robot.xml: its <hardware> block gives
// these ids to these names, its joints are in id order, and every joint has sign +1 and offset 0
// on an XM430 (4096 ticks a turn, centre 2048), so (tick - 2048) * pi / 2048 is both ROBOTIS's
// convertw4095ToRad and KME's own angle for op3.
constexpr std::array<std::string_view, 21> kJointOfId = {
    "",           "r_sho_pitch", "l_sho_pitch", "r_sho_roll",  "l_sho_roll",  "r_el",        "l_el",
    "r_hip_yaw",  "l_hip_yaw",   "r_hip_roll",  "l_hip_roll",  "r_hip_pitch", "l_hip_pitch", "r_knee",
    "l_knee",     "r_ank_pitch", "l_ank_pitch", "r_ank_roll",  "l_ank_roll",  "head_pan",    "head_tilt"};

double radians_of(unsigned tick) { return (static_cast<double>(tick) - kCentre) * std::numbers::pi / kCentre; }
unsigned tick_of(double radians) {
  const double tick = std::clamp(kCentre + radians * kCentre / std::numbers::pi, 0.0, static_cast<double>(kMaxTick));
  return static_cast<unsigned>(std::lround(tick));
}

// "r_el (id 5)", "id 23"
std::string id_text(int id) {
  const std::string n = "id " + std::to_string(id);
  if (id <= 0 || id >= static_cast<int>(kJointOfId.size())) return n;
  return std::string(kJointOfId[static_cast<std::size_t>(id)]) + " (" + n + ")";
}

// true the first time (a finding said once per file)
bool once(bool& said) { return !std::exchange(said, true); }

// "131,072"
std::string with_commas(std::size_t n) {
  std::string digits = std::to_string(n), out;
  for (std::size_t i = 0; i < digits.size(); ++i) {
    if (i > 0 && (digits.size() - i) % 3 == 0) out += ',';
    out += digits[i];
  }
  return out;
}

// one page of the file, read where it lies
class Page {
 public:
  Page(std::string_view file_bytes, int number)
      : bytes_(file_bytes.substr(static_cast<std::size_t>(number) * kPageBytes, kPageBytes)), number_(number) {}
  int number() const { return number_; }
  unsigned byte(std::size_t at) const { return static_cast<unsigned char>(bytes_[at]); }
  unsigned repeat() const { return byte(kRepeat); }
  unsigned schedule() const { return byte(kSchedule); }
  unsigned stepnum() const { return byte(kStepnum); }
  unsigned speed() const { return byte(kSpeed); }
  unsigned accel() const { return byte(kAccel); }
  int next() const { return static_cast<int>(byte(kNext)); }
  std::size_t step_at(int step) const { return kHeaderBytes + static_cast<std::size_t>(step) * kStepBytes; }
  unsigned position(int step, int id) const {
    const std::size_t at = step_at(step) + 2 * static_cast<std::size_t>(id);
    return byte(at) | (byte(at + 1) << 8);
  }
  unsigned pause(int step) const { return byte(step_at(step) + 62); }
  unsigned time(int step) const { return byte(step_at(step) + 63); }
  unsigned sum() const {
    const auto add = [](unsigned s, char c) { return s + static_cast<unsigned char>(c); };
    return std::accumulate(bytes_.begin(), bytes_.end(), 0u, add) & 0xff;
  }
  bool checksum_ok() const { return sum() == 0xff; }
  // what ROBOTIS's player starts: a page that passes its checksum, with steps and a repeat
  bool playable() const { return checksum_ok() && repeat() > 0 && stepnum() > 0; }
  // the name, "" when it has none or a byte that is not printable
  // the name up to its NUL; ROBOTIS's action editor keeps the line end it read the name with
  // ("f_get_up\n" in ROBOTIS's own motion_4095.bin), so a line end ends it too; "" if not text
  std::string name() const {
    std::string out;
    for (std::size_t i = 0; i < kNameBytes && bytes_[i] != '\0' && bytes_[i] != '\n' && bytes_[i] != '\r'; ++i) {
      if (bytes_[i] < 0x20 || bytes_[i] > 0x7e) return "";
      out += bytes_[i];
    }
    while (!out.empty() && out.back() == ' ') out.pop_back();
    return out;
  }
  // "page 81 (f_get_up)" for messages
  std::string where() const {
    const std::string n = name();
    return "page " + std::to_string(number_) + (n.empty() ? "" : " (" + n + ")");
  }

 private:
  std::string_view bytes_;
  int number_;
};

bool is_number(std::string_view s) {
  return !s.empty() && s.size() <= 6 && std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
}

// a name that reads as a page number ("12", "page 12") is not used as a motion's name
bool looks_like_page(std::string_view name) {
  return is_number(name) || (name.starts_with("page ") && is_number(name.substr(5)));
}

// the motions of the file: the pages the player starts, each by its name, else "page N" (a
// name used before, or one that reads as a page number, is "page N" too)
struct Listed { int page = 0; std::string label; };
std::vector<Listed> motions_of(std::string_view bytes) {
  std::vector<Listed> out;
  std::set<std::string> taken;
  for (int p = 1; p <= kLastPage; ++p) {
    const Page page(bytes, p);
    if (!page.playable()) continue;
    std::string label = page.name();
    if (label.empty() || looks_like_page(label) || taken.count(label)) label = "page " + std::to_string(p);
    taken.insert(label);
    out.push_back({p, std::move(label)});
  }
  return out;
}

// "f_get_up, b_get_up, ... (34 in all)": the first 20
std::string list_of(const std::vector<Listed>& listed) {
  std::string out;
  for (std::size_t i = 0; i < listed.size() && i < 20; ++i) out += (i ? ", " : "") + listed[i].label;
  if (listed.size() > 20) out += ", ... (" + std::to_string(listed.size()) + " in all)";
  return out;
}

// the page options.motion names (its name, "page N" or N), 0 when there is none (said)
int chosen_page(std::string_view bytes, const std::vector<Listed>& listed, const std::string& wanted,
                const std::string& file, Diagnostics& diags) {
  const std::string how = "say which with --motion NAME (a page's name, or its number 1..255)";
  if (wanted.empty()) {
    if (listed.size() == 1) return listed.front().page;
    if (listed.empty())
      diags.error(file, 0, "no motions: every page 1..255 is empty (no steps, or repeat 0) or fails its checksum");
    else
      diags.error(file, 0, "this file holds " + std::to_string(listed.size()) + " motions: " + list_of(listed) + "; " + how);
    return 0;
  }
  for (const auto& l : listed)
    if (l.label == wanted) return l.page;
  const std::string_view digits = std::string_view(wanted).substr(wanted.starts_with("page ") ? 5 : 0);
  if (!is_number(digits)) {
    const std::string holds = listed.empty() ? std::string(" (it holds none)") : "; it holds " + list_of(listed);
    diags.error(file, 0, "no motion '" + excerpt(wanted) + "' in this file" + holds + "; " + how);
    return 0;
  }
  const int number = std::stoi(std::string(digits));
  if (number == 0 || number > kLastPage) {
    diags.error(file, 0, "no page " + std::to_string(number) + " to play: pages 1..255 hold motions (page 0 is reserved: "
                             "a next of 0 ends a motion); " + how);
    return 0;
  }
  const Page page(bytes, number);
  if (page.checksum_ok() && !page.playable()) {
    diags.error(file, 0, page.where() + " is empty (" + (page.stepnum() == 0 ? "no steps" : "repeat 0") +
                             "): ROBOTIS's player plays nothing for it; " + how);
    return 0;
  }
  return number;
}

// what stops the player on a page: more steps than a page has, a speed it divides by, a schedule
// it does not know; "" if none
std::string page_fault(const Page& page) {
  if (page.stepnum() > kMaxSteps)
    return page.where() + ": stepnum " + std::to_string(page.stepnum()) +
           ", more than the 7 steps a page holds (the player would read past the page); set it to 0..7";
  if (page.speed() == 0)
    return page.where() + ": speed 0 (the player divides by it); set a speed 1..255 (32 is ROBOTIS's default)";
  if (page.schedule() != kSpeedBase && page.schedule() != kTimeBase)
    return page.where() + ": schedule " + std::to_string(page.schedule()) +
           " is neither speed base (0) nor time base (10): the player does not move the joints for it";
  return "";
}

using Ticks = std::array<std::optional<unsigned>, kIds>;

// one reading of a file: the robot, the motion so far, and what was said once
struct Reading {
  Reading(const std::string& f, Diagnostics& d, const RobotDescription& r) : file(f), diags(d), robot(r) { joint.fill(-1); }
  const std::string& file;
  Diagnostics& diags;
  const RobotDescription& robot;
  std::array<int, kIds> joint{};  // the robot's joint of each id, -1 none
  Motion motion;
  Ticks target{};  // each id's last target (a speed-base step's time follows from its moves)
  bool full = false, said_torque = false, said_ids = false, said_start = false, gains = false;
};

// the ticks of a step's joints (unset: INVALID, torque off, out of range or no joint of the
// robot); said once each, and out-of-range ticks once a step (report: the page's first pass)
Ticks ticks_of(Reading& r, const Page& page, int step, bool report) {
  Ticks ticks{};
  const std::string where = page.where() + " step " + std::to_string(step);
  std::string bad;
  int bad_count = 0;
  for (int id = 0; id < static_cast<int>(kIds); ++id) {
    const unsigned raw = page.position(step, id);
    if (raw & kInvalid) continue;
    if (raw & kTorqueOff) {
      if (once(r.said_torque))
        r.diags.warn(r.file, 0, where + ": " + id_text(id) + " is marked torque off (0x2000: captured while its torque "
                                "was off); KME leaves such joints unset (they hold where they are), here and after");
      continue;
    }
    if (r.joint[static_cast<std::size_t>(id)] < 0) {
      if (once(r.said_ids))
        r.diags.warn(r.file, 0, where + ": " + id_text(id) + " holds " + std::to_string(raw) + ", but robot " +
                                r.robot.name + " has no joint for that id; such values are not kept");
      continue;
    }
    if (raw > kMaxTick) {
      if (bad_count++ == 0) bad = id_text(id) + " is " + std::to_string(raw);
      continue;
    }
    ticks[static_cast<std::size_t>(id)] = raw;
  }
  if (bad_count == 0 || !report) return ticks;
  const std::string more = bad_count > 1 ? " (and " + std::to_string(bad_count - 1) + " more)" : "";
  r.diags.error(r.file, 0, where + ": " + bad + more +
                               ", outside the servo's 0..4095; left unset (fix the page in ROBOTIS's action editor)");
  return ticks;
}

// control cycles the player spends on a step's move, as its schedule says
unsigned move_cycles(Reading& r, const Page& page, int step, const Ticks& ticks) {
  const unsigned max_speed = std::max(1u, (page.time(step) * page.speed()) >> 5);
  unsigned total = max_speed;
  if (page.schedule() == kSpeedBase) {
    // as long as the largest move takes; a joint's first move starts where the robot is
    unsigned largest = 0;
    for (std::size_t id = 0; id < ticks.size(); ++id) {
      if (!ticks[id]) continue;
      if (!r.target[id]) {
        r.target[id] = tick_of(r.robot.joints[static_cast<std::size_t>(r.joint[id])].rest);
        if (once(r.said_start))
          r.diags.warn(r.file, 0, page.where() + " is speed base: a step lasts as long as its largest move takes, and "
                                  "a joint's first move starts where the robot is; KME measured it from the rest pose");
      }
      const int move = static_cast<int>(*ticks[id]) - static_cast<int>(*r.target[id]);
      largest = std::max(largest, static_cast<unsigned>(std::abs(move)));
    }
    total = largest * 40 / (max_speed * 3);
  }
  // a move of 1 or 2 cycles has no room for its ramps: the player skips it (the joints get there
  // at the start of the next step)
  if ((total == 1 || total == 2) && page.accel() > 0) total = 0;
  return total + 3;  // the cycle starting the step, and one between its ramp, middle and ramp out
}

bool add_pose(Reading& r, Pose pose) {
  if (too_many_values(r.motion.poses.size() + 1, r.motion.joints.size())) {
    r.diags.error(r.file, 0, too_many_values_message(r.motion.joints.size()) + "; the rest of the motion was not read");
    r.full = true;
    return false;
  }
  r.motion.poses.push_back(std::move(pose));
  return true;
}

// a step: a linear pose arriving when the player arrives, then its pause as a hold
void play_step(Reading& r, const Page& page, int step, unsigned pass) {
  const Ticks ticks = ticks_of(r, page, step, pass == 1);
  Pose pose;
  const std::string label = page.name().empty() ? "page " + std::to_string(page.number()) : page.name();
  pose.name = label + " step " + std::to_string(step) + (pass > 1 ? " (repeat " + std::to_string(pass) + ")" : "");
  pose.time = move_cycles(r, page, step, ticks) * kCycle;
  pose.values.assign(r.motion.joints.size(), std::nullopt);
  for (std::size_t id = 0; id < ticks.size(); ++id) {
    if (!ticks[id]) continue;
    pose.values[static_cast<std::size_t>(r.joint[id])] = radians_of(*ticks[id]);
    r.target[id] = ticks[id];
  }
  const unsigned pause = (page.pause(step) << 5) / page.speed();
  Pose hold;
  if (pause > 0) {
    hold = pose;
    hold.name = pose.name + " pause";
    hold.time = (pause + 1) * kCycle;  // and the cycle leaving the pause
  }
  if (add_pose(r, std::move(pose)) && pause > 0) add_pose(r, std::move(hold));
}

// a page's steps, `repeat` times; false when the page cannot be played (said)
bool play_page(Reading& r, const Page& page) {
  if (const std::string fault = page_fault(page); !fault.empty()) {
    r.diags.error(r.file, 0, fault);
    return false;
  }
  for (std::size_t g = 0; g < kGainCount; ++g) r.gains = r.gains || page.byte(kGains + g) != 0;
  for (unsigned pass = 1; pass <= page.repeat() && !r.full; ++pass)
    for (int step = 0; step < static_cast<int>(page.stepnum()) && !r.full; ++step) play_step(r, page, step, pass);
  return !r.full;
}

// the page and the pages its next chain plays after it, each once
void play_chain(Reading& r, std::string_view bytes, int first) {
  std::vector<int> chain{first};
  Page page(bytes, first);
  while (play_page(r, page)) {
    const int next = page.next();
    if (next == 0) return;
    const Page after(bytes, next);
    std::string path;
    for (int p : chain) path += std::to_string(p) + " -> ";
    if (std::find(chain.begin(), chain.end(), next) != chain.end()) {
      const std::string which = next == page.number() ? "itself" : std::to_string(next);
      r.diags.error(r.file, 0, page.where() + ": its next page is " + which + ", so the chain " + path +
                                   std::to_string(next) + " loops: ROBOTIS's player plays it until stopped; KME read "
                                   "each page once (set the last page's next to 0)");
      return;
    }
    if (!after.playable()) {
      r.diags.warn(r.file, 0, page.where() + ": its next page " + std::to_string(next) +
                                  (after.checksum_ok() ? " is empty" : " fails its checksum") +
                                  ", so the motion ends there, as it does in ROBOTIS's player");
      return;
    }
    chain.push_back(next);
    page = after;
  }
}

// the robot: the one given, else the OP3; and which of its joints each id drives
std::optional<RobotDescription> robot_of(MotionReadResult& result, const RobotDescription* given, const std::string& file) {
  if (given) {
    result.choice = RobotChoice::given;
    return *given;
  }
  auto found = find_robot("op3");
  if (!found.robot) {
    result.diagnostics.error(file, 0, "the bundled robot op3 does not load; say --robot");
    return std::nullopt;
  }
  result.choice = RobotChoice::named_by_file;
  result.robot_note = "a ROBOTIS action file is for the OP3; a Darwin-OP's uses the same servo ids";
  return found.robot;
}

MotionReadResult read_robotis(std::string_view bytes, const std::string& file, const RobotDescription* robot,
                              const MotionReadOptions& options) {
  MotionReadResult result;
  auto& diags = result.diagnostics;
  if (bytes.size() != kFileBytes) {
    diags.error(file, 0, "is " + with_commas(bytes.size()) + " bytes; a ROBOTIS action file must be exactly " +
                             with_commas(kFileBytes) + " bytes: 256 pages of 512; is this a ROBOTIS action file?");
    return result;
  }
  const auto listed = motions_of(bytes);
  for (const auto& l : listed) result.motions_in_file.push_back(l.label);
  auto chosen = robot_of(result, robot, file);
  if (!chosen) return result;
  Reading r(file, diags, *chosen);
  std::string missing;
  int found = 0;
  for (std::size_t id = 1; id < kJointOfId.size(); ++id) {
    r.joint[id] = chosen->index_of(kJointOfId[id]);
    if (r.joint[id] >= 0) ++found;
    else missing += (missing.empty() ? "" : ", ") + std::string(kJointOfId[id]);
  }
  if (found == 0) {
    diags.error(file, 0, "robot " + chosen->name + " has none of the OP3's joints (r_sho_pitch .. head_tilt) that the "
                         "file's servo ids 1..20 drive; say --robot op3, or a description with those joint names");
    return result;
  }
  const int first = chosen_page(bytes, listed, options.motion, file, diags);
  if (first == 0) return result;
  const Page page(bytes, first);
  if (!page.checksum_ok())
    diags.error(file, 0, page.where() + ": its 512 bytes sum to " + std::to_string(page.sum()) + ", not 255 (the checksum, "
                         "byte 31, does not match): ROBOTIS's player takes such a page for empty and does not play it; "
                         "read as it is (saving the page in ROBOTIS's action editor sets the checksum)");
  r.motion.robot = chosen->name;
  r.motion.joints = chosen->joint_names();
  play_chain(r, bytes, first);
  if (!missing.empty())
    diags.warn(file, 0, "robot " + chosen->name + " has no " + missing + ": those servo ids are not kept");
  if (r.gains)
    diags.warn(file, 0, page.where() + ": the pages' P gains (pgain; a Darwin-OP's compliance slopes), bytes 32..62 "
                        "of a page's header, are not kept: KME plays at the gains the robot is set to");
  if (r.motion.poses.empty() && !diags.has_errors()) diags.error(file, 0, page.where() + ": no steps to read");
  result.motion = std::move(r.motion);
  result.robot = std::move(chosen);
  return result;
}

// --- writing: a motion as page 1 of a fresh file (and the pages after it, chained by next) ---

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

}  // namespace

void register_robotis_action(MotionFormatRegistry& registry) {
  MotionFormatInfo info;
  info.name = "robotis";
  info.aliases = {"op3-action"};
  info.extensions = {".bin"};
  info.title = "ROBOTIS action file";
  info.holds_many = true;
  info.robots = "ROBOTIS OP3 (op3); a Darwin-OP's motion_4096.bin reads too (the same servo ids)";
  info.loses = "reading: the pages' P gains (or compliance slopes), and each step plays linearly instead of "
               "ROBOTIS's ramped profile. Writing (page 1 onwards of a fresh file, or one page of an existing file with "
               "--into NAME, the rest kept byte for byte): pose names, the comment, goal and "
               "start, interpolation kinds other than linear (resampled into 40 ms linear steps), Bezier handles, "
               "joints without a servo id; values rounded to ticks, times to 8 ms cycles";
  info.holds.partial_poses = true;
  info.holds.resamples_kinds = true;
  registry.add(std::make_unique<SimpleCodec>(std::move(info), read_robotis, write_robotis, write_robotis_into));
}

}  // namespace kme::detail
