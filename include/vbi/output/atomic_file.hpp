#pragma once
// Result files appear whole or not at all: the text goes to a temporary file next to the
// target, is flushed, and is renamed over it (rename is atomic on POSIX file systems).

#include <filesystem>
#include <string_view>
#include <vector>

namespace vbi {

/// How far a write is made durable before it returns. Flushed: fsync of the file, so it
/// survives a power loss. Renamed: complete or absent after a crash of the process, but a
/// power loss may leave it empty (for many small files that a reader checks and redoes, made
/// durable together afterwards with flush_files).
enum class Durability { Flushed, Renamed };

/// Throws std::runtime_error naming the path and the OS reason.
void write_file_atomically(const std::filesystem::path& path, std::string_view content,
                           Durability durability = Durability::Flushed);
/// Flushes `files` (fdatasync) and the directories they are in (fsync, for the renames): one
/// call after many Renamed writes. Only these files: syncfs, used before, flushed every dirty
/// page of the file system, other programs' included (0.3 s while another process wrote).
/// Throws std::runtime_error naming the first file that could not be flushed.
void flush_files(const std::vector<std::filesystem::path>& files);

}  // namespace vbi
