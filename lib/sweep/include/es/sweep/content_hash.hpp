#pragma once
// What a run key says about its inputs and its code: the content of every input file (not its size
// and mtime) and the identity of the binary computing the result (not the version at configure time).
#include <filesystem>
#include <string>

namespace es::sweep {

/// SHA-256 (hex) of the bytes of `file`. Hashing GB-sized event files on every plan would be slow,
/// so the digest is kept in a side file under `cache_dir` (default user_cache_dir()/hashes), keyed
/// by the file's path, size, inode, mtime and ctime: any write to the file changes its ctime (which
/// no tool can set back), so a file rewritten with its old size and mtime is hashed again.
std::string file_content_hash(const std::filesystem::path& file, const std::filesystem::path& cache_dir = {});

/// The identity of the code computing results: the first 16 hex digits of the SHA-256 of this
/// process's executable (/proc/self/exe), read once. ES_CODE_IDENTITY, when set, replaces it (tests
/// that stand in for a rebuild).
std::string code_identity();

}  // namespace es::sweep
