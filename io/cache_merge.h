// Joins dataset caches written for consecutive parts of one scene list
// (`ssli label --shard=K/N`: one task of a cluster job array each) into one
// cache: the records of every part, in part order, under the parts' common
// metadata. As the parts hold consecutive runs of the sorted scene files, the
// result is byte for byte the cache of the unsharded run.
//
//   int64_t records = 0;
//   if (!MergeDatasetCaches({"part0/dataset.cache", "part1/dataset.cache"},
//                           "all/dataset.cache", &records, &error)) ...
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace ssli::io {

// False with "<part>: <problem>" for an unreadable or corrupted part, or
// one whose metadata differs from the first part's (written by another
// command or options); the output is then left as it was (atomic write).
bool MergeDatasetCaches(const std::vector<std::string>& parts, const std::string& output,
                        int64_t* records, std::string* error);

// The files of part `shard` of `num_shards` of a sorted scene list: a
// contiguous run, sizes differing by at most one.
std::vector<std::string> ShardOfFiles(const std::vector<std::string>& files, int shard,
                                      int num_shards);

}  // namespace ssli::io
