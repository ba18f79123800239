// bench_formats.cpp - what reading a large motion costs in each format: time and peak memory of
// kme::read_motion_file on a 100,000-pose motion of nao-rc written in every format KME writes
// (and in the formats it only reads, generated here as their tools write them), against a
// baseline measured in the same run: the same motion as CSV.
//
//   bench_formats [--poses N] [--write PATH]
//
// Each read runs in a child process of its own (run_in_child), so that each peak RSS is that
// read's alone.
#include "report.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <locale>
#include <numbers>
#include <sstream>
#include <string>
#include <thread>

#include "kme/formats/motion_file.hpp"
#include "kme/robot.hpp"

namespace {

using kme::bench::fixed;

const char* const kSection = "formats";

// N linear poses of every joint, varied values within the limits, 20 ms apart
kme::Motion big_motion(const kme::RobotDescription& robot, std::size_t poses) {
  kme::Motion m;
  m.robot = robot.name;
  m.joints = robot.joint_names();
  m.poses.resize(poses);
  for (std::size_t p = 0; p < poses; ++p) {
    m.poses[p].time = 0.02;
    m.poses[p].values.resize(robot.size());
    for (std::size_t j = 0; j < robot.size(); ++j) {
      const auto& joint = robot.joints[j];
      const double mid = 0.5 * (joint.min + joint.max), half = 0.4 * (joint.max - joint.min);
      m.poses[p].values[j] = mid + half * std::sin(0.37 * static_cast<double>(j) + 0.011 * static_cast<double>(p));
    }
  }
  return m;
}

// joint c's value at pose p, in degrees, for the formats generated here
double degrees(std::size_t c, std::size_t p) { return 20.0 * std::sin(0.37 * static_cast<double>(c) + 0.011 * static_cast<double>(p)); }

// the same poses as Choregraphe's simplified Python export writes them (angleInterpolation: per joint
// its times in s and its angles in rad)
std::string choregraphe_py_text(const kme::RobotDescription& robot, std::size_t poses) {
  std::ostringstream out;
  out.imbue(std::locale::classic());
  out << "from naoqi import ALProxy\nnames = list()\ntimes = list()\nkeys = list()\n\n";
  for (std::size_t c = 0; c < robot.size(); ++c) {
    out << "names.append(\"" << robot.joints[c].name << "\")\ntimes.append([";
    for (std::size_t p = 0; p < poses; ++p) out << (p ? ", " : "") << fixed(0.02 * static_cast<double>(p + 1), 2);
    out << "])\nkeys.append([";
    for (std::size_t p = 0; p < poses; ++p) out << (p ? ", " : "") << fixed(degrees(c, p) * std::numbers::pi / 180, 5);
    out << "])\n\n";
  }
  out << "motion = ALProxy(\"ALMotion\")\nmotion.angleInterpolation(names, keys, times, True)\n";
  return out.str();
}

// the same poses as a Choregraphe timeline box (.xar): per joint an ActuatorCurve of keys at 50 fps, degrees
std::string choregraphe_xar_text(const kme::RobotDescription& robot, std::size_t poses) {
  std::ostringstream out;
  out.imbue(std::locale::classic());
  out << "<?xml version=\"1.0\" encoding=\"UTF-8\" ?>\n<ChoregrapheProject xar_version=\"3\">\n"
         "<Box name=\"root\" id=\"-1\"><Timeline enable=\"0\"><BehaviorLayer name=\"l\"><BehaviorKeyframe name=\"k\" index=\"1\"><Diagram>\n"
         "<Box name=\"bench\" id=\"1\"><Timeline enable=\"1\" fps=\"50\" start_frame=\"1\" end_frame=\"-1\" size=\""
      << poses << "\"><ActuatorList model=\"nao\">\n";
  for (std::size_t c = 0; c < robot.size(); ++c) {
    out << "<ActuatorCurve name=\"value\" actuator=\"" << robot.joints[c].name << "\" mute=\"0\" unit=\"0\">\n";
    for (std::size_t p = 0; p < poses; ++p) out << "<Key frame=\"" << p + 1 << "\" value=\"" << fixed(degrees(c, p), 2) << "\" />\n";
    out << "</ActuatorCurve>\n";
  }
  out << "</ActuatorList></Timeline></Box>\n</Diagram></BehaviorKeyframe></BehaviorLayer></Timeline></Box>\n</ChoregrapheProject>\n";
  return out.str();
}

// the same poses as one B-Human keyframeMotionEngine.cfg block: a keyframe of 20 ms each, degrees
std::string bhuman_keyframes_text(std::size_t poses) {
  std::ostringstream out;
  out.imbue(std::locale::classic());
  out << "keyframeBlock = {\n  bench = {\n    keyframes = [\n";
  const auto limb = [&](const char* name, std::size_t first, std::size_t p) {
    out << name << " = [";
    for (std::size_t i = 0; i < 6; ++i) out << (i ? ", " : "") << fixed(degrees(first + i, p), 2) << "deg";
    out << "]; ";
  };
  for (std::size_t p = 0; p < poses; ++p) {
    out << "      {duration = 20; angles = {head = [" << fixed(degrees(0, p), 2) << "deg, " << fixed(degrees(1, p), 2)
        << "deg]; positions = {";
    limb("leftArm", 2, p);
    limb("rightArm", 8, p);
    limb("leftLeg", 14, p);
    limb("rightLeg", 20, p);
    out << "};};},\n";
  }
  out << "    ];\n    interpolationType = Linear;\n  };\n};\n";
  return out.str();
}

// the same poses as pypot's MoveRecorder writes a move (50 Hz samples: per time each motor's
// [position in degrees, speed]), the motors named as the robot's joints
std::string pypot_text(const kme::RobotDescription& robot, std::size_t poses) {
  std::ostringstream out;
  out.imbue(std::locale::classic());
  out << "{\"framerate\": 50, \"positions\": {";
  for (std::size_t p = 0; p < poses; ++p) {
    out << (p ? ", " : "") << "\"" << fixed(0.02 * static_cast<double>(p), 2) << "\": {";
    for (std::size_t c = 0; c < robot.size(); ++c)
      out << (c ? ", " : "") << "\"" << robot.joints[c].name << "\": [" << fixed(degrees(c, p), 2) << ", 0.0]";
    out << "}";
  }
  out << "}}\n";
  return out.str();
}

// the same poses as FC Portugal's slot behaviors: a slot of 20 ms each moving the 22 joints (ids
// 0..21), degrees
std::string fcp_text(std::size_t poses) {
  std::ostringstream out;
  out.imbue(std::locale::classic());
  out << "<?xml version=\"1.0\" encoding=\"utf-8\"?>\n<behavior description=\"bench\" auto_head=\"0\">\n";
  for (std::size_t p = 0; p < poses; ++p) {
    out << "<slot delta=\"0.02\">";
    for (std::size_t c = 0; c < 22; ++c) out << "<move id=\"" << c << "\" angle=\"" << fixed(degrees(c, p), 1) << "\"/>";
    out << "</slot>\n";
  }
  out << "</behavior>\n";
  return out.str();
}

// the same poses as B-Human writes a .mof (26 columns in degrees, Int 1 = linear, ms)
std::string mof_text(std::size_t poses) {
  std::ostringstream out;
  out.imbue(std::locale::classic());
  out << "motion_id = bench\nlabel start\n";
  for (std::size_t p = 0; p < poses; ++p) {
    for (std::size_t c = 0; c < 26; ++c) out << fixed(degrees(c, p), 1) << ' ';
    out << "1 20\n";
  }
  return out.str();
}

struct Row {
  std::string format, title;
  double mib = 0;
  kme::bench::ChildRun read;
};

}  // namespace

int main(int argc, char** argv) {
  // options
  std::size_t poses = 100000;
  std::string write_path, command = argv[0];
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    command += " " + arg;
    if (i + 1 < argc && (arg == "--poses" || arg == "--write")) {
      const std::string value = argv[++i];
      command += " " + value;
      if (arg == "--poses") poses = static_cast<std::size_t>(std::atol(value.c_str()));
      if (arg == "--write") write_path = value;
    } else {
      std::fprintf(stderr, "usage: %s [--poses N] [--write PATH]\n", argv[0]);
      return 2;
    }
  }
  if (poses < 10 || poses > 500000) {
    std::fprintf(stderr, "%s: --poses must be 10 ... 500000\n", argv[0]);
    return 2;
  }
  auto found = kme::find_robot("nao-rc");
  if (!found.robot) {
    std::fprintf(stderr, "%s: the bundled robot nao-rc does not load\n", argv[0]);
    return 1;
  }
  const kme::RobotDescription& robot = *found.robot;
  const kme::Motion motion = big_motion(robot, poses);

  // every format's file: written by KME's writer, or generated as its tool writes it
  char dir_template[] = "/tmp/bench_formats_XXXXXX";
  if (!mkdtemp(dir_template)) {
    std::fprintf(stderr, "%s: cannot create a directory in /tmp\n", argv[0]);
    return 1;
  }
  const std::string dir = dir_template;
  std::vector<Row> rows;
  std::string skipped;
  for (const auto& f : kme::motion_formats()) {
    const std::string path = dir + "/motion" + f.extensions.front();
    std::string text;
    // reduced to keyframes as it is read (pypot's samples): another count of poses
    const bool reduces = f.name == "pypot";
    if (f.name == "robotis") {
      // (its 255 pages of 7 steps hold 1,785 poses, and only for the OP3)
      skipped += (skipped.empty() ? "" : "; ") + f.title + " (a file holds at most 1,785 steps, of the OP3's servos)";
      continue;
    } else if (f.writes) {
      auto written = kme::write_motion_text(motion, &robot, f.format);
      if (written.diagnostics.has_errors()) {
        skipped += (skipped.empty() ? "" : "; ") + f.title + " (" + written.diagnostics.first_error() + ")";
        continue;
      }
      text = std::move(written.text);
    } else if (f.name == "mof") {
      text = mof_text(poses);
    } else if (f.name == "choregraphe-py") {
      text = choregraphe_py_text(robot, poses);
    } else if (f.name == "choregraphe") {
      text = choregraphe_xar_text(robot, poses);
    } else if (f.name == "bhuman-keyframes") {
      text = bhuman_keyframes_text(poses);
    } else if (f.name == "pypot") {
      text = pypot_text(robot, poses);
    } else if (f.name == "fcp") {
      text = fcp_text(poses);
    } else {
      skipped += (skipped.empty() ? "" : "; ") + f.title + " (no generator for its files here yet)";
      continue;
    }
    if (text.size() > kme::max_motion_file_bytes) {
      // (what KME reads of any format at most: a file this large is refused, so there is no read to time)
      char why[160];
      std::snprintf(why, sizeof why, "%zu poses are %.0f MiB in this format, over the %zu MiB KME reads", poses,
                    static_cast<double>(text.size()) / (1024.0 * 1024.0), kme::max_motion_file_bytes >> 20);
      skipped += (skipped.empty() ? "" : "; ") + f.title + " (" + why + ")";
      continue;
    }
    std::ofstream(path, std::ios::binary) << text;
    Row row{f.name, f.title, static_cast<double>(text.size()) / (1024.0 * 1024.0), {}};
    const kme::MotionFormat format = f.format;
    row.read = kme::bench::run_in_child([&] {
      auto read = kme::read_motion_file(path, &robot, format);
      return read.motion && (reduces || read.motion->poses.size() == poses) && !read.diagnostics.has_errors();
    });
    if (!row.read.ok) {
      std::fprintf(stderr, "%s: reading %s failed\n", argv[0], path.c_str());
      return 1;
    }
    rows.push_back(std::move(row));
  }
  std::error_code ec;
  std::filesystem::remove_all(dir, ec);

  // the table, CSV the baseline
  const Row* csv = nullptr;
  for (const Row& r : rows)
    if (r.format == "csv") csv = &r;
  if (!csv) {
    std::fprintf(stderr, "%s: no CSV baseline\n", argv[0]);
    return 1;
  }
  std::ostringstream table;
  table << "| format | file MiB | read s | poses/s | × CSV time | peak RSS MiB | × CSV peak |\n"
           "|---|---:|---:|---:|---:|---:|---:|\n";
  for (const Row& r : rows)
    table << "| " << r.title << (r.format == "csv" ? " (baseline)" : "") << " | " << fixed(r.mib, 1) << " | "
          << fixed(r.read.seconds, 3) << " | " << fixed(static_cast<double>(poses) / r.read.seconds, 0) << " | "
          << fixed(r.read.seconds / csv->read.seconds, 2) << " | " << fixed(r.read.peak_mib, 1) << " | "
          << fixed(r.read.peak_mib / csv->read.peak_mib, 2) << " |\n";
  std::printf("%zu poses x %zu joints\n%s", poses, robot.size(), table.str().c_str());
  if (!skipped.empty()) std::printf("not measured: %s\n", skipped.c_str());
  if (write_path.empty()) return 0;

  std::ostringstream out;
  out << "## Reading a large motion in each format (`bench/bench_formats.cpp`)\n\n"
      << "One motion of " << poses << " linear poses of nao-rc's " << robot.size()
      << " joints, written by KME's writer for each format it writes and generated as their tools write them "
         "for the formats KME only reads (bench_formats.cpp: Choregraphe's simplified Python export, a timeline "
         "box at 50 fps, one B-Human keyframe block, a .mof, a pypot move of 50 Hz samples, FC Portugal slots), "
         "read back with `kme::read_motion_file` for nao-rc (a pypot move is reduced to keyframes as it is read, "
         "so it gives fewer poses); the baseline, in the same run, is the same motion as CSV. Each read runs in a child process of its own; peak RSS is the child's "
         "`ru_maxrss` (the motion itself, 100,000 × 22 optional doubles, is about 35 MiB).\n\n"
      << "- date: " << kme::bench::today_utc() << "\n"
      << "- machine: " << std::thread::hardware_concurrency() << " cores (nproc), " << kme::bench::cpu_model()
      << ", load " << kme::bench::load_average() << "\n"
      << "- build: " << kme::bench::compiler() << ", " << kme::bench::build_config() << "\n"
      << "- command: `" << command << "`\n\n"
      << table.str()
      << (skipped.empty() ? "" : "\nNot measured: " + skipped + ".\n");
  return kme::bench::publish_section(argv[0], write_path, kSection, out.str()) ? 0 : 1;
}
