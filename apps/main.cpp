// tessera: render frames to PNG, dump rasterizer and tessellator output.
#include <csignal>
#include <exception>
#include <iostream>
#include <new>
#include <string>

#include <CLI/CLI.hpp>

#include "apps/assets_command.hpp"
#include "apps/commands.hpp"
#include "apps/interrupt.hpp"
#include "apps/view_command.hpp"

int main(int argc, char** argv) {
    // A file size limit (ulimit -f) then fails a write with EFBIG, reported with the file's name,
    // instead of killing the process.
    std::signal(SIGXFSZ, SIG_IGN);
    CLI::App app{"Tessera: a CPU re-implementation of the Direct3D 11 pipeline"};
    app.require_subcommand(1);
    tessera::apps::add_render_command(app);
    tessera::apps::add_rasterize_command(app);
    tessera::apps::add_tessellate_command(app);
    tessera::apps::add_inspect_command(app);
    tessera::apps::add_assets_command(app);
    tessera::apps::add_view_command(app);
    try {
        // CLI11 would only say that a subcommand is required.
        const auto known = [&](const std::string& name) {
            for (const CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) {
                if (sub->get_name() == name) return true;
            }
            return false;
        };
        if (argc > 1 && argv[1][0] != '-' && !known(argv[1])) {
            std::cerr << "tessera: unknown command '" << argv[1] << "'; see tessera --help\n";
            return 2;
        }
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return app.exit(e);
    } catch (const tessera::apps::Interrupted&) {
        return 130;  // the command has said how far it got
    } catch (const std::bad_alloc& e) {
        // AllocationError says what and how much; a bare bad_alloc at least says what it means.
        const std::string what = e.what();
        std::cerr << "tessera: " << (what == "std::bad_alloc" ? "out of memory (std::bad_alloc)" : what) << "\n";
        return 1;
    } catch (const std::exception& e) {
        std::cerr << "tessera: " << e.what() << "\n";
        return 1;
    }
    return 0;
}
