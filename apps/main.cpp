// tessera: render frames to PNG, dump rasterizer and tessellator output.
#include <exception>
#include <iostream>

#include <CLI/CLI.hpp>

#include "apps/assets_command.hpp"
#include "apps/commands.hpp"

int main(int argc, char** argv) {
    CLI::App app{"Tessera: a CPU re-implementation of the Direct3D 11 pipeline"};
    app.require_subcommand(1);
    tessera::apps::add_render_command(app);
    tessera::apps::add_rasterize_command(app);
    // tessellate: wired when apps/tessellate_command.cpp lands
    tessera::apps::add_assets_command(app);
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return app.exit(e);
    } catch (const std::exception& e) {
        std::cerr << "tessera: " << e.what() << "\n";
        return 1;
    }
    return 0;
}
