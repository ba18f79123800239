// ROBOTIS action files: what the reader (robotis_action.cpp) and the writer
// (robotis_action_write.cpp) share: the file's layout, a page read where it lies, the motions a
// file lists (not installed; the format itself is described in robotis_action.cpp).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <numeric>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "formats_internal.hpp"

namespace kme::detail::robotis {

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

inline double radians_of(unsigned tick) { return (static_cast<double>(tick) - kCentre) * std::numbers::pi / kCentre; }
inline unsigned tick_of(double radians) {
  const double tick = std::clamp(kCentre + radians * kCentre / std::numbers::pi, 0.0, static_cast<double>(kMaxTick));
  return static_cast<unsigned>(std::lround(tick));
}

// "r_el (id 5)", "id 23"
inline std::string id_text(int id) {
  const std::string n = "id " + std::to_string(id);
  if (id <= 0 || id >= static_cast<int>(kJointOfId.size())) return n;
  return std::string(kJointOfId[static_cast<std::size_t>(id)]) + " (" + n + ")";
}

// true the first time (a finding said once per file)
inline bool once(bool& said) { return !std::exchange(said, true); }

// "131,072"
inline std::string with_commas(std::size_t n) {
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

// a step's position per servo id (unset: the joint is not in it)
using Ticks = std::array<std::optional<unsigned>, kIds>;

// the motions of the file: the pages the player starts, each by its name, else "page N" (a
// name used before, or one that reads as a page number, is "page N" too)
struct Listed { int page = 0; std::string label; };
std::vector<Listed> motions_of(std::string_view bytes);
// "f_get_up, b_get_up, ... (34 in all)": the first 20
std::string list_of(const std::vector<Listed>& listed);
// the page `wanted` names (its name, "page N" or N), 0 when there is none (said)
int chosen_page(std::string_view bytes, const std::vector<Listed>& listed, const std::string& wanted,
                const std::string& file, Diagnostics& diags);
bool is_number(std::string_view s);
// a name that reads as a page number ("12", "page 12") is not used as a motion's name
bool looks_like_page(std::string_view name);

// a motion as page 1 of a fresh file; one motion into an existing file (robotis_action_write.cpp)
WriteResult write_robotis(const Motion& motion, const RobotDescription* robot);
WriteResult write_robotis_into(std::string_view existing, const std::string& file, const std::string& name,
                               const Motion& motion, const RobotDescription* robot);

}  // namespace kme::detail::robotis
