// vantage config: print the default mission file, or check one.

#include <iostream>
#include <memory>

#include "cli/commands.h"
#include "cli/replan_support.h"
#include "io/config_io.h"

namespace vantage::cli {

Command addConfigCommand(CLI::App& app) {
  struct Args {
    bool print_defaults = false;
    std::string check;
  };
  auto args = std::make_shared<Args>();
  CLI::App* sub = app.add_subcommand(
      "config", "Print the default mission file (YAML, commented, units in key names) or check one");
  auto* print = sub->add_flag("--print-defaults", args->print_defaults,
                              "Write the full default mission file to standard output");
  auto* check = sub->add_option("--check", args->check,
                                "Validate a mission file ('-' reads standard input) as plan without --prior "
                                "reads it, every check plan makes on it included (home, flight area, "
                                "start outside the box); exit 0 if "
                                "valid, 2 with file:line and the rule broken, 3 for an unreadable area "
                                "file");
  print->excludes(check);
  sub->callback([sub, print, check] {
    if (print->count() == 0 && check->count() == 0)
      throw CLI::RequiredError("one of --print-defaults or --check");
  });
  sub->footer("Example: vantage config --print-defaults > mission.yaml && vantage config --check mission.yaml");
  return {sub, [args] {
            if (args->print_defaults) {
              // The box and the start commented out: unset, they come from a prior (plan --prior)
              // or a flight area, and stand at these defaults otherwise.
              std::cout << io::configToYaml(mission::Config{}, true,
                                            {"mission.box_min_m", "mission.box_max_m", "mission.start_m"});
              return 0;
            }
            // As plan (without a prior) reads it: the home, the flight area, the operator
            // checks and the survey's start outside the box.
            loadMission(args->check, std::nullopt, "for plan", true);
            std::cout << (args->check == "-" ? std::string("<stdin>") : args->check) << ": ok\n";
            return 0;
          }};
}

}  // namespace vantage::cli
