// chiaro — command-line tool. Thin: each subcommand is a Command (command.h) that parses
// its options, calls the library and reports. Exit codes: 0 ok, 1 usage, 2 input/output
// error. Every error is one line naming the file or the option.
#include "ao_command.h"
#include "chiaro/core/error.h"
#include "chiaro/core/log.h"
#include "chiaro/core/simd.h"
#include "chiaro/io/atomic_file.h"
#include "compare_command.h"
#include "env_command.h"
#include "flip_command.h"
#include "formats_command.h"
#include "glare_command.h"
#include "info_command.h"
#include "operators_command.h"
#include "prt_command.h"
#include "render_command.h"
#include "shadow_command.h"
#include "tonemap_command.h"
#include "view_command.h"
#include "volume_command.h"

#include <CLI/CLI.hpp>
#include <cstdio>
#include <memory>
#include <vector>

using namespace chiaro;

int main(int argc, char** argv) {
    chiaro::installTemporaryFileCleanup(); // Ctrl-C mid-write leaves no temporary file
    CLI::App app{"chiaro — HDR tone mapping and ambient occlusion toolkit.\n"
                 "Tone-maps HDR images (.hdr .exr .pfm .tif) with the classic operators, "
                 "reports luminance statistics, draws comparison sheets, bakes or renders "
                 "ray-traced ambient occlusion, renders scenes in cd/m² on the GPU, "
                 "prepares HDR environments and skies for image-based lighting, measures HDR "
                 "texel encodings, adds the glare of the human eye and extracts isosurfaces "
                 "of scan and simulation volumes."};
    app.require_subcommand(1);
    app.fallthrough(); // global options (-q) also after the subcommand
    // The version, and which SIMD kernels this CPU runs (core/simd.h): what a bug report needs.
    app.set_version_flag("--version", [] {
        std::string all;
        for (const std::string& t : simdTargets()) all += (all.empty() ? "" : " ") + t;
        return fmt::format("chiaro 0.1.0\nSIMD kernels: {} (this CPU can run: {})", simdTarget(),
                           all);
    });
    bool quiet = false;
    app.add_flag("-q,--quiet", quiet, "Print nothing but errors");

    std::vector<std::unique_ptr<cli::Command>> commands;
    commands.push_back(std::make_unique<cli::InfoCommand>(app));
    commands.push_back(std::make_unique<cli::OperatorsCommand>(app));
    commands.push_back(std::make_unique<cli::TonemapCommand>(app));
    commands.push_back(std::make_unique<cli::CompareCommand>(app));
    commands.push_back(std::make_unique<cli::FlipCommand>(app));
    commands.push_back(std::make_unique<cli::FormatsCommand>(app));
    commands.push_back(std::make_unique<cli::GlareCommand>(app));
    commands.push_back(std::make_unique<cli::AoCommand>(app));
    commands.push_back(std::make_unique<cli::PrtCommand>(app));
    commands.push_back(std::make_unique<cli::RenderCommand>(app));
    commands.push_back(std::make_unique<cli::ShadowCommand>(app));
    commands.push_back(std::make_unique<cli::EnvCommand>(app));
    commands.push_back(std::make_unique<cli::ViewCommand>(app));
    commands.push_back(std::make_unique<cli::VolumeCommand>(app));

    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        if (e.get_exit_code() == 0) return app.exit(e); // --help, --version
        // One line, as every other error (CLI11's own exit() adds a "Run with --help" line).
        std::fprintf(stderr, "chiaro: %s (see --help)\n", e.what());
        return int(ExitCode::Usage);
    }
    const Logger log(quiet ? LogLevel::Quiet : LogLevel::Info);
    for (const auto& command : commands) {
        if (!command->selected()) continue;
        try {
            return command->run(log, quiet);
        } catch (const ParameterError& e) { // the library's name for it -> the user's option
            std::fprintf(stderr, "chiaro: %s %s\n", command->option(e.parameter()).c_str(),
                         e.problem().c_str());
            return int(e.code());
        } catch (const Error& e) {
            std::fprintf(stderr, "chiaro: %s\n", e.what());
            return int(e.code());
        } catch (const std::exception& e) {
            std::fprintf(stderr, "chiaro: %s\n", e.what());
            return int(ExitCode::InputOutput);
        }
    }
    return 0;
}
