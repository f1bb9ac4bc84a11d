// Atomic directory replacement, the directory counterpart of
// io/atomic_file.h: a command that writes a directory of files (a split of
// generated scenes) fills "<dir>.tmp.<pid>" (TemporaryPathFor) and then
// publishes it, so that `dir` is at every instant either the previous
// directory whole or the new one whole, under kill -9 too. Temporaries of
// killed runs are removed by RemoveStaleTemporaryFiles (io/output_files.h).
//
//   const std::string staged = ssli::io::TemporaryPathFor(dir);
//   ... write every file into staged ...
//   if (!ssli::io::PublishDirectory(staged, dir, &error)) return false;
#pragma once

#include <string>

namespace ssli::io {

// Puts the directory `staged` at `dir`. If `dir` exists, the two are
// swapped in one step (renameat2 RENAME_EXCHANGE) and the old tree, now at
// `staged`, is then removed; on a file system without that call, `dir` is
// first renamed aside (a short window in which `dir` is absent). Both must
// be on one file system (TemporaryPathFor guarantees it). False with
// "<dir>: ..." on failure; `staged` is then removed.
bool PublishDirectory(const std::string& staged, const std::string& dir, std::string* error);

}  // namespace ssli::io
