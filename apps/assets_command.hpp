// `tessera generate-assets`: writes the scene's procedural textures as PNG.
#pragma once

namespace CLI { class App; }

namespace tessera::apps {

/// `tessera generate-assets --out DIR [--seed N]`: writes heightmap.png, normalmap.png,
/// terrain.png and snowflake.png into DIR (created if missing). The default seed gives the
/// committed assets/ files.
void add_assets_command(CLI::App& app);

}  // namespace tessera::apps
