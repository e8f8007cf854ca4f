#include "chiaro/io/oiio_loader.h"

#include "chiaro/core/error.h"

#include <atomic>
#include <cstdlib>
#include <dlfcn.h>
#include <filesystem>
#include <mutex>
#include <string>
#include <vector>

namespace chiaro {

namespace {

namespace fs = std::filesystem;

// The process-wide handle of a library that stays loaded until exit: state of the process
// (as the dynamic loader's own), not of any chiaro object.
std::atomic<const oiio_plugin::Api*> g_api{nullptr};
std::mutex g_loadMutex;

std::vector<std::string> candidates() {
    std::vector<std::string> c;
    if (const char* env = std::getenv("CHIARO_OIIO_PLUGIN"); env && *env) c.emplace_back(env);
    std::error_code ec;
    const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    if (!ec)
        c.push_back((exe.parent_path().parent_path() / "lib/chiaro/libchiaro_oiio.so").string());
#ifdef CHIARO_OIIO_PLUGIN_BUILD
    c.emplace_back(CHIARO_OIIO_PLUGIN_BUILD);
#endif
#ifdef CHIARO_OIIO_PLUGIN_INSTALL
    c.emplace_back(CHIARO_OIIO_PLUGIN_INSTALL);
#endif
    return c;
}

const oiio_plugin::Api* load() {
    std::string tried;
    for (const std::string& path : candidates()) {
        std::error_code ec;
        if (!fs::exists(path, ec)) {
            tried += (tried.empty() ? "" : ", ") + path + " (absent)";
            continue;
        }
        // RTLD_LOCAL: OpenImageIO's 260 libraries stay out of the global symbol scope.
        void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
        if (!handle) {
            tried += (tried.empty() ? "" : ", ") + path + " (" + dlerror() + ")";
            continue;
        }
        using Entry = const oiio_plugin::Api* (*)();
        const auto entry = reinterpret_cast<Entry>(dlsym(handle, "chiaro_oiio_plugin_api"));
        const oiio_plugin::Api* api = entry ? entry() : nullptr;
        if (api && api->version == oiio_plugin::kVersion) return api;
        tried += (tried.empty() ? "" : ", ") + path + " (not this version of chiaro's module)";
        dlclose(handle);
    }
    throw Error("image I/O: cannot load chiaro's OpenImageIO module libchiaro_oiio.so (tried " +
                tried + "); set CHIARO_OIIO_PLUGIN to its path");
}

} // namespace

const oiio_plugin::Api& oiioPlugin() {
    if (const oiio_plugin::Api* api = g_api.load(std::memory_order_acquire)) return *api;
    std::lock_guard lock(g_loadMutex);
    if (!g_api.load(std::memory_order_relaxed)) g_api.store(load(), std::memory_order_release);
    return *g_api.load(std::memory_order_relaxed);
}

bool oiioPluginLoaded() {
    return g_api.load(std::memory_order_acquire) != nullptr;
}

} // namespace chiaro
