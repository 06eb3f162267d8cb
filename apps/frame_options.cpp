#include "apps/frame_options.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include <CLI/CLI.hpp>

#include "apps/validators.hpp"
#include "raster/surface.hpp"
#include "scene/camera.hpp"

namespace tessera::apps {

scene::FrameSettings FrameOptions::settings() const {
    scene::FrameSettings s;
    s.width = width;
    s.height = height;
    if (!camera.empty()) {
        try {
            s.camera = scene::camera_from_pose(camera);
        } catch (const std::invalid_argument& e) {
            throw std::invalid_argument(std::string("--camera: ") + e.what());
        }
    }
    if (!std::isfinite(time)) throw std::invalid_argument("--time " + std::to_string(time) + " is not finite");
    s.time = time;
    s.depth_of_field = !no_dof;
    s.wireframe = wireframe;
    s.pcf = pcf;
    s.shadows = !no_shadows;
    s.tangent_rule = tangent_frame == "seed" ? shaders::TangentRule::Seed : shaders::TangentRule::Plane;
    s.terrain_light = terrain_light == "point" ? scene::TerrainLight::Point : scene::TerrainLight::Directional;
    s.validate();
    return s;
}

void add_frame_options(CLI::App& command, FrameOptions& options) {
    const auto size = whole_number_in(1, raster::max_surface_dimension);
    command.add_option("--width", options.width, "Frame width in pixels (1..16384)")->check(size)->capture_default_str();
    command.add_option("--height", options.height, "Frame height in pixels (1..16384)")->check(size)->capture_default_str();
    std::ostringstream default_pose;
    default_pose << scene::default_camera_position.x << ',' << scene::default_camera_position.y << ','
                 << scene::default_camera_position.z << ',' << scene::default_camera_yaw_deg << ','
                 << scene::default_camera_pitch_deg;
    command.add_option("--camera", options.camera,
                       "Camera pose x,y,z,yaw_deg,pitch_deg, pitch within +-89 (default " + default_pose.str() + ")");
    command.add_option("--time", options.time, "Snow time in seconds (finite)")
        ->check(number_in(-1.0e30, 1.0e30))
        ->capture_default_str();
    command.add_option("--threads", options.threads, "Worker threads, 1..256 (default: all cores)")
        ->check(whole_number_in(1, 256));
    command
        .add_option("--lanes", options.lanes,
                    "SIMD lanes of the vertex, hull, domain, geometry and pixel stages: native (16 with AVX-512, 8 with AVX2, "
                    "else 4), or 1, 4, 8, 16; "
                    "the frame's bytes are the same for every choice")
        ->check(CLI::IsMember({"native", "1", "4", "8", "16"}))
        ->capture_default_str();
    command.add_flag("--no-dof", options.no_dof, "No depth of field: skips the depth and blur passes");
    command.add_flag("--wireframe", options.wireframe, "Draw the terrain's triangles as lines");
    command.add_flag("--pcf", options.pcf, "2 x 2 percentage-closer filtering of the shadow map");
    command.add_flag("--no-shadows", options.no_shadows, "No shadow pass: everything lit");
    command
        .add_option("--tangent-frame", options.tangent_frame,
                    "The terrain's frame for the normal map: plane (the frame the map is encoded in) or seed "
                    "(the seed's face frame, faceted lighting)")
        ->check(CLI::IsMember({"plane", "seed"}))
        ->capture_default_str();
    command
        .add_option("--terrain-light", options.terrain_light,
                    "The terrain's light: directional (light 0, shadowed) or point (light 1 at 0,6,0)")
        ->check(CLI::IsMember({"directional", "point"}))
        ->capture_default_str();
}

}  // namespace tessera::apps
