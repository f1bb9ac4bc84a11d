// Writes scenes' network inputs to a file the PyTorch twin reads
// (bench/pytorch/twin_bench.py), so both sides run on the same batches.
//
// Layout: "SSLIBAT1" | u64 header bytes | JSON header | raw little-endian
// arrays. The header lists, per scene, each array as
// [byte offset from the data start, rows, cols, "f4" | "i4"]: past (N, 60),
// ctrs (N, 2), graph_ctrs (M, 2), graph_feats (M, 2), pre<i>_u / pre<i>_v,
// suc<i>_u / suc<i>_v (i = 0..5), left_u, left_v, right_u, right_v (E, 1),
// and pairs (P, 2) in scene-local actor rows.
//
//   std::string error;
//   if (!WriteBatchFile("batch.bin", scenes, pairs, &error)) LOG(ERROR) << error;
#pragma once

#include <cstdint>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "io/scene_tensors.h"

namespace ssli::nets::bench {

class BatchFileWriter {
 public:
  void AddFloats(nlohmann::json* arrays, const std::string& name, const io::MatrixXfR& m) {
    (*arrays)[name] = {data_.size(), m.rows(), m.cols(), "f4"};
    Append(m.data(), sizeof(float) * m.size());
  }
  void AddInts(nlohmann::json* arrays, const std::string& name, const std::vector<int32_t>& v,
               int cols = 1) {
    (*arrays)[name] = {data_.size(), v.size() / cols, cols, "i4"};
    Append(v.data(), sizeof(int32_t) * v.size());
  }
  const std::string& data() const { return data_; }

 private:
  void Append(const void* p, size_t bytes) {
    data_.append(static_cast<const char*>(p), bytes);
    while (data_.size() % 8 != 0) data_.push_back('\0');
  }
  std::string data_;
};

// pairs[s]: (target, other) scene-local actor rows of scene s.
inline bool WriteBatchFile(const std::string& path,
                           const std::vector<const io::SceneTensors*>& scenes,
                           const std::vector<std::vector<std::pair<int, int>>>& pairs,
                           std::string* error) {
  BatchFileWriter writer;
  nlohmann::json header;
  header["scenes"] = nlohmann::json::array();
  for (size_t s = 0; s < scenes.size(); ++s) {
    const io::SceneTensors& t = *scenes[s];
    nlohmann::json arrays;
    writer.AddFloats(&arrays, "past", t.past);
    writer.AddFloats(&arrays, "ctrs", t.ctrs);
    writer.AddFloats(&arrays, "graph_ctrs", t.graph.ctrs);
    writer.AddFloats(&arrays, "graph_feats", t.graph.feats);
    auto edges = [&](const std::string& name, const io::EdgeList& e) {
      writer.AddInts(&arrays, name + "_u", e.u);
      writer.AddInts(&arrays, name + "_v", e.v);
    };
    for (int i = 0; i < io::kNumDilations; ++i) {
      edges("pre" + std::to_string(i), t.graph.pre[i]);
      edges("suc" + std::to_string(i), t.graph.suc[i]);
    }
    edges("left", t.graph.left);
    edges("right", t.graph.right);
    std::vector<int32_t> flat;
    for (const auto& [a, b] : pairs[s]) {
      flat.push_back(a);
      flat.push_back(b);
    }
    writer.AddInts(&arrays, "pairs", flat, 2);
    header["scenes"].push_back(arrays);
  }
  const std::string json = header.dump();
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) {
    *error = path + ": cannot open for writing";
    return false;
  }
  const uint64_t size = json.size();
  out.write("SSLIBAT1", 8);
  out.write(reinterpret_cast<const char*>(&size), sizeof(size));
  out.write(json.data(), static_cast<std::streamsize>(json.size()));
  out.write(writer.data().data(), static_cast<std::streamsize>(writer.data().size()));
  if (!out) {
    *error = path + ": write failed";
    return false;
  }
  return true;
}

}  // namespace ssli::nets::bench
