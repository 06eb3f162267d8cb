// The frame: the six passes of docs/scene.md in order, each named and timed. What `tessera render`
// and `tessera view` draw.
//
//   1 "shadow"          terrain (DepthShader, light 0's matrices, tessellation factors from the
//                       viewer's camera, culled against the light's frustum) and the sphere and
//                       cube (DepthBlurShader) into the 2048 x 2048 D32 shadow map
//   2 "depth"           terrain (DepthShader), objects (DepthBlurShader), snow billboards
//                       (GeometryDepthShader, alpha-clipped): z / w into an R32_FLOAT texture
//                       cleared to 1.0, depth-tested against a D32 buffer
//   3 "scene"           terrain (TessellationQuadShader: normal map, light 0, shadows), sphere
//                       (LightShader, both lights, specular), cube (ShadowShader), snow
//                       (GeometryShader) into an RGBA32F texture cleared to docs/scene.md's colour
//   4 "horizontal blur" HorizontalBlurShader on the full-screen triangle (the seed's quad as one
//                       triangle: no diagonal splits quads), into a second RGBA32F
//   5 "vertical blur"   VerticalBlurShader, into a third
//   6 "back buffer"     TextureShader on the full-screen triangle into the R8G8B8A8_UNORM back buffer
//
// Depth of field off skips 2, 4 and 5 (pass 6 then shows the scene texture); shadows off skips
// 1 (nothing bound as the shadow map: everything lit). Skipped passes are not listed in the
// stats. Back faces are culled for the terrain and the objects in every pass, nothing for the
// snow and the quad. Wireframe draws the terrain's triangles as lines in the scene pass only.
#pragma once

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "pipeline/pipeline.hpp"
#include "pipeline/texture.hpp"
#include "raster/surface.hpp"
#include "scene/assets.hpp"
#include "scene/camera.hpp"
#include "scene/meshes.hpp"
#include "shaders_cpp/tessellation_quad_shader.hpp"

/// The snowfield of docs/scene.md: its assets, meshes, camera and lights, and the frame's six passes
/// (FrameRenderer), which `tessera render` and `tessera view` draw.
namespace tessera::scene {

struct FrameCapture;

/// Which light the terrain's pixel stage uses.
enum class TerrainLight : std::uint8_t {
    Directional,  ///< light 0, with its shadow map (the canonical frame)
    Point,        ///< light 1, the point light at (0, 6, 0), with its range and attenuation (no shadows)
};

/// Everything a frame depends on besides the assets; the defaults are the canonical frame
/// (docs/scene.md).
struct FrameSettings {
    int width = 1280;             ///< pixels, of every frame-sized target
    int height = 720;             ///< pixels
    Camera camera{};              ///< the viewer's camera (also the tessellation's distance)
    float time = 0.0f;            ///< seconds; the snow falls with it
    bool depth_of_field = true;   ///< passes 2, 4 and 5
    bool wireframe = false;       ///< the terrain's triangles as lines
    bool shadows = true;          ///< pass 1 and the shadow test
    bool pcf = false;             ///< 2 x 2 percentage-closer filtering of the shadow map
    float tessellation_distance = 10.0f;  ///< world units from the camera to an edge or centre
    float near_factor = 16.0f;    ///< tessellation factor closer than the distance
    float far_factor = 2.0f;      ///< tessellation factor at or beyond it
    /// The terrain's frame for the normal map: the plane's (right), or the seed's (faceted).
    shaders::TangentRule tangent_rule = shaders::TangentRule::Plane;
    TerrainLight terrain_light = TerrainLight::Directional;  ///< the light on the terrain

    /// The same frame: every member compares equal.
    bool operator==(const FrameSettings&) const = default;

    /// Throws std::invalid_argument naming the bad value: a width or height outside
    /// 1 .. raster::max_surface_dimension, a non-finite time, a negative or NaN tessellation
    /// distance, a factor outside [1, 64].
    void validate() const;
};

/// What one pass of a frame did and how long it took.
struct PassStats {
    std::string name;               ///< "shadow", "depth", "scene", "horizontal blur", ...
    double milliseconds = 0.0;      ///< wall-clock time of the pass
    pipeline::DrawStats draws;      ///< the sum of the pass's draws
    std::uint64_t patches = 0;      ///< terrain patches submitted (draws.patches_culled of them culled)

    /// Terrain patches that reached the tessellator's output (submitted minus culled).
    std::uint64_t patches_drawn() const { return patches - draws.patches_culled; }
};

/// The passes of one frame, for --stats and the viewer's panel.
struct FrameStats {
    std::vector<PassStats> passes;  ///< in order; reuse one FrameStats to render without allocating
    double total_milliseconds() const;   ///< the sum of the passes' times
    pipeline::DrawStats total() const;   ///< the sum of the passes' draw counts
    /// The pass of that name, or nullptr.
    const PassStats* find(const std::string& name) const;
};

/// Renders frames; keeps its textures, render targets and the renderer's arenas between frames,
/// so that a steady state (same size, same settings) allocates nothing.
class FrameRenderer {
public:
    /// threads: the renderer's worker count (0: the hardware's concurrency). assets_dir: the
    /// four PNGs to load (load_assets: errors name the file); empty means default_assets().
    /// lanes: the pixel stage's SIMD lanes (pipeline::RendererOptions::lanes; 0 native, 1 one
    /// lane), which never change the frame's bytes.
    explicit FrameRenderer(int threads = 0, const std::filesystem::path& assets_dir = {}, int lanes = 0);
    /// With assets already in memory.
    FrameRenderer(int threads, const Assets& assets, int lanes = 0);

    /// Renders one frame and returns the back buffer (R8G8B8A8_UNORM, width x height). Throws
    /// std::invalid_argument naming a bad setting before any work starts.
    const raster::Surface& render(const FrameSettings& settings, FrameStats* stats = nullptr);

    /// The renderer every pass of the frame draws with (the shadow map included).
    pipeline::Renderer& renderer() { return renderer_; }

    /// Pixel history: while set, render() records every pass's fragments at the capture's pixel
    /// (scene/pixel_history.hpp); null stops it.
    void set_capture(FrameCapture* capture) { capture_ = capture; }
    /// The scene pass's terrain shader for these settings (validated), with its constants.
    shaders::TessellationQuadShader terrain_shader(const FrameSettings& settings) const;
    /// The terrain's patches, as every pass draws them.
    const Mesh& terrain_mesh() const { return terrain_; }

    // The intermediate targets of the last frame, for tests and debugging views.
    const raster::Surface& shadow_map() const { return shadow_map_; }        ///< D32, 2048 x 2048
    const raster::Surface& depth_texture() const { return depth_texture_; }  ///< R32F z / w, pass 2
    const raster::Surface& scene_texture() const { return scene_texture_; }  ///< RGBA32F, pass 3
    const raster::Surface& back_buffer() const { return back_buffer_; }      ///< R8G8B8A8_UNORM, pass 6
    const raster::Surface& depth_buffer() const { return depth_buffer_; }    ///< D32, passes 2 and 3
    const raster::Surface& horizontal_blur() const { return blur_h_; }      ///< RGBA32F, pass 4
    const raster::Surface& vertical_blur() const { return blur_v_; }        ///< RGBA32F, pass 5

    /// The snow points a frame at `time` draws (recomputed in place when the time changes;
    /// equal to snow_mesh(time).vertices). Throws std::invalid_argument for a non-finite time.
    std::span<const MeshVertex> snow_at(float time);

    glm::vec3 sphere_centre() const { return sphere_centre_; }  ///< on the loaded heightmap (scene::sphere_centre)
    glm::vec3 cube_centre() const { return cube_centre_; }      ///< on the loaded heightmap (scene::cube_centre)

private:
    struct Shaders;  ///< every shader of one frame with its constants (frame.cpp)
    struct States;   ///< the fixed-function states of one frame's draws (frame.cpp)

    /// The frame's shaders for these settings, validated; throws before any pass runs.
    Shaders shaders_for(const FrameSettings& settings) const;
    void resize(int width, int height);
    void update_snow(float time);

    // The six passes, in the order render() runs them.
    void shadow_pass(const Shaders& shaders, FrameStats* stats);
    void depth_pass(const Shaders& shaders, const States& states, FrameStats* stats);
    void scene_pass(const Shaders& shaders, const States& states, bool wireframe, FrameStats* stats);
    void horizontal_blur_pass(const Shaders& shaders, const States& states, FrameStats* stats);
    void vertical_blur_pass(const Shaders& shaders, const States& states, FrameStats* stats);
    void back_buffer_pass(const Shaders& shaders, const States& states, bool depth_of_field, FrameStats* stats);

    /// Passes 2 and 3: the terrain, sphere, cube and snow from the camera into `colour`.
    template <class Terrain, class Sphere, class Cube, class Snow>
    PassStats draw_view(const Terrain& terrain, const Sphere& sphere, const Cube& cube, const Snow& snow,
                        const States& states, raster::Surface& colour, const glm::vec4& clear, bool wireframe);
    /// Passes 4 to 6: the full-screen triangle into one colour target.
    template <class Shader>
    PassStats draw_full_screen(const Shader& shader, const States& states, raster::Surface& target);

    pipeline::Renderer renderer_;
    FrameCapture* capture_ = nullptr;
    pipeline::Texture2D heightmap_, normal_map_, terrain_texture_, snowflake_, white_;
    Mesh terrain_, sphere_, cube_, full_screen_;
    glm::vec3 sphere_centre_{0.0f}, cube_centre_{0.0f};

    /// The snow's time-0 state: x and z, and y0 in double, as snow_points() computes them.
    struct SnowSeed {
        float x, z;
        double y0;
    };
    std::vector<SnowSeed> snow_seeds_;
    std::vector<MeshVertex> snow_;  ///< the points at snow_time_
    float snow_time_ = 0.0f;
    bool snow_valid_ = false;

    int width_ = 0, height_ = 0;
    raster::Surface shadow_map_, depth_buffer_, depth_texture_, scene_texture_, blur_h_, blur_v_, back_buffer_;
};

/// The assets an empty assets directory means: the committed assets/ PNGs of the source tree
/// this was built from (its path is compiled in), loaded with load_assets; where that folder is
/// gone (the binary moved to another machine), generate_assets(), which the test "the committed
/// assets/ PNGs are what generate_assets() makes" keeps byte-identical to them.
Assets default_assets();
/// The compiled-in source tree's assets/ folder (it may not exist at run time).
std::filesystem::path source_assets_dir();

}  // namespace tessera::scene
