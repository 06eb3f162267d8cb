// Hostile and careless input (issue 14): every bad input gets a clear error, nothing is lost,
// nothing is wrong in silence.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include <fcntl.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "cli_harness.hpp"
#include "png_bytes.hpp"
#include "raster/fixed_point.hpp"
#include "raster/primitive_setup.hpp"
#include "raster_harness.hpp"
#include "scene/assets.hpp"
#include "scene/png_io.hpp"

using namespace tessera;
using nlohmann::json;

namespace {

/// Writes `text` to dir/name and returns the path.
std::filesystem::path write_text(const std::filesystem::path& dir, const std::string& name, const std::string& text) {
    const auto file = dir / name;
    std::ofstream(file) << text;
    return file;
}

}  // namespace

TEST_CASE("Snapping clamps to the fixed-point range as float-to-fixed does (D3D11 3.2.4.1)", "[hostile][fixed]") {
    CHECK(raster::snap_to_fixed(1.5f) == 384);
    CHECK(raster::snap_to_fixed(1e7f) == raster::fixed_max);
    CHECK(raster::snap_to_fixed(-1e7f) == raster::fixed_min);
    CHECK(raster::snap_to_fixed(std::numeric_limits<float>::infinity()) == raster::fixed_max);
    CHECK(raster::snap_to_fixed(-std::numeric_limits<float>::infinity()) == raster::fixed_min);
    CHECK(raster::snap_to_fixed(std::numeric_limits<float>::quiet_NaN()) == 0);
    CHECK(raster::fixed_max == (std::int64_t(1) << 24) - 1);
    CHECK(raster::fixed_min == -(std::int64_t(1) << 24));
}

TEST_CASE("A screen-space triangle far beyond the fixed-point range covers the whole target, no overflow",
          "[hostile][fixed]") {
    // Before: snapped_area2 overflowed 64 bits (UBSan) and Release covered no pixel.
    const std::vector<glm::vec2> big = {{-1e7f, -1e7f}, {1e7f, -1e7f}, {0.0f, 1e7f}};
    const test::Coverage c = test::cover_screen(4, 4, big);
    CHECK(c.total() == 16);
    CHECK(c.max() == 1);
    const raster::ScreenVertex v0{-1e7f, -1e7f, 0.5f, 1.0f}, v1{1e7f, -1e7f, 0.5f, 1.0f}, v2{0.0f, 1e7f, 0.5f, 1.0f};
    // Clamped to (-65536, -65536), (65536 - 1/256, -65536), (0, 65536 - 1/256): clockwise on screen.
    CHECK(raster::snapped_area2(v0, v1, v2) == (raster::fixed_max - raster::fixed_min) * (raster::fixed_max - raster::fixed_min));
}

TEST_CASE("Clip-space triangles at the float extremes stay in range through the guard band", "[hostile][fixed]") {
    pipeline::PipelineState state = test::counting_state(4, 4, pipeline::Topology::TriangleList);
    // Within +-FLT_MAX / 16, clipping must not make infinities or NaN (functional spec 15.16.1).
    const float spec = 3.4e34f;
    const std::vector<glm::vec4> huge = {{-spec, -spec, 0.5f, 1.0f}, {spec, -spec, 0.5f, 1.0f}, {0.0f, spec, 0.5f, 1.0f}};
    CHECK(test::cover_clip(4, 4, huge, state).total() == 16);
    // Beyond it the clipper's float arithmetic may overflow; the triangle may be dropped, but
    // nothing may be snapped from infinity or NaN.
    const float big = 3e38f;
    const std::vector<glm::vec4> beyond = {{-big, -big, 0.5f, 1.0f}, {big, -big, 0.5f, 1.0f}, {0.0f, big, 0.5f, 1.0f}};
    CHECK(test::cover_clip(4, 4, beyond, state).max() <= 1);
    // A w near the float limit: the guard band's planes overflow to infinity in float, a clipped
    // vertex becomes NaN, and the primitive must be dropped, not snapped from NaN.
    const std::vector<glm::vec4> far = {{-big, -big, 0.5f, 1.0f}, {big, -big, 0.5f, big}, {0.0f, big, 0.5f, 1.0f}};
    CHECK(test::cover_clip(4, 4, far, state).max() <= 1);
    // A viewport of subnormal width: its guard band is infinite.
    state.viewport.width = 1e-40f;
    const test::Coverage tiny = test::cover_clip(4, 4, huge, state);
    CHECK(tiny.total() <= 16);
}

TEST_CASE("tessera rasterize rejects screen-space input beyond the fixed-point range, naming case and triangle",
          "[hostile][fixed][cli]") {
    const auto dir = test::temp_dir("hostile-fixed");
    const auto file = write_text(dir, "big.json",
                                 R"({"cases":[{"id":"s","width":4,"height":4,"triangles":[{"v":[[0,0,0.5,1],[1,0,0.5,1],[0,1,0.5,1]]},)"
                                 R"({"v":[[-1e7,-1e7,0.5,1],[1e7,-1e7,0.5,1],[0,1e7,0.5,1]]}]}]})");
    const auto r = test::run_tessera("rasterize '" + file.string() + "'");
    INFO(r.output);
    CHECK(r.exit_code == 1);
    CHECK(r.output ==
          "tessera: case 's': field 'triangles[1].v': vertex 0: x = -1e+07 is outside the rasterizer's "
          "fixed-point range [-65536, 65535.99609375] pixels\n");
}

namespace {

/// Runs tessera with stdout to /dev/null and returns its peak resident memory in KiB (or -1 when
/// it did not exit with 0), measured for that one process. Not as a child of this process: a
/// forked child's peak counts the pages it shares with this one until its exec, which is all of
/// the test binary's memory (hundreds of MB when every test runs in one process). So a shell
/// started here starts tessera in the background and exits; tessera, a fork of that small shell,
/// is handed to this process (a subreaper), which collects its usage.
long peak_rss_kib(const std::vector<std::string>& args) {
    std::string command = "\"$0\"";
    for (std::size_t i = 1; i <= args.size(); ++i) command += " \"$" + std::to_string(i) + "\"";
    command += " >/dev/null </dev/null & echo $!";
    std::vector<std::string> words = {"/bin/sh", "-c", command, TESSERA_BINARY};
    words.insert(words.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (std::string& w : words) argv.push_back(w.data());
    argv.push_back(nullptr);
    int pipe_fds[2];
    if (::pipe(pipe_fds) != 0) return -1;
    const auto close_pipe = [&] {
        ::close(pipe_fds[0]);
        ::close(pipe_fds[1]);
    };
    if (::prctl(PR_SET_CHILD_SUBREAPER, 1) != 0) {
        close_pipe();
        return -1;
    }
    const pid_t shell = ::fork();
    if (shell < 0) {  // no child to wait for: waitpid below would take any child of this process
        close_pipe();
        ::prctl(PR_SET_CHILD_SUBREAPER, 0);
        return -1;
    }
    if (shell == 0) {
        ::dup2(pipe_fds[1], 1);
        ::close(pipe_fds[0]);
        ::close(pipe_fds[1]);
        ::execv(argv[0], argv.data());
        ::_exit(127);
    }
    ::close(pipe_fds[1]);
    std::string pid_text;
    char c = 0;
    while (::read(pipe_fds[0], &c, 1) == 1) pid_text += c;
    ::close(pipe_fds[0]);
    int status = 0;
    // Once the shell is reaped, tessera is this process's child.
    const bool shell_ok = ::waitpid(shell, &status, 0) == shell && WIFEXITED(status) && WEXITSTATUS(status) == 0;
    const pid_t tessera = shell_ok ? pid_t(std::atol(pid_text.c_str())) : 0;
    struct rusage usage {};
    const bool ok = tessera > 0 && ::wait4(tessera, &status, 0, &usage) == tessera && WIFEXITED(status) &&
                    WEXITSTATUS(status) == 0;
    ::prctl(PR_SET_CHILD_SUBREAPER, 0);
    return ok ? usage.ru_maxrss : -1;
}

}  // namespace

TEST_CASE("tessera rasterize streams: its memory is bounded by the target, not by the output", "[hostile][memory][cli]") {
    // 4 triangles covering all of 256 x 256 with 2 attributes: 262,144 samples, 18 MB of JSON.
    // Before: 480 MB resident in Release (the whole output as one JSON document; 2.3 GB for 8).
    const auto dir = test::temp_dir("hostile-memory");
    json triangles = json::array();
    for (int i = 0; i < 4; ++i) {
        triangles.push_back({{"v", {{-10, -10, 0.5, 1}, {600, -10, 0.5, 1}, {-10, 600, 0.5, 1}}},
                             {"attributes", {{1, 2}, {3, 4}, {5, 6}}}});
    }
    const auto file = write_text(dir, "big.json", json{{"cases", {{{"id", "big"}, {"width", 256}, {"height", 256}, {"triangles", triangles}}}}}.dump());
    const long kib = peak_rss_kib({"rasterize", file.string()});
    INFO("peak resident memory " << kib << " KiB");
    REQUIRE(kib > 0);
    CHECK(kib < 200 * 1024);
}

TEST_CASE("tessera rasterize output is valid JSON with the same samples when streamed", "[hostile][memory][cli]") {
    const auto dir = test::temp_dir("hostile-stream");
    const auto file = write_text(dir, "two.json",
                                 R"({"cases":[{"id":"a","width":4,"height":2,"triangles":[{"v":[[0,0,0.5,1],[4,0,0.5,1],[0,2,0.5,1]],"attributes":[[0.1],[1],[2]]}]},)"
                                 R"({"id":"b","width":2,"height":2,"triangles":[{"v":[[0,0,0.25,2],[2,0,0.25,2],[0,2,0.25,2]]},{"v":[[2,0,0,1],[2,2,0,1],[0,2,0,1]]}]}]})");
    const auto r = test::run_tessera("rasterize '" + file.string() + "'");
    REQUIRE(r.exit_code == 0);
    // The same values as the old whole-document output, each the shortest text of its float.
    CHECK(r.output ==
          R"({"cases":[{"id":"a","samples":[{"a":[0.6875],"p":[0,0],"t":0,"w":1,"z":0.5},{"a":[0.91249996],"p":[1,0],"t":0,"w":1,"z":0.5},)"
          R"({"a":[1.1375],"p":[2,0],"t":0,"w":1,"z":0.5},{"a":[1.6374999],"p":[0,1],"t":0,"w":1,"z":0.5}],"triangles":[[[0,0],[1,0],[2,0],[0,1]]]},)"
          R"({"id":"b","samples":[{"a":[],"p":[0,0],"t":0,"w":2,"z":0.25},{"a":[],"p":[1,0],"t":1,"w":1,"z":0},)"
          R"({"a":[],"p":[0,1],"t":1,"w":1,"z":0},{"a":[],"p":[1,1],"t":1,"w":1,"z":0}],"triangles":[[[0,0]],[[1,0],[0,1],[1,1]]]}]})"
          "\n");
}

namespace {

/// The names in a folder, sorted: to see that no temporary file was left behind.
std::vector<std::string> names_in(const std::filesystem::path& dir) {
    std::vector<std::string> names;
    for (const auto& e : std::filesystem::directory_iterator(dir)) names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
}

}  // namespace

TEST_CASE("A failed write leaves the good file as it was", "[hostile][atomic][cli]") {
    const auto dir = test::temp_dir("hostile-atomic");
    const auto good = dir / "good.png";
    scene::save_png(good, scene::Image8{2, 1, 3, {1, 2, 3, 4, 5, 6}});
    const std::vector<std::uint8_t> before = test::read_bytes(good);
    // A 2 KiB file size limit (sh counts 512-byte blocks): the 64 x 36 frame, about 4.5 KB, does
    // not fit. Before: good.png truncated to 2 KiB.
    const auto r = test::run_shell("(ulimit -f 4; " + test::tessera_command() +
                                   " render --width 64 --height 36 --no-shadows --no-dof --out '" + good.string() + "') 2>&1");
    CHECK(r.exit_code == 1);
    CHECK(r.output == "tessera: cannot write '" + good.string() + "': File too large\n");
    CHECK(test::read_bytes(good) == before);
    CHECK(names_in(dir) == std::vector<std::string>{"good.png"});
}

TEST_CASE("Write errors say the system's reason", "[hostile][atomic]") {
    const auto dir = test::temp_dir("hostile-reasons");
    const scene::Image8 image{2, 2, 1, {0, 1, 2, 3}};
    std::filesystem::create_directories(dir / "folder.png");
    CHECK_THROWS_WITH(scene::save_png(dir / "folder.png", image),
                      "cannot write '" + (dir / "folder.png").string() + "': Is a directory");
    CHECK_THROWS_WITH(scene::save_png(dir / "missing" / "a.png", image),
                      "cannot write '" + (dir / "missing" / "a.png").string() + "': No such file or directory");
    CHECK(names_in(dir) == std::vector<std::string>{"folder.png"});
}

TEST_CASE("save_assets replaces all four files or none", "[hostile][atomic]") {
    const auto dir = test::temp_dir("hostile-assets");
    const scene::Assets first = scene::generate_assets(1);
    scene::save_assets(first, dir);
    const std::vector<std::uint8_t> heightmap = test::read_bytes(dir / "heightmap.png");
    // The second file cannot be replaced (a folder of that name): the first must stay as it was.
    // Before: heightmap.png of seed 2 beside the old normal map.
    std::filesystem::remove(dir / "normalmap.png");
    std::filesystem::create_directories(dir / "normalmap.png");
    CHECK_THROWS_WITH(scene::save_assets(scene::generate_assets(2), dir),
                      "cannot write '" + (dir / "normalmap.png").string() + "': Is a directory");
    CHECK(test::read_bytes(dir / "heightmap.png") == heightmap);
    CHECK(names_in(dir) == std::vector<std::string>{"heightmap.png", "normalmap.png", "snowflake.png", "terrain.png"});
}

TEST_CASE("generate-assets under a size limit keeps the old four files", "[hostile][atomic][cli]") {
    const auto dir = test::temp_dir("hostile-generate");
    REQUIRE(test::run_tessera("generate-assets --seed 1 --out '" + dir.string() + "' > /dev/null").exit_code == 0);
    std::vector<std::vector<std::uint8_t>> before;
    for (const char* name : {"heightmap.png", "normalmap.png", "snowflake.png", "terrain.png"}) before.push_back(test::read_bytes(dir / name));
    // 64 KiB: the snowflake fits, the others do not. Before: a truncated heightmap.png.
    const auto r = test::run_shell("(ulimit -f 64; " + test::tessera_command() + " generate-assets --seed 2 --out '" +
                                   dir.string() + "') 2>&1");
    CHECK(r.exit_code == 1);
    CHECK(r.output == "tessera: cannot write '" + (dir / "heightmap.png").string() + "': File too large\n");
    int k = 0;
    for (const char* name : {"heightmap.png", "normalmap.png", "snowflake.png", "terrain.png"}) {
        INFO(name);
        CHECK(test::read_bytes(dir / name) == before[std::size_t(k++)]);
    }
    CHECK(names_in(dir).size() == 4);
}

TEST_CASE("Camera paths and poses are checked for every frame before the first is written", "[hostile][path][cli]") {
    const auto dir = test::temp_dir("hostile-path");
    struct Case {
        std::string poses, says;
    };
    for (const Case& c : {Case{R"([{"t":0,"camera":[-3e38,6,-10,0,0]},{"t":1,"camera":[3e38,6,-10,0,0]}])",
                               "camera path: pose 1: x changes from -3e+38 to 3e+38, a step beyond the range of a float"},
                          Case{R"([{"t":-3e38,"camera":[0,6,-10,0,0]},{"t":0,"camera":[0,6,-10,0,0]},{"t":3e38,"camera":[0,6,-10,0,0]}])",
                               "camera path: the time from the first pose (-3e+38) to the last (3e+38) is beyond the range of a float"},
                          Case{R"([{"t":0,"camera":[0,6,-10,0,0]},{"t":1,"camera":[3e38,3e38,3e38,45,0]}])",
                               "camera path: frame 1 of 3 (t = 0.5): camera at (1.5e+38, 1.5e+38, 1.5e+38): its view matrix has a "
                               "non-finite entry; the position is too far from the origin"}}) {
        const auto path = write_text(dir, "path.json", R"({"poses":)" + c.poses + "}");
        const auto r = test::run_tessera("render --width 16 --height 16 --frames 3 --path '" + path.string() + "' --out '" +
                                         (dir / "f.png").string() + "'");
        INFO(r.output);
        CHECK(r.exit_code == 1);
        CHECK(r.output.rfind("tessera: ", 0) == 0);  // first on its line: no progress bar was started
        CHECK(r.output.find(c.says) != std::string::npos);
        CHECK(names_in(dir) == std::vector<std::string>{"path.json"});
    }
    const auto r = test::run_tessera("render --width 16 --height 16 --camera 3e38,3e38,3e38,45,0 --out '" + (dir / "c.png").string() + "'");
    CHECK(r.exit_code == 1);
    CHECK(r.output == "tessera: camera at (3e+38, 3e+38, 3e+38): its view matrix has a non-finite entry; the position is "
                      "too far from the origin\n");
    const auto yaw = test::run_tessera("render --width 16 --height 16 --camera 0,6,-10,3e38,0 --out '" + (dir / "c.png").string() + "'");
    // render and view share their frame options, whose errors name the flag.
    CHECK(yaw.output == "tessera: --camera: camera pose '0,6,-10,3e38,0': yaw_deg = 3e+38 is too large: in radians it is beyond the "
                        "range of a float\n");
}

TEST_CASE("An error during a path render goes on a line of its own", "[hostile][path][cli]") {
    const auto dir = test::temp_dir("hostile-path-error");
    const auto path = write_text(dir, "path.json", R"({"poses":[{"t":0,"camera":[0,6,-10,0,-15]},{"t":1,"camera":[1,6,-10,0,-15]}]})");
    std::filesystem::create_directories(dir / "f_0001.png");  // frame 1 cannot be written
    const auto r = test::run_tessera("render --width 16 --height 16 --no-shadows --no-dof --frames 3 --path '" +
                                     path.string() + "' --out '" + (dir / "f.png").string() + "'");
    CHECK(r.exit_code == 1);
    const std::string tail = "1/3 frames";
    const auto error = "\ntessera: cannot write '" + (dir / "f_0001.png").string() + "': Is a directory\n";
    INFO(r.output);
    REQUIRE(r.output.size() > error.size());
    CHECK(r.output.substr(r.output.size() - error.size()) == error);
    CHECK(r.output.find(tail) != std::string::npos);
}

namespace {

/// A PNG's chunks after the signature: type and data.
std::vector<std::pair<std::string, std::vector<std::uint8_t>>> chunks_of(const std::vector<std::uint8_t>& png) {
    std::vector<std::pair<std::string, std::vector<std::uint8_t>>> out;
    for (std::size_t at = 8; at + 12 <= png.size();) {
        const std::size_t n = std::size_t(png[at]) << 24 | std::size_t(png[at + 1]) << 16 | std::size_t(png[at + 2]) << 8 | png[at + 3];
        out.push_back({std::string(png.begin() + std::ptrdiff_t(at + 4), png.begin() + std::ptrdiff_t(at + 8)),
                       std::vector<std::uint8_t>(png.begin() + std::ptrdiff_t(at + 8), png.begin() + std::ptrdiff_t(at + 8 + n))});
        at += 12 + n;
    }
    return out;
}

/// A PNG of these chunks; `before_idat` goes in front of the first IDAT.
std::vector<std::uint8_t> png_of(const std::vector<std::pair<std::string, std::vector<std::uint8_t>>>& chunks) {
    std::vector<std::uint8_t> png = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    for (const auto& [type, data] : chunks) test::chunk(png, type.c_str(), data);
    return png;
}

std::string load_error(const std::filesystem::path& file) {
    try {
        scene::load_png(file, 3);
    } catch (const std::exception& e) {
        return e.what();
    }
    return "<no exception>";
}

}  // namespace

TEST_CASE("load_png checks the chunk stream before decoding", "[hostile][png]") {
    const auto dir = test::temp_dir("hostile-png");
    scene::Image8 image{5, 3, 3, {}};
    for (int i = 0; i < 45; ++i) image.pixels.push_back(std::uint8_t(i * 5));
    const auto good = dir / "good.png";
    scene::save_png(good, image);
    const auto chunks = chunks_of(test::read_bytes(good));
    REQUIRE(chunks.front().first == "IHDR");
    REQUIRE(chunks.back().first == "IEND");
    const auto idat = std::find_if(chunks.begin(), chunks.end(), [](const auto& c) { return c.first == "IDAT"; });
    REQUIRE(idat != chunks.end());

    // Zero-length IDAT chunks are valid PNG; Debian's stb called memcpy from a null pointer on one.
    auto with_empty = chunks;
    with_empty.insert(with_empty.begin() + (idat - chunks.begin()), {"IDAT", {}});
    with_empty.insert(with_empty.end() - 1, {"IDAT", {}});
    const auto empty = dir / "empty-idat.png";
    test::write_bytes(empty, png_of(with_empty));
    CHECK(scene::load_png(empty, 3) == image);

    const auto write = [&](const std::string& name, const std::vector<std::uint8_t>& bytes) {
        test::write_bytes(dir / name, bytes);
        return dir / name;
    };
    std::vector<std::uint8_t> bad_crc = test::read_bytes(good);
    bad_crc[8 + 8 + 13 + 2] ^= 1;  // IHDR's CRC
    const auto crc = write("crc.png", bad_crc);
    CHECK(load_error(crc) == "PNG file '" + crc.string() + "' is corrupt: chunk 0 ('IHDR', at byte 8) has a wrong CRC");

    std::vector<std::uint8_t> bad_name = test::read_bytes(good);
    const std::size_t idat_at = 8 + 25 + 0;  // the chunk after IHDR
    bad_name[idat_at + 4] = 0x01;
    bad_name[idat_at + 5] = 0xff;
    const auto name = write("name.png", bad_name);
    CHECK(load_error(name) == "PNG file '" + name.string() + "' is corrupt: chunk 1 ('\\x01\\xffAT', at byte 33) has a type "
                              "that is not four letters");

    std::vector<std::uint8_t> long_chunk = test::read_bytes(good);
    long_chunk[idat_at] = 0x7f;
    const auto length = write("length.png", long_chunk);
    CHECK(load_error(length).find("is corrupt: chunk 1 ('" + chunks[1].first + "', at byte 33) has a length of") != std::string::npos);

    auto no_data = chunks;
    no_data.erase(std::remove_if(no_data.begin(), no_data.end(), [](const auto& c) { return c.first == "IDAT"; }), no_data.end());
    const auto nothing = write("no-idat.png", png_of(no_data));
    CHECK(load_error(nothing) == "PNG file '" + nothing.string() + "' is corrupt: no IDAT chunk holds image data");

    auto huge = chunks;
    huge.front().second[0] = 0x01;  // width 2^24 + 5
    const auto big = write("big.png", png_of(huge));
    CHECK(load_error(big) == "PNG file '" + big.string() + "' is 16777221 x 3 pixels; 1 .. 16384 are supported");

    auto no_end = test::read_bytes(good);
    no_end.resize(no_end.size() - 12);
    const auto cut = write("cut.png", no_end);
    CHECK(load_error(cut) == "PNG file '" + cut.string() + "' is corrupt: it ends after " + std::to_string(no_end.size()) +
                             " bytes, inside chunk " + std::to_string(chunks.size() - 1) + " (no IEND chunk)");
}

namespace {

/// tessera's output for a rasterize input given as text.
test::CommandResult rasterize_text(const std::filesystem::path& dir, const std::string& text) {
    return test::run_tessera("rasterize '" + write_text(dir, "in.json", text).string() + "'");
}

std::string one_case(const std::string& triangle) {
    return R"({"cases":[{"id":"a","width":4,"height":4,"triangles":[)" + triangle + "]}]}";
}

}  // namespace

TEST_CASE("Values once accepted in silence are errors", "[hostile][silent][cli]") {
    const auto dir = test::temp_dir("hostile-silent");
    struct Case {
        std::string args, says;
    };
    const std::string big = one_case(R"({"v":[[1e39,0,0.5,1],[1,0,0.5,1],[0,1,0.5,1]]})");
    const std::string tiny_w = one_case(R"({"v":[[0,0,0.5,1e-39],[1,0,0.5,1],[0,1,0.5,1]]})");
    const auto garbage = write_text(dir, "path.json", R"({"poses":[{"t":0,"camera":[0,6,-10,0,0]}]} trailing)");
    for (const Case& c :
         {Case{"rasterize '" + write_text(dir, "big.json", big).string() + "'",
               "tessera: case 'a': field 'triangles[0].v': 1e+39 is beyond the range of a float (+-3.4028235e+38)\n"},
          Case{"rasterize '" + write_text(dir, "tiny.json", tiny_w).string() + "'",
               "tessera: case 'a': field 'triangles[0].v': vertex 0: w = 1e-39 is too close to 0: 1 / w is beyond the "
               "range of a float\n"},
          Case{"generate-assets --out '" + dir.string() + "' --seed ''",
               "--seed: '' is not a whole number in decimal digits\nRun with --help for more information.\n"},
          Case{"generate-assets --out '" + dir.string() + "' --seed 0x10",
               "--seed: '0x10' is not a whole number in decimal digits\nRun with --help for more information.\n"},
          Case{"view --dt nan", "--dt: nan is not a finite number\nRun with --help for more information.\n"},
          Case{"view --keys ''", "--keys: the --keys script is empty\nRun with --help for more information.\n"},
          Case{"render --width 8 --height 8 --frames 2 --path '" + garbage.string() + "' --out '" + (dir / "f.png").string() + "'",
               "tessera: camera path " + garbage.string() +
                   ": not valid JSON: [json.exception.parse_error.101] parse error at line 1, column 46: syntax error "
                   "while parsing value - invalid literal; last read: '0]}]} tra'; expected end of input\n"}}) {
        const auto r = test::run_tessera(c.args);
        INFO(c.args);
        CHECK(r.exit_code != 0);
        CHECK(r.output == c.says);
    }
    CHECK(!std::filesystem::exists(dir / "heightmap.png"));
}

TEST_CASE("Errors say what and why", "[hostile][messages][cli]") {
    const auto dir = test::temp_dir("hostile-messages");
    const auto folder = dir / "folder.json";
    std::filesystem::create_directories(folder);
    CHECK(test::run_tessera("rasterize '" + folder.string() + "'").output ==
          "tessera: rasterize: input '" + folder.string() + "' is a folder, not a file\n");
    CHECK(test::run_tessera("render --frames 2 --path '" + folder.string() + "'").output ==
          "tessera: camera path '" + folder.string() + "' is a folder, not a file\n");
    CHECK(rasterize_text(dir, one_case(R"({"v":[[0,1e400,0.5,1],[1,0,0.5,1],[0,1,0.5,1]]})")).output ==
          "tessera: " + (dir / "in.json").string() +
              ": cases[0].triangles[0].v[0][1]: the number '1e400' is beyond the range of a double\n");
    CHECK(rasterize_text(dir, R"({"cases":[{"id":"w","width":18446744073709551615,"height":4,"triangles":[]}]})").output ==
          "tessera: case 'w': field 'width': 18446744073709551615 is outside 1 .. 16384\n");
    const auto width = test::run_tessera("render --width abc");
    CHECK(width.output == "--width: 'abc' is not a whole number in decimal digits\nRun with --help for more information.\n");
    CHECK(test::run_tessera("render --camera 1").output ==
          "tessera: --camera: camera pose '1' has 1 value; expected 5: x,y,z,yaw_deg,pitch_deg\n");
    const auto path = write_text(dir, "path.json", R"({"poses":[{"t":0.1,"camera":[0,6,-10,0,0]},{"t":0.10000000001,"camera":[0,6,-10,0,0]}]})");
    CHECK(test::run_tessera("render --frames 2 --path '" + path.string() + "'").output ==
          "tessera: camera path " + path.string() + ": camera path: pose 1: t = 0.1 does not come after the previous "
          "pose's t = 0.1 (equal as floats)\n");
    // A folder as --out, with and without --frames.
    const auto good = write_text(dir, "p.json", R"({"poses":[{"t":0,"camera":[0,6,-10,0,0]},{"t":1,"camera":[0,6,-10,0,0]}]})");
    const std::string folder_out = "tessera: --out " + dir.string() + "/ names a folder; give a file, such as " +
                                   (dir / "frame.png").string() + "\n";
    CHECK(test::run_tessera("render --frames 2 --path '" + good.string() + "' --out '" + dir.string() + "/'").output == folder_out);
    CHECK(test::run_tessera("render --out '" + dir.string() + "/'").output == folder_out);
    CHECK(!std::filesystem::exists(dir / "_0000.png"));
    // A file where a folder should be: the system's reason, not "does not exist".
    const auto file = write_text(dir, "not-a-folder", "x");
    CHECK(test::run_tessera("render --width 8 --height 8 --assets '" + dir.string() + "'").output.find("heightmap.png' does not exist") !=
          std::string::npos);
    CHECK_THROWS_WITH(scene::load_png(file / "heightmap.png", 1),
                      "PNG file '" + (file / "heightmap.png").string() + "' cannot be read: Not a directory");
}

#if !defined(__SANITIZE_ADDRESS__) && !defined(__SANITIZE_THREAD__)  // they cannot run under ulimit -v
TEST_CASE("Out of memory says what was being allocated and how much", "[hostile][messages][cli]") {
    const auto dir = test::temp_dir("hostile-memory-limit");
    const auto r = test::run_shell("(ulimit -v 1000000; " + test::tessera_command() +
                                   " render --width 16384 --height 16384 --out '" + (dir / "big.png").string() + "') 2>&1");
    CHECK(r.exit_code == 1);
    CHECK(r.output.rfind("tessera: cannot allocate a 16384 x 16384 ", 0) == 0);
    CHECK(r.output.find(" MiB (out of memory)\n") != std::string::npos);
}
#endif

TEST_CASE("Ctrl-C during a path render finishes the frame, says how many are complete, exits 130", "[hostile][interrupt][cli]") {
    const auto dir = test::temp_dir("hostile-interrupt");
    const auto path = write_text(dir, "path.json", R"({"poses":[{"t":0,"camera":[0,6,-10,0,-15]},{"t":1,"camera":[1,6,-10,0,-15]}]})");
    const auto log = dir / "log.txt";
    const pid_t pid = ::fork();
    if (pid == 0) {
        const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        ::dup2(fd, 2);
        const int null = ::open("/dev/null", O_WRONLY);
        ::dup2(null, 1);  // nothing of the test runner's is held open by the child
        const std::string out = (dir / "f.png").string(), p = path.string();
        ::execl(TESSERA_BINARY, TESSERA_BINARY, "render", "--width", "32", "--height", "18", "--no-shadows", "--no-dof",
                "--frames", "1000", "--path",
                p.c_str(), "--out", out.c_str(), static_cast<char*>(nullptr));
        ::_exit(127);
    }
    // However the test ends, the child does not outlive it.
    struct Reaper {
        pid_t pid;
        bool waited = false;
        ~Reaper() {
            if (!waited) {
                ::kill(pid, SIGKILL);
                ::waitpid(pid, nullptr, 0);
            }
        }
    } reaper{pid};
    // Once the first frame is there, Ctrl-C. A sanitized Debug build takes many seconds a frame.
    for (int i = 0; i < 6000 && !std::filesystem::exists(dir / "f_0000.png"); ++i) ::usleep(50000);
    REQUIRE(std::filesystem::exists(dir / "f_0000.png"));
    ::kill(pid, SIGINT);
    int status = 0;
    REQUIRE(::waitpid(pid, &status, 0) == pid);
    reaper.waited = true;
    REQUIRE(WIFEXITED(status));
    CHECK(WEXITSTATUS(status) == 130);
    std::ifstream in(log);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    INFO(text);
    // Every frame it says is complete exists, and nothing else (no temporary file).
    const std::size_t at = text.find("\ninterrupted: ");
    REQUIRE(at != std::string::npos);
    const int complete = std::stoi(text.substr(at + 14));
    CHECK(text.find(" of 1000 frames complete (" + (dir / "f_0000.png").string() + " .. ") != std::string::npos);
    CHECK(int(names_in(dir).size()) == complete + 2);  // the frames, path.json and log.txt
}
