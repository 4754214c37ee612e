// cbfnav: the drone app. `cbfnav fly --config configs/setting1.yaml --backend analytic` flies the
// paper's mission in simulation and writes its trajectory, summary and figures.
#include <CLI/CLI.hpp>

#include "fly_command.h"
#include "montecarlo_command.h"
#include "reach_command.h"

int main(int argc, char** argv) {
  CLI::App app{"cbfnav: CBF-adaptive visual navigation of a UAV between two ground robots"};
  app.require_subcommand(1);
  cbfnav::app::FlyCommand fly;
  cbfnav::app::AddFlyCommand(&app, &fly);
  cbfnav::app::MonteCarloCommand montecarlo;
  cbfnav::app::AddMonteCarloCommand(&app, &montecarlo);
  cbfnav::app::ReachCommand reach;
  cbfnav::app::AddReachCommand(&app, &reach);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  if (app.got_subcommand("fly")) return cbfnav::app::RunFly(fly);
  if (app.got_subcommand("montecarlo")) return cbfnav::app::RunMonteCarlo(app, montecarlo);
  if (app.got_subcommand("reach")) return cbfnav::app::RunReach(reach);
  return 2;
}
