// ROBOTIS OP3 / Darwin-OP action files (motion_4095.bin, motion_4096.bin): read here, written in
// robotis_action_write.cpp. What ROBOTIS's action module takes (docs/formats.md "ROBOTIS"):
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
#include <set>

#include "kme/numbers.hpp"
#include "robotis_action.hpp"

namespace kme::detail {

namespace robotis {

bool is_number(std::string_view s) {
  return !s.empty() && s.size() <= 6 && std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
}

// a name that reads as a page number ("12", "page 12") is not used as a motion's name
bool looks_like_page(std::string_view name) {
  return is_number(name) || (name.starts_with("page ") && is_number(name.substr(5)));
}

// the motions of the file: the pages the player starts, each by its name, else "page N" (a
// name used before, or one that reads as a page number, is "page N" too)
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

}  // namespace robotis

namespace {

using namespace robotis;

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
  return given_or_bundled(result, file, given, "op3", RobotChoice::named_by_file,
                          "a ROBOTIS action file is for the OP3; a Darwin-OP's uses the same servo ids");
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
               "joints without a servo id, stiffness; values rounded to ticks, times to 8 ms cycles";
  info.holds.partial_poses = true;
  info.holds.resamples_kinds = true;
  registry.add(std::make_unique<SimpleCodec>(std::move(info), read_robotis, robotis::write_robotis, robotis::write_robotis_into));
}

}  // namespace kme::detail
