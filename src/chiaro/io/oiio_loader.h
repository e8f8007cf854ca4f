#pragma once
// Loads libchiaro_oiio.so (oiio_plugin.h: why) on first use and returns its table. Where
// it looks, in order: $CHIARO_OIIO_PLUGIN; beside the executable's install prefix
// (<prefix>/bin/.. /lib/chiaro/); the build tree that compiled this library; the install
// prefix it was configured for. Throws Error naming what it tried when none loads.
#include "chiaro/io/oiio_plugin.h"

namespace chiaro {

/// The module's functions; loaded once per process (thread-safe), then kept.
const oiio_plugin::Api& oiioPlugin();

/// Whether the module has been loaded by this process (tests: a PFM round trip must not).
bool oiioPluginLoaded();

} // namespace chiaro
