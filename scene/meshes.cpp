#include "scene/meshes.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

namespace tessera::scene {

Mesh terrain_patches() {
    constexpr int n = terrain_patches_per_side, side = terrain_grid_side;
    Mesh mesh;
    mesh.vertices.reserve(std::size_t(side) * side);
    for (int j = 0; j < side; ++j) {
        for (int i = 0; i < side; ++i) {
            const float x = float(i - n / 2), z = float(j - n / 2);
            mesh.vertices.push_back({{x, 0.0f, z}, {(x + 50.0f) / 100.0f, (z + 50.0f) / 100.0f}, {0.0f, 1.0f, 0.0f}});
        }
    }
    mesh.indices.reserve(std::size_t(n) * n * 4);
    for (int j = 0; j < n; ++j) {
        for (int i = 0; i < n; ++i) {
            const auto c0 = std::uint32_t(j * side + i);  // (x0, z0)
            const auto c3 = std::uint32_t((j + 1) * side + i);  // (x0, z1)
            mesh.indices.insert(mesh.indices.end(), {c0, c0 + 1, c3 + 1, c3});
        }
    }
    return mesh;
}

Mesh sphere() {
    constexpr int slices = sphere_slices, stacks = sphere_stacks, row = slices + 1;
    constexpr double pi = std::numbers::pi;
    Mesh mesh;
    mesh.vertices.reserve(std::size_t(row) * (stacks + 1));
    for (int k = 0; k <= stacks; ++k) {
        const double phi = pi * k / stacks;
        // Exact poles (sin pi is not exactly 0 in floating point).
        const double ring = (k == 0 || k == stacks) ? 0.0 : std::sin(phi);
        const double y = k == 0 ? 1.0 : k == stacks ? -1.0 : std::cos(phi);
        for (int s = 0; s <= slices; ++s) {
            const double theta = 2.0 * pi * (s % slices) / slices;  // the seam repeats s = 0 exactly
            const glm::vec3 p(float(ring * std::cos(theta)), float(y), float(ring * std::sin(theta)));
            mesh.vertices.push_back({p, {float(s) / slices, float(k) / stacks}, p});
        }
    }
    mesh.indices.reserve(std::size_t(slices) * 2 * (stacks - 1) * 3);
    for (int k = 0; k < stacks; ++k) {
        for (int s = 0; s < slices; ++s) {
            const auto a = std::uint32_t(k * row + s), b = a + 1;            // upper ring
            const auto d = std::uint32_t((k + 1) * row + s), c = d + 1;      // lower ring
            // cross(b - a, c - a) points outwards: clockwise seen from outside.
            if (k != 0) mesh.indices.insert(mesh.indices.end(), {a, b, c});
            if (k != stacks - 1) mesh.indices.insert(mesh.indices.end(), {a, c, d});
        }
    }
    return mesh;
}

Mesh cube() {
    struct Face { glm::vec3 normal, up; };
    const Face faces[6] = {
        {{0, 0, -1}, {0, 1, 0}}, {{0, 0, 1}, {0, 1, 0}}, {{-1, 0, 0}, {0, 1, 0}},
        {{1, 0, 0}, {0, 1, 0}},  {{0, 1, 0}, {0, 0, 1}}, {{0, -1, 0}, {0, 0, 1}},
    };
    Mesh mesh;
    for (const Face& f : faces) {
        // Seen from outside (looking along -normal) `right` points right and `up` up on screen.
        const glm::vec3 right = glm::cross(f.normal, f.up);
        const auto base = std::uint32_t(mesh.vertices.size());
        mesh.vertices.push_back({f.normal - right + f.up, {0, 0}, f.normal});  // top-left
        mesh.vertices.push_back({f.normal + right + f.up, {1, 0}, f.normal});  // top-right
        mesh.vertices.push_back({f.normal + right - f.up, {1, 1}, f.normal});  // bottom-right
        mesh.vertices.push_back({f.normal - right - f.up, {0, 1}, f.normal});  // bottom-left
        mesh.indices.insert(mesh.indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
    }
    return mesh;
}

namespace {
void require_size(int width, int height, const char* who) {
    if (width <= 0 || height <= 0)
        throw std::invalid_argument(std::string(who) + ": size " + std::to_string(width) + " x " +
                                    std::to_string(height) + " is not positive");
}
}  // namespace

Mesh fullscreen_quad(int width, int height) {
    require_size(width, height, "fullscreen_quad");
    const float l = -float(width) / 2.0f, r = float(width) / 2.0f;
    const float t = float(height) / 2.0f, b = -float(height) / 2.0f;
    const glm::vec3 n(0.0f, 0.0f, -1.0f);
    Mesh mesh;
    mesh.vertices = {
        {{l, t, 0.0f}, {0.0f, 0.0f}, n},
        {{r, t, 0.0f}, {1.0f, 0.0f}, n},
        {{r, b, 0.0f}, {1.0f, 1.0f}, n},
        {{l, b, 0.0f}, {0.0f, 1.0f}, n},
    };
    mesh.indices = {0, 1, 2, 0, 2, 3};
    return mesh;
}

Mesh fullscreen_triangle(int width, int height) {
    require_size(width, height, "fullscreen_triangle");
    const float l = -float(width) / 2.0f, t = float(height) / 2.0f;
    const glm::vec3 n(0.0f, 0.0f, -1.0f);
    Mesh mesh;
    mesh.vertices = {
        {{l, t, 0.0f}, {0.0f, 0.0f}, n},
        {{l + 2.0f * float(width), t, 0.0f}, {2.0f, 0.0f}, n},
        {{l, t - 2.0f * float(height), 0.0f}, {0.0f, 2.0f}, n},
    };
    mesh.indices = {0, 1, 2};
    return mesh;
}

glm::mat4 orthographic_pixels(int width, int height) {
    require_size(width, height, "orthographic_pixels");
    const float w = float(width) / 2.0f, h = float(height) / 2.0f;
    return glm::ortho(-w, w, -h, h, -1.0f, 1.0f);
}

std::vector<glm::vec3> snow_points(float time) {
    if (!std::isfinite(time))
        throw std::invalid_argument("snow_points: time " + std::to_string(time) + " is not finite");
    std::vector<glm::vec3> points;
    points.reserve(snow_point_count);
    std::uint32_t state = snow_seed;
    auto draw = [&state] {
        state = xorshift32(state);
        return double(state) / 4294967296.0;
    };
    const double period = snow_height;
    for (int i = 0; i < snow_point_count; ++i) {
        const double x = -25.0 + 50.0 * draw();
        const double y0 = period * draw();
        const double z = -25.0 + 50.0 * draw();
        double y = y0 - double(snow_fall_speed) * double(time);
        y -= period * std::floor(y / period);
        float yf = float(y);
        if (!(yf < snow_height)) yf = 0.0f;  // y within half an ulp below 20 wraps to 0
        points.emplace_back(float(x), yf, float(z));
    }
    return points;
}

Mesh snow_mesh(float time) {
    Mesh mesh;
    const std::vector<glm::vec3> points = snow_points(time);
    mesh.vertices.reserve(points.size());
    mesh.indices.reserve(points.size());
    for (std::size_t i = 0; i < points.size(); ++i) {
        mesh.vertices.push_back({points[i], {0.0f, 0.0f}, {0.0f, 1.0f, 0.0f}});
        mesh.indices.push_back(std::uint32_t(i));
    }
    return mesh;
}

}  // namespace tessera::scene
