#include "commands/commands.hpp"

namespace atmo::app {

std::vector<std::unique_ptr<Command>> makeCommands() {
  std::vector<std::unique_ptr<Command>> commands;
  commands.push_back(makeViewCommand());
  commands.push_back(makeRenderCommand());
  commands.push_back(makeInfoCommand());
  commands.push_back(makeMakeIsabelCommand());
  commands.push_back(makeMakeGlobalCommand());
  commands.push_back(makeCacheCommand());
  commands.push_back(makeBenchCommand());
  commands.push_back(makeProbeCommand());
  commands.push_back(makeSectionCommand());
  commands.push_back(makeTraceCommand());
  commands.push_back(makeRecordCommand());
  return commands;
}

}  // namespace atmo::app
