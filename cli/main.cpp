// kme: the command line tool of KME: inspect, check and convert motions, list robots, play motions
// on a kme-server.
#include <iostream>

#include "cli_common.hpp"
#include "commands_body.hpp"
#include "commands_refine.hpp"
#include "commands_robot.hpp"
#include "commands_servo.hpp"
#include "commands_sample.hpp"
#include "commands_sim.hpp"
#include "commands_sim_check.hpp"

#ifndef KME_VERSION
#define KME_VERSION "0.1.0"
#endif

namespace {

// "kme convert" for the subcommand being parsed when an error came up
std::string command_path(const CLI::App& app) {
  std::string path = app.get_name().empty() ? "kme" : app.get_name();
  const CLI::App* at = &app;
  while (!at->get_subcommands().empty()) {
    at = at->get_subcommands().back();
    path += " " + at->get_name();
  }
  return path;
}

std::string one_line(std::string text) {
  for (auto& c : text)
    if (c == '\n' || c == '\r') c = ' ';
  while (!text.empty() && text.back() == ' ') text.pop_back();
  return text;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace kme::cli;
  CLI::App app{"kme - Kouretes Motion Editor: inspect, check and convert robot motions, play them on a robot", "kme"};
  app.set_version_flag("--version", "kme " KME_VERSION, "print the version and exit");
  app.set_help_flag("-h,--help", "print this help and exit");
  app.require_subcommand(0, 1);
  // read by every command (given before or after the command's name)
  app.fallthrough();
  app.add_flag("--literal-times", read_options().literal_times,
               "original-format (.kme) files: play transition times as written, not as the original KME server "
               "did (under 0.2 s as 1 s)");
  app.add_option("--motion", read_options().motion,
                 "a file holding several motions (a ROBOTIS action file's pages ...): the one to read, by name or "
                 "number ('kme info FILE' lists them)")
      ->option_text("NAME|N");
  app.footer(
      "Motion formats: " + kme::motion_file_types() + " ('kme formats' says what each holds).\n"
      "Run 'kme COMMAND --help' for a command's options.\n"
      "Exit status: 0 ok, 1 an input could not be read or an output not written (or the server could\n"
      "not be reached or refused), 2 usage error, 3 'kme check' has findings, 4 'kme play': the motion\n"
      "was stopped or replaced before it completed, 130 'kme play' interrupted by Ctrl-C.");

  std::vector<Command> commands;
  add_file_commands(app, commands);
  add_retarget_command(app, commands);
  add_robot_commands(app, commands);
  add_server_commands(app, commands);
  add_record_command(app, commands);  // kme record: commands_record.cpp
  add_servo_commands(app, commands);
  add_sim_commands(app, commands);
  add_robust_command(app, commands);  // kme robust: commands_robust.cpp
  add_refine_command(app, commands);  // kme refine: commands_refine.cpp
  add_body_commands(app, commands);
  add_model_commands(app, commands);

  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {  // --help, --version
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "kme: " << one_line(e.what()) << " (see '" << command_path(app) << " --help')\n";
    return exit_usage;
  }

  for (const auto& command : commands) {
    if (!command.app->parsed()) continue;
    try {
      return command.run();
    } catch (const Failure& f) {
      return error_exit(f.what(), f.code);
    } catch (const std::exception& e) {
      return error_exit(std::string("internal error: ") + e.what());
    }
  }
  std::cout << app.help();
  std::cerr << "kme: no command given (see 'kme --help')\n";
  return exit_usage;
}
