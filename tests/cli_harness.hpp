// Runs the tessera command, for tests of its command line.
#pragma once

#include <array>
#include <cstdio>
#include <filesystem>
#include <string>

#include <sys/wait.h>

namespace tessera::test {

struct CommandResult {
    int exit_code = -1;
    std::string output;  ///< stdout and stderr together
};

/// Runs `tessera ARGS` through the shell with stderr merged into stdout.
inline CommandResult run_tessera(const std::string& args, const std::string& stdin_file = "") {
    std::string command = std::string("'") + TESSERA_BINARY + "' " + args + " 2>&1";
    if (!stdin_file.empty()) command += " < '" + stdin_file + "'";
    CommandResult r;
    FILE* pipe = popen(command.c_str(), "r");
    if (!pipe) return r;
    std::array<char, 4096> buffer;
    while (std::size_t n = std::fread(buffer.data(), 1, buffer.size(), pipe)) r.output.append(buffer.data(), n);
    const int status = pclose(pipe);
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return r;
}

/// A fresh empty directory under the system's temporary directory.
inline std::filesystem::path temp_dir(const std::string& name) {
    const auto dir = std::filesystem::temp_directory_path() / ("tessera-test-" + name);
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    return dir;
}

}  // namespace tessera::test
