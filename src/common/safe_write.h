#pragma once
// Writing output files without harming what is already there (README
// "Output files"). Every `-o` of the CLI and every library writer goes
// through write_file_safely:
//  - the bytes go to a new file with a unique name (mkstemp) in the target's
//    folder, which is then renamed over the target, so a failed write leaves
//    the target as it was and no one else's file is ever touched;
//  - a target that exists and is not a regular file (directory, device,
//    FIFO, socket) is refused;
//  - a symbolic link is followed: the file it points to is replaced and the
//    link stays; a dangling link is refused;
//  - an existing target keeps its permission bits; a new one gets 0666 minus
//    the umask;
//  - "-" means standard output, for text outputs only (allow_stdout).

#include <cstddef>
#include <filesystem>
#include <span>
#include <string_view>

namespace topomatch {

/// Writes `bytes` to `path` as described above. Throws InputError
/// ("<path>: <reason>", with the system's reason) if the target is refused or
/// the temporary file cannot be created, written, flushed or renamed; the
/// temporary file is removed then. With allow_stdout false, "-" is refused.
void write_file_safely(const std::filesystem::path& path, std::span<const std::byte> bytes, bool allow_stdout = false);
void write_file_safely(const std::filesystem::path& path, std::string_view text, bool allow_stdout = false);

/// The file write_file_safely would replace for `path` (symlinks resolved),
/// after the same checks; for callers that must name it. Throws InputError
/// as write_file_safely does.
std::filesystem::path checked_output_target(const std::filesystem::path& path);

/// True if `path` is "-" (standard output).
inline bool is_stdout_path(const std::filesystem::path& path) { return path == "-"; }

}  // namespace topomatch
