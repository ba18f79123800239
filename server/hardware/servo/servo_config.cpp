// Reading and checking a servo backend's <hardware> block (servo_config.hpp).
#include "servo_config.hpp"

#include <algorithm>
#include <cmath>

#include "kme/numbers.hpp"

namespace kme::server::servo_backend {

using kme::servo::Protocol;
using kme::servo::ServoModel;

std::int32_t ServoJoint::steps(double a) const {
  const double s = model->centre + sign * ticks_per_radian * (a - offset);
  const double clamped = std::clamp(s, static_cast<double>(model->min_step), static_cast<double>(model->max_step));
  return static_cast<std::int32_t>(std::lround(clamped));
}

double ServoJoint::angle(std::int32_t s) const {
  // (in double: a servo reporting INT32_MIN overflowed s - centre)
  return offset + sign * (static_cast<double>(s) - static_cast<double>(model->centre)) / ticks_per_radian;
}

namespace {

std::string known_models(Family family) {
  std::string out;
  for (const auto& m : kme::servo::servo_models()) {
    const bool feetech = m.protocol == Protocol::feetech_sts || m.protocol == Protocol::feetech_scs;
    if (feetech != (family == Family::feetech)) continue;
    out += (out.empty() ? "" : ", ") + std::string(m.name);
  }
  return out;
}

// a whole number parameter in [lo, hi]
bool int_param(const HardwareInfo& info, const char* name, int lo, int hi, int* out, std::string* error) {
  const std::string text = info.parameter(name);
  if (text.empty()) return true;
  auto v = parse_double(text);
  if (!v || *v != std::floor(*v) || *v < lo || *v > hi) {
    *error = info.where() + "<param name=\"" + name + "\"> is '" + text + "', expected a whole number " +
             std::to_string(lo) + ".." + std::to_string(hi);
    return false;
  }
  *out = static_cast<int>(*v);
  return true;
}

bool real_param(const HardwareInfo& info, const char* name, double lo, double hi, double* out, std::string* error) {
  const std::string text = info.parameter(name);
  if (text.empty()) return true;
  auto v = parse_double(text);
  if (!v || !std::isfinite(*v) || *v < lo || *v > hi) {
    *error = info.where() + "<param name=\"" + name + "\"> is '" + text + "', expected a number " + format_double(lo) +
             ".." + format_double(hi);
    return false;
  }
  *out = *v;
  return true;
}

}  // namespace

bool read_servo_config(Family family, const RobotDescription& robot, const HardwareInfo* info, ServoConfig& c,
                       std::string* error) {
  const std::string backend = family == Family::dynamixel ? "dynamixel" : "feetech";
  auto fail = [&](const std::string& m) {
    if (error) *error = backend + ": " + m;
    return false;
  };
  if (!info)
    return fail("robot '" + robot.name + "' has no <hardware backend=\"" + backend + "\"> block in " +
                robot.source_file + " (servo ids and models; see docs/hardware.md), or choose --backend ideal");
  c = ServoConfig{};
  c.family = family;
  c.where = info->where();
  // protocol: Dynamixel 1.0 or 2.0; Feetech STS or SCS
  const std::string proto = info->protocol.empty() ? (family == Family::dynamixel ? "2.0" : "sts") : info->protocol;
  const bool ok_proto = kme::servo::parse_protocol(proto, &c.protocol) &&
                        ((family == Family::dynamixel) == (c.protocol == Protocol::dxl1 || c.protocol == Protocol::dxl2));
  if (!ok_proto)
    return fail(c.where + "protocol \"" + proto + "\" is not one of " +
                (family == Family::dynamixel ? "1.0, 2.0" : "sts, scs"));
  c.device = info->device;
  if (c.device.empty())
    return fail(c.where + "no device: give the serial port as device=\"/dev/ttyUSB0\" or kme-server --device PATH");
  if (info->baud > 0) c.baud = info->baud;

  // parameters
  // (listed in the order this message always gave them)
  if (const std::string unknown = info->unknown_parameter({"fault_after", "hold_time", "max_temperature", "return_delay_us",
                                                           "safe_state", "status_every", "timeout_us"});
      !unknown.empty())
    return fail(c.where + unknown);
  std::string why;
  if (!int_param(*info, "timeout_us", 100, 1000000, &c.reply_slack_us, &why) ||
      !int_param(*info, "return_delay_us", 0, 508, &c.return_delay_us, &why) ||
      !int_param(*info, "fault_after", 1, 1000, &c.fault_after, &why) ||
      !int_param(*info, "status_every", 1, 100000, &c.status_every, &why) ||
      !real_param(*info, "max_temperature", 20, 150, &c.max_temperature, &why))
    return fail(why);
  const std::string safe = info->parameter("safe_state", "hold");
  if (safe != "hold" && safe != "release")
    return fail(c.where + "<param name=\"safe_state\"> is '" + safe + "', expected hold or release");
  c.safe.kind = safe == "release" ? SafeState::Kind::release : SafeState::Kind::hold;
  c.safe.hold_s = c.safe.kind == SafeState::Kind::release ? 1.0 : 0.0;
  if (!real_param(*info, "hold_time", 0, 600, &c.safe.hold_s, &why)) return fail(why);
  c.safe.holds_unattended = true;  // a servo holds its last goal by itself

  // joints: each with an id and a model of this protocol
  for (const HardwareJoint& j : info->joints) {
    const std::string where = info->source_file + ":" + std::to_string(j.source_line) + ": ";
    if (j.id < 0) return fail(where + "joint '" + j.name + "' has no servo id (id=\"...\")");
    if (j.id > 253 || j.id == 0xFE) return fail(where + "joint '" + j.name + "': id " + std::to_string(j.id) + " is the broadcast id");
    const std::string model_name = j.model.empty() ? info->model : j.model;
    if (model_name.empty())
      return fail(where + "joint '" + j.name + "' has no servo model (model=\"...\" on the joint or the block; known: " +
                  known_models(family) + ")");
    const ServoModel* m = kme::servo::find_model(model_name);
    if (!m) return fail(where + "unknown servo model '" + model_name + "' (known: " + known_models(family) + ")");
    if (m->protocol != c.protocol)
      return fail(where + "joint '" + j.name + "': a " + std::string(m->name) + " speaks " +
                  std::string(kme::servo::to_string(m->protocol)) + ", the block says " +
                  std::string(kme::servo::to_string(c.protocol)));
    ServoJoint s;
    s.joint = j.joint;
    s.name = j.name;
    s.id = static_cast<std::uint8_t>(j.id);
    s.model = m;
    s.sign = j.sign;
    s.offset = j.offset;
    s.ratio = j.ratio;
    s.ticks_per_radian = (j.ticks_per_radian > 0 ? j.ticks_per_radian : m->ticks_per_radian()) * j.ratio;
    s.source_line = j.source_line;
    c.servos.push_back(s);
  }
  if (c.servos.empty()) return fail(c.where + "no <joint name=\"...\" id=\"...\"/> in the block");
  std::sort(c.servos.begin(), c.servos.end(), [](const ServoJoint& a, const ServoJoint& b) { return a.id < b.id; });
  // one control table on the bus: the registers read and written must be the same for all
  const ServoModel& first = *c.servos.front().model;
  for (const auto& s : c.servos) {
    const ServoModel& m = *s.model;
    if (m.present_position.address != first.present_position.address ||
        m.goal_position.address != first.goal_position.address || m.protocol != first.protocol)
      return fail(c.where + "servos with different control tables on one bus (" + std::string(first.name) + " and " +
                  std::string(m.name) + ") are not supported");
  }

  // every joint of the robot needs a servo, unless it follows another on one motor
  std::vector<bool> mapped(robot.size(), false);
  for (const auto& s : c.servos) mapped[static_cast<std::size_t>(s.joint)] = true;
  for (const auto& d : robot.default_couplings) {
    if (!d.mechanical) continue;
    const int follower = d.left_dominant ? d.right : d.left;
    const int dominant = d.left_dominant ? d.left : d.right;
    if (follower >= 0 && !mapped[static_cast<std::size_t>(follower)]) {
      c.followers.push_back({follower, dominant, d.kind == CouplingKind::mirrored ? -1.0 : 1.0});
      mapped[static_cast<std::size_t>(follower)] = true;
    }
  }
  std::string missing;
  for (std::size_t j = 0; j < robot.size(); ++j)
    if (!mapped[j]) missing += (missing.empty() ? "" : ", ") + robot.joints[j].name;
  if (!missing.empty()) return fail(c.where + "no servo for joint(s) " + missing + ": add <joint name=\"...\" id=\"...\"/>");
  return true;
}

}  // namespace kme::server::servo_backend
