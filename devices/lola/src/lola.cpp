// LoLA packets (lola.hpp): msgpack-cxx's packer into fixed buffers, and an allocation-free reader
// of the MessagePack LoLA uses (maps, strings, arrays, floats, integers, booleans).
#include "kme/lola/lola.hpp"

#include <cmath>
#include <cstdio>
#include <limits>
#include <type_traits>
#include <cstring>

#include <msgpack.hpp>

namespace kme::lola {

const std::array<std::string_view, kJoints> kJointNames = {
    "HeadYaw",        "HeadPitch",      "LShoulderPitch", "LShoulderRoll", "LElbowYaw",
    "LElbowRoll",     "LWristYaw",      "LHipYawPitch",   "LHipRoll",      "LHipPitch",
    "LKneePitch",     "LAnklePitch",    "LAnkleRoll",     "RHipRoll",      "RHipPitch",
    "RKneePitch",     "RAnklePitch",    "RAnkleRoll",     "RShoulderPitch", "RShoulderRoll",
    "RElbowYaw",      "RElbowRoll",     "RWristYaw",      "LHand",         "RHand"};

const std::array<std::string_view, 14> kTouchNames = {
    "ChestBoard", "HeadFront", "HeadMiddle", "HeadRear",  "LFootLeft", "LFootRight", "LHandBack",
    "LHandLeft",  "LHandRight", "RFootLeft", "RFootRight", "RHandBack", "RHandLeft",  "RHandRight"};

const std::array<std::string_view, 13> kSensorKeys = {"Stiffness", "Position",  "Temperature", "Current", "Battery",
                                                      "Accelerometer", "Gyroscope", "Angles", "Sonar", "FSR",
                                                      "Touch", "Status", "RobotConfig"};

const std::array<std::string_view, 11> kActuatorKeys = {"Position", "Stiffness", "REar",  "LEar",  "Chest", "LEye",
                                                        "REye",     "LFoot",     "RFoot", "Skull", "Sonar"};

int joint_index(std::string_view name) {
  for (std::size_t i = 0; i < kJoints; ++i)
    if (kJointNames[i] == name) return static_cast<int>(i);
  return -1;
}

namespace {

// --- encoding: msgpack-cxx's packer writing into a fixed buffer ---

struct FixedBuffer {
  std::uint8_t* data;
  std::size_t capacity, size = 0;
  bool overflow = false;
  void write(const char* p, std::size_t n) {
    if (size + n > capacity) {
      overflow = true;
      return;
    }
    std::memcpy(data + size, p, n);
    size += n;
  }
};

using Packer = msgpack::packer<FixedBuffer>;

void key(Packer& pk, std::string_view k) {
  pk.pack_str(static_cast<std::uint32_t>(k.size()));
  pk.pack_str_body(k.data(), static_cast<std::uint32_t>(k.size()));
}

// always float32 (0xCA), as LoLA writes them: msgpack-cxx's pack_float writes whole numbers as
// integers, which LoLA's readers do not take
void float32(FixedBuffer& buf, float f) {
  std::uint32_t bits;
  std::memcpy(&bits, &f, 4);
  const char b[5] = {static_cast<char>(0xCA), static_cast<char>(bits >> 24), static_cast<char>(bits >> 16),
                     static_cast<char>(bits >> 8), static_cast<char>(bits)};
  buf.write(b, 5);
}

template <std::size_t N>
void floats(Packer& pk, FixedBuffer& buf, std::string_view k, const std::array<float, N>& a) {
  key(pk, k);
  pk.pack_array(N);
  for (float f : a) float32(buf, f);
}

// --- decoding: a reader of one MessagePack value after another ---

class Reader {
 public:
  explicit Reader(std::span<const std::uint8_t> in) : in_(in) {}
  bool more(std::size_t n) const { return at_ + n <= in_.size(); }
  std::size_t at() const { return at_; }
  bool truncated() const { return truncated_; }

  std::uint8_t byte() { return more(1) ? in_[at_++] : fail(); }
  std::uint32_t be(std::size_t n) {
    std::uint32_t v = 0;
    for (std::size_t i = 0; i < n; ++i) v = v << 8 | byte();
    return v;
  }
  // a container's size, -1 when the next value is another kind
  long map_size() {
    const std::uint8_t b = peek();
    if ((b & 0xF0) == 0x80) return ++at_, b & 0x0F;
    if (b == 0xDE) return ++at_, static_cast<long>(be(2));
    if (b == 0xDF) return ++at_, static_cast<long>(be(4));
    return -1;
  }
  long array_size() {
    const std::uint8_t b = peek();
    if ((b & 0xF0) == 0x90) return ++at_, b & 0x0F;
    if (b == 0xDC) return ++at_, static_cast<long>(be(2));
    if (b == 0xDD) return ++at_, static_cast<long>(be(4));
    return -1;
  }
  bool str(std::string_view* out) {
    const std::uint8_t b = peek();
    std::size_t n = 0;
    if ((b & 0xE0) == 0xA0) n = (++at_, b & 0x1F);
    else if (b == 0xD9) n = (++at_, be(1));
    else if (b == 0xDA) n = (++at_, be(2));
    else if (b == 0xDB) n = (++at_, be(4));
    else return false;
    if (!more(n)) return fail(), false;
    *out = std::string_view(reinterpret_cast<const char*>(in_.data() + at_), n);
    at_ += n;
    return true;
  }
  // a number of any MessagePack kind (LoLA: float32; joint statuses: integers)
  bool number(double* out) {
    const std::uint8_t b = peek();
    if (b <= 0x7F) return ++at_, *out = b, true;
    if (b >= 0xE0) return ++at_, *out = static_cast<std::int8_t>(b), true;
    switch (b) {
      case 0xCA: {
        ++at_;
        const std::uint32_t bits = be(4);
        float f;
        std::memcpy(&f, &bits, 4);
        return *out = f, true;
      }
      case 0xCB: {
        ++at_;
        const std::uint64_t hi = be(4), lo = be(4);
        const std::uint64_t bits = hi << 32 | lo;
        double d;
        std::memcpy(&d, &bits, 8);
        return *out = d, true;
      }
      case 0xCC: return ++at_, *out = be(1), true;
      case 0xCD: return ++at_, *out = be(2), true;
      case 0xCE: return ++at_, *out = be(4), true;
      case 0xD0: return ++at_, *out = static_cast<std::int8_t>(be(1)), true;
      case 0xD1: return ++at_, *out = static_cast<std::int16_t>(be(2)), true;
      case 0xD2: return ++at_, *out = static_cast<std::int32_t>(be(4)), true;
      case 0xC2: return ++at_, *out = 0, true;  // false
      case 0xC3: return ++at_, *out = 1, true;  // true
      default: return false;
    }
  }
  // skips one value of any kind (depth-limited)
  bool skip(int depth = 0) {
    if (depth > 8) return false;
    const std::uint8_t b = peek();
    double d;
    std::string_view s;
    if (number(&d) || str(&s)) return !truncated_;
    if (b == 0xC0) return ++at_, true;
    long n = array_size();
    if (n >= 0) {
      for (long i = 0; i < n; ++i)
        if (!skip(depth + 1)) return false;
      return true;
    }
    n = map_size();
    if (n >= 0) {
      for (long i = 0; i < 2 * n; ++i)
        if (!skip(depth + 1)) return false;
      return true;
    }
    if (b == 0xC4 || b == 0xC5 || b == 0xC6) {  // bin
      ++at_;
      const std::size_t len = be(b == 0xC4 ? 1 : b == 0xC5 ? 2 : 4);
      if (!more(len)) return fail(), false;
      at_ += len;
      return true;
    }
    return false;
  }

 private:
  std::uint8_t peek() { return more(1) ? in_[at_] : fail(); }
  std::uint8_t fail() {
    truncated_ = true;
    at_ = in_.size();
    return 0xC1;  // "never used": matches no kind
  }
  std::span<const std::uint8_t> in_;
  std::size_t at_ = 0;
  bool truncated_ = false;
};

void say(std::span<char> error, const char* what, std::string_view k) {
  if (!error.empty()) std::snprintf(error.data(), error.size(), "%s %.*s", what, static_cast<int>(k.size()), k.data());
}

// true when d converts to T without undefined behaviour (a float takes any double but a finite one
// beyond its range; an integer only what it can hold, never NaN)
template <class T>
bool fits(double d) {
  if constexpr (std::is_floating_point_v<T>)
    return !std::isfinite(d) || std::abs(d) <= static_cast<double>(std::numeric_limits<T>::max());
  else
    return d >= static_cast<double>(std::numeric_limits<T>::min()) && d <= static_cast<double>(std::numeric_limits<T>::max());
}

template <class T, std::size_t N>
bool read_array(Reader& r, std::array<T, N>& out, std::string_view k, std::span<char> error) {
  if (r.array_size() != static_cast<long>(N)) return say(error, "wrong size or kind of", k), false;
  for (auto& v : out) {
    double d;
    if (!r.number(&d)) return say(error, "a value that is no number in", k), false;
    if (!fits<T>(d)) return say(error, "a value out of range in", k), false;
    v = static_cast<T>(d);
  }
  return true;
}

// reads one map, calling field(key, reader) for each key; false on malformed data
template <class Field>
DecodeResult read_map(std::span<const std::uint8_t> in, std::size_t* consumed, std::span<char> error, Field&& field) {
  Reader r(in);
  const long n = r.map_size();
  if (r.truncated()) return DecodeResult::incomplete;
  if (n < 0) return say(error, "not a map:", "packet"), DecodeResult::malformed;
  for (long i = 0; i < n; ++i) {
    std::string_view k;
    if (!r.str(&k)) return r.truncated() ? DecodeResult::incomplete : (say(error, "a key that is no string after", ""), DecodeResult::malformed);
    const int handled = field(k, r);
    if (r.truncated()) return DecodeResult::incomplete;
    if (handled < 0) return DecodeResult::malformed;
    if (handled == 0 && !r.skip()) return r.truncated() ? DecodeResult::incomplete : DecodeResult::malformed;
  }
  if (r.truncated()) return DecodeResult::incomplete;
  if (consumed) *consumed = r.at();
  return DecodeResult::ok;
}

}  // namespace

std::size_t encode(const SensorData& d, std::span<std::uint8_t> out) {
  FixedBuffer buf{out.data(), out.size()};
  Packer pk(buf);
  pk.pack_map(13);
  floats(pk, buf, "Stiffness", d.stiffness);
  floats(pk, buf, "Position", d.position);
  floats(pk, buf, "Temperature", d.temperature);
  floats(pk, buf, "Current", d.current);
  floats(pk, buf, "Battery", d.battery);
  floats(pk, buf, "Accelerometer", d.accelerometer);
  floats(pk, buf, "Gyroscope", d.gyroscope);
  floats(pk, buf, "Angles", d.angles);
  floats(pk, buf, "Sonar", d.sonar);
  floats(pk, buf, "FSR", d.fsr);
  floats(pk, buf, "Touch", d.touch);
  key(pk, "Status");
  pk.pack_array(kJoints);
  for (auto s : d.status) pk.pack_int32(s);
  key(pk, "RobotConfig");
  pk.pack_array(4);
  for (const auto& s : d.robot_config) key(pk, std::string_view(s.data(), strnlen(s.data(), s.size())));
  return buf.overflow ? 0 : buf.size;
}

std::size_t encode(const ActuatorData& d, std::span<std::uint8_t> out) {
  FixedBuffer buf{out.data(), out.size()};
  Packer pk(buf);
  pk.pack_map(d.has_sonar ? 11 : 10);
  floats(pk, buf, "Position", d.position);
  floats(pk, buf, "Stiffness", d.stiffness);
  floats(pk, buf, "REar", d.r_ear);
  floats(pk, buf, "LEar", d.l_ear);
  floats(pk, buf, "Chest", d.chest);
  floats(pk, buf, "LEye", d.l_eye);
  floats(pk, buf, "REye", d.r_eye);
  floats(pk, buf, "LFoot", d.l_foot);
  floats(pk, buf, "RFoot", d.r_foot);
  floats(pk, buf, "Skull", d.skull);
  if (d.has_sonar) {
    key(pk, "Sonar");
    pk.pack_array(2);
    for (bool b : d.sonar) b ? pk.pack_true() : pk.pack_false();
  }
  return buf.overflow ? 0 : buf.size;
}

DecodeResult decode(std::span<const std::uint8_t> in, SensorData& d, std::size_t* consumed, std::span<char> error) {
  return read_map(in, consumed, error, [&](std::string_view k, Reader& r) -> int {
    bool ok = true;
    if (k == "Stiffness") ok = read_array(r, d.stiffness, k, error);
    else if (k == "Position") ok = read_array(r, d.position, k, error);
    else if (k == "Temperature") ok = read_array(r, d.temperature, k, error);
    else if (k == "Current") ok = read_array(r, d.current, k, error);
    else if (k == "Battery") ok = read_array(r, d.battery, k, error);
    else if (k == "Accelerometer") ok = read_array(r, d.accelerometer, k, error);
    else if (k == "Gyroscope") ok = read_array(r, d.gyroscope, k, error);
    else if (k == "Angles") ok = read_array(r, d.angles, k, error);
    else if (k == "Sonar") ok = read_array(r, d.sonar, k, error);
    else if (k == "FSR") ok = read_array(r, d.fsr, k, error);
    else if (k == "Touch") ok = read_array(r, d.touch, k, error);
    else if (k == "Status") ok = read_array(r, d.status, k, error);
    else if (k == "RobotConfig") {
      if (r.array_size() != 4) return say(error, "wrong size or kind of", k), -1;
      for (auto& s : d.robot_config) {
        std::string_view v;
        if (!r.str(&v)) return say(error, "a value that is no string in", k), -1;
        const std::size_t n = v.size() < s.size() - 1 ? v.size() : s.size() - 1;
        std::memcpy(s.data(), v.data(), n);
        s[n] = '\0';
      }
    } else {
      return 0;  // unknown: skipped
    }
    return ok ? 1 : -1;
  });
}

DecodeResult decode(std::span<const std::uint8_t> in, ActuatorData& d, std::size_t* consumed, std::span<char> error) {
  d.has_sonar = false;
  return read_map(in, consumed, error, [&](std::string_view k, Reader& r) -> int {
    bool ok = true;
    if (k == "Position") ok = read_array(r, d.position, k, error);
    else if (k == "Stiffness") ok = read_array(r, d.stiffness, k, error);
    else if (k == "REar") ok = read_array(r, d.r_ear, k, error);
    else if (k == "LEar") ok = read_array(r, d.l_ear, k, error);
    else if (k == "Chest") ok = read_array(r, d.chest, k, error);
    else if (k == "LEye") ok = read_array(r, d.l_eye, k, error);
    else if (k == "REye") ok = read_array(r, d.r_eye, k, error);
    else if (k == "LFoot") ok = read_array(r, d.l_foot, k, error);
    else if (k == "RFoot") ok = read_array(r, d.r_foot, k, error);
    else if (k == "Skull") ok = read_array(r, d.skull, k, error);
    else if (k == "Sonar") {
      ok = read_array(r, d.sonar, k, error);
      d.has_sonar = ok;
    } else {
      return 0;
    }
    return ok ? 1 : -1;
  });
}

}  // namespace kme::lola
