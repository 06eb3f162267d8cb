#include "scene/png_io.hpp"

#include <array>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>

#include <stb/stb_image.h>
#include <stb/stb_image_write.h>

namespace tessera::scene {
namespace {

std::string quoted(const std::filesystem::path& file) { return "'" + file.string() + "'"; }

std::string channel_name(int channels) {
    switch (channels) {
    case 1: return "1 channel (grey)";
    case 2: return "2 channels (grey + alpha)";
    case 3: return "3 channels (RGB)";
    case 4: return "4 channels (RGBA)";
    default: return std::to_string(channels) + " channels";
    }
}

constexpr std::array<unsigned char, 8> png_signature = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};

struct StbFree {
    void operator()(unsigned char* p) const { stbi_image_free(p); }
};

}  // namespace

Image8 load_png(const std::filesystem::path& file, int required_channels) {
    if (required_channels < 1 || required_channels > 4)
        throw std::invalid_argument("load_png(" + quoted(file) + "): required channel count " +
                                    std::to_string(required_channels) + " is not in 1..4");
    std::error_code ec;
    if (!std::filesystem::exists(file, ec))
        throw std::runtime_error("PNG file " + quoted(file) + " does not exist");
    if (std::filesystem::is_directory(file, ec))
        throw std::runtime_error("PNG file " + quoted(file) + " is a directory, not a file");

    std::ifstream in(file, std::ios::binary);
    if (!in) throw std::runtime_error("PNG file " + quoted(file) + " cannot be opened for reading");
    std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)),
                                     std::istreambuf_iterator<char>());
    if (in.bad()) throw std::runtime_error("PNG file " + quoted(file) + " could not be read");
    if (bytes.size() < png_signature.size() ||
        std::memcmp(bytes.data(), png_signature.data(), png_signature.size()) != 0)
        throw std::runtime_error("file " + quoted(file) + " is not a PNG (bad signature, " +
                                 std::to_string(bytes.size()) + " bytes)");
    if (bytes.size() > std::size_t(std::numeric_limits<int>::max()))
        throw std::runtime_error("PNG file " + quoted(file) + " is too large");

    const int length = int(bytes.size());
    if (stbi_is_16_bit_from_memory(bytes.data(), length))
        throw std::runtime_error("PNG file " + quoted(file) +
                                 " has 16 bits per channel; 8 bits are required");

    int width = 0, height = 0, channels = 0;
    std::unique_ptr<unsigned char, StbFree> data(
        stbi_load_from_memory(bytes.data(), length, &width, &height, &channels, 0));
    if (!data) {
        const char* reason = stbi_failure_reason();
        throw std::runtime_error("PNG file " + quoted(file) + " is corrupt or unsupported: " +
                                 (reason ? reason : "unknown decoder error"));
    }
    if (channels != required_channels)
        throw std::runtime_error("PNG file " + quoted(file) + " has " + channel_name(channels) +
                                 "; required: " + channel_name(required_channels));

    Image8 image;
    image.width = width;
    image.height = height;
    image.channels = channels;
    const std::size_t count = std::size_t(width) * std::size_t(height) * std::size_t(channels);
    image.pixels.assign(data.get(), data.get() + count);
    return image;
}

void check_size(const Image8& image, int width, int height, const std::filesystem::path& file) {
    if (image.width != width || image.height != height)
        throw std::runtime_error("image " + quoted(file) + " is " + std::to_string(image.width) +
                                 " x " + std::to_string(image.height) + " but must be " +
                                 std::to_string(width) + " x " + std::to_string(height));
}

void save_png(const std::filesystem::path& file, const Image8& image) {
    if (image.width <= 0 || image.height <= 0)
        throw std::invalid_argument("save_png(" + quoted(file) + "): image size " +
                                    std::to_string(image.width) + " x " +
                                    std::to_string(image.height) + " is not positive");
    if (image.channels < 1 || image.channels > 4)
        throw std::invalid_argument("save_png(" + quoted(file) + "): channel count " +
                                    std::to_string(image.channels) + " is not in 1..4");
    const std::size_t expected =
        std::size_t(image.width) * std::size_t(image.height) * std::size_t(image.channels);
    if (image.pixels.size() != expected)
        throw std::invalid_argument("save_png(" + quoted(file) + "): " +
                                    std::to_string(image.pixels.size()) + " bytes of pixels for " +
                                    std::to_string(image.width) + " x " +
                                    std::to_string(image.height) + " x " +
                                    std::to_string(image.channels) + " (" +
                                    std::to_string(expected) + " expected)");
    if (std::size_t(image.width) * std::size_t(image.channels) >
        std::size_t(std::numeric_limits<int>::max()))
        throw std::invalid_argument("save_png(" + quoted(file) + "): image rows are too wide");

    std::vector<unsigned char> encoded;
    auto append = [](void* context, void* data, int size) {
        auto* out = static_cast<std::vector<unsigned char>*>(context);
        const auto* bytes = static_cast<const unsigned char*>(data);
        out->insert(out->end(), bytes, bytes + size);
    };
    if (!stbi_write_png_to_func(append, &encoded, image.width, image.height, image.channels,
                                image.pixels.data(), image.width * image.channels) ||
        encoded.empty())
        throw std::runtime_error("PNG file " + quoted(file) + " could not be encoded");

    std::ofstream out(file, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error("PNG file " + quoted(file) + " cannot be opened for writing");
    out.write(reinterpret_cast<const char*>(encoded.data()), std::streamsize(encoded.size()));
    out.close();
    if (!out) throw std::runtime_error("PNG file " + quoted(file) + " could not be written");
}

}  // namespace tessera::scene
