// `tessera view`: the frame in an SDL2 window with the seed's controls and a Dear ImGui panel
// drawn by Tessera's own pipeline.
#pragma once

namespace CLI { class App; }

namespace tessera::apps {

/// `tessera view [--width W --height H --camera x,y,z,yaw,pitch --threads N --no-dof
/// --wireframe --no-gui --time T --freeze-time --dt S --frames N --screenshot FILE.png
/// --keys SCRIPT --print-pose]`. Without a display it fails with a message that suggests
/// `tessera render` or `xvfb-run -a tessera view`.
void add_view_command(CLI::App& app);

}  // namespace tessera::apps
