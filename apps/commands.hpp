// The subcommands of the `tessera` command, one file each.
#pragma once

namespace CLI { class App; }

namespace tessera::apps {

/// `tessera render`: renders a frame to PNG.
void add_render_command(CLI::App& app);
/// `tessera rasterize FILE.json`: per-triangle coverage and interpolated values as JSON.
void add_rasterize_command(CLI::App& app);
/// `tessera tessellate`: the fixed-function tessellator's output for one patch.
void add_tessellate_command(CLI::App& app);
/// `tessera inspect --pixel X,Y`: the pixel history of one pixel of the frame.
void add_inspect_command(CLI::App& app);

}  // namespace tessera::apps
