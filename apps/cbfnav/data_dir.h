#pragma once

#include <filesystem>
#include <string>

namespace cbfnav::app {

/// Where the app's plot scripts and default configs are: <prefix>/share/cbfnav when it runs
/// installed (found from the running executable's own path, so an installed cbfnav works from any
/// folder), otherwise the source tree it was built from.
std::filesystem::path DataDir();

/// A mission or campaign file as given, or, when no such file exists, the default config of
/// that name under DataDir()/configs (e.g. `--config setting1.yaml` from any folder).
std::string ResolveConfig(const std::string& path);

}  // namespace cbfnav::app
