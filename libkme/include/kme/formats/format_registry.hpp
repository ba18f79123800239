// The motion formats, each one reader/writer behind one interface, registered by name.
//
// Every format lives in its own file under libkme/src/formats/ and registers itself with the
// registry (registry.cpp calls each format's register function: the one place that names them).
// Everything else (kme's commands, the editor's dialogs, messages, help) asks the registry: no
// list of formats or extensions is written anywhere else (formats_registry_test checks).
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "kme/formats/motion_file.hpp"

namespace kme {

// one format's reader and writer
class MotionFormatCodec {
 public:
  virtual ~MotionFormatCodec() = default;
  // its name, extensions, what it holds and loses (kme formats prints these)
  virtual const MotionFormatInfo& info() const = 0;
  // bytes -> a motion (or, for a container, the one options.motion names) and diagnostics with
  // file:line. robot: the robot to read values for, nullptr to let the reader choose
  virtual MotionReadResult read(std::string_view bytes, const std::string& file, const RobotDescription* robot,
                                const MotionReadOptions& options) const = 0;
  // motion -> bytes, diagnostics, and what of this motion the file could not hold (losses). The
  // default refuses: a read-only format
  virtual WriteResult write(const Motion& motion, const RobotDescription* robot) const;
  // a container format (MotionFormatInfo::replaces_one): `existing`, a file of it, with the motion
  // `name` replaced by this one (added when it holds none of that name) and every other byte kept.
  // The default refuses
  virtual WriteResult write_into(std::string_view existing, const std::string& file, const std::string& name,
                                 const Motion& motion, const RobotDescription* robot) const;
};

class MotionFormatRegistry {
 public:
  // false (and nothing added) when its name, an alias or an extension is taken already
  bool add(std::unique_ptr<MotionFormatCodec> codec);
  // by name or alias ("kme", "original"), nullptr if none
  const MotionFormatCodec* find(std::string_view name) const;
  const MotionFormatCodec* find(MotionFormat format) const { return find(format.name()); }
  // by a path's extension (case-insensitive), nullptr if none
  const MotionFormatCodec* for_path(std::string_view path) const;
  // in the order they were added
  const std::vector<std::unique_ptr<MotionFormatCodec>>& all() const { return codecs_; }

 private:
  std::vector<std::unique_ptr<MotionFormatCodec>> codecs_;
};

// the formats KME knows, made once
const MotionFormatRegistry& motion_format_registry();

}  // namespace kme
