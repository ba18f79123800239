// The registry of motion formats: the one place that names them (each registers itself).
#include <algorithm>
#include <filesystem>

#include "formats_internal.hpp"

namespace kme {

namespace {
std::string lower(std::string_view text) {
  std::string out(text);
  for (auto& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}
}  // namespace

bool MotionFormatRegistry::add(std::unique_ptr<MotionFormatCodec> codec) {
  if (!codec || codec->info().name.empty()) return false;
  const MotionFormatInfo& info = codec->info();
  if (find(info.name)) return false;
  for (const auto& alias : info.aliases)
    if (find(alias)) return false;
  for (const auto& other : codecs_)
    for (const auto& e : other->info().extensions)
      if (std::find(info.extensions.begin(), info.extensions.end(), e) != info.extensions.end()) return false;
  codecs_.push_back(std::move(codec));
  return true;
}

const MotionFormatCodec* MotionFormatRegistry::find(std::string_view name) const {
  if (name.empty()) return nullptr;
  for (const auto& codec : codecs_) {
    const MotionFormatInfo& info = codec->info();
    if (info.name == name || std::find(info.aliases.begin(), info.aliases.end(), name) != info.aliases.end())
      return codec.get();
  }
  return nullptr;
}

const MotionFormatCodec* MotionFormatRegistry::for_path(std::string_view path) const {
  const std::string ext = lower(std::filesystem::path(path).extension().string());
  if (ext.empty()) return nullptr;
  for (const auto& codec : codecs_)
    for (const auto& e : codec->info().extensions)
      if (ext == e) return codec.get();
  return nullptr;
}

const MotionFormatRegistry& motion_format_registry() {
  static const MotionFormatRegistry registry = [] {
    MotionFormatRegistry r;
    // the order kme formats and the file dialogs list them
    detail::register_legacy_kme(r);
    detail::register_native(r);
    detail::register_csv(r);
    detail::register_runswift_pos(r);
    detail::register_webots_motion(r);
    detail::register_choregraphe(r);
    detail::register_bhuman_mof(r);
    detail::register_bhuman_keyframes(r);
    detail::register_robotis_action(r);
    detail::register_play_motion2(r);
    detail::register_pypot_move(r);
    detail::register_fcp_slots(r);
    return r;
  }();
  return registry;
}

}  // namespace kme
