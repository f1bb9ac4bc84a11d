// Housekeeping around the outputs that io/atomic_file.h writes: checking an
// output path before long work, and removing the temporaries that killed
// processes left behind.
//
//   if (!ssli::io::CheckWritableFilePath(FLAGS_summary_json, &error)) return Fail(error);
//   ssli::io::RemoveStaleTemporaryFiles(cache_path);  // before writing cache_path
#pragma once

#include <string>

namespace ssli::io {

// Whether WriteFileAtomically(path, ...) can succeed as far as can be told
// up front: path is not a directory and its directory exists and is
// writable. Commands check every output path with it before long work, so
// that a typo in --summary_json fails at once, not after the cache is built.
bool CheckWritableFilePath(const std::string& path, std::string* error);

// Removes "<path>.tmp.<pid>" files (TemporaryPathFor), or whole staged
// directories (io/atomic_directory.h), left by processes that no longer exist (kill -9, power loss:
// a cache's temporary can be hundreds of MB). A temporary of a live process, this one's included,
// is never touched; a pid reused by an unrelated live process keeps its file until a later run.
// Returns the number removed. Called where big outputs are written (caches, checkpoints,
// predictions), not per small file: it lists the directory.
int RemoveStaleTemporaryFiles(const std::string& path);

// The same for every output in `dir` ("<anything>.tmp.<pid>" of dead
// processes): for a command that owns the whole directory (audit, eval) and
// writes files whose names depend on the data (pictures, shards).
int RemoveStaleTemporariesIn(const std::string& dir);

}  // namespace ssli::io
