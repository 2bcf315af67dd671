// Builds small TensorFlow Lite flatbuffers for the importer tests, with the
// flatc-generated builder of lib/pose/net/tflite_schema.fbs.
#pragma once

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "tflite_schema_generated.h"

namespace pose_test {

struct Quant {
  std::vector<float> scale;
  std::vector<std::int64_t> zero_point;
  int axis = 0;
};

class TfliteBuilder {
 public:
  TfliteBuilder() { buffers_.push_back(tflite::CreateBuffer(fbb_)); }  // sentinel 0

  // A tensor without data (an activation).
  int tensor(const std::vector<int> &shape, tflite::TensorType type = tflite::TensorType_FLOAT32,
             const std::string &name = "", const Quant &q = {}) {
    return add_tensor(shape, type, 0, name, q);
  }
  int floats(const std::vector<int> &shape, const std::vector<float> &v,
             const std::string &name = "") {
    return add_tensor(shape, tflite::TensorType_FLOAT32, bytes(v), name, {});
  }
  int int32s(const std::vector<int> &shape, const std::vector<std::int32_t> &v,
             const Quant &q = {}) {
    return add_tensor(shape, tflite::TensorType_INT32, bytes(v), "", q);
  }
  int uint8s(const std::vector<int> &shape, const std::vector<std::uint8_t> &v, const Quant &q) {
    return add_tensor(shape, tflite::TensorType_UINT8, bytes(v), "", q);
  }
  int int8s(const std::vector<int> &shape, const std::vector<std::int8_t> &v, const Quant &q) {
    return add_tensor(shape, tflite::TensorType_INT8, bytes(v), "", q);
  }

  void op(int builtin_code, const std::vector<int> &inputs, const std::vector<int> &outputs,
          tflite::BuiltinOptions type = tflite::BuiltinOptions_NONE,
          flatbuffers::Offset<void> options = 0) {
    int index = -1;
    for (std::size_t i = 0; i < code_list_.size(); ++i)
      if (code_list_[i] == builtin_code) index = static_cast<int>(i);
    if (index < 0) {
      index = static_cast<int>(code_list_.size());
      code_list_.push_back(builtin_code);
      codes_.push_back(tflite::CreateOperatorCode(
          fbb_, static_cast<std::int8_t>(builtin_code < 127 ? builtin_code : 127), 0, 1,
          builtin_code));
    }
    ops_.push_back(tflite::CreateOperator(fbb_, index, fbb_.CreateVector(inputs),
                                          fbb_.CreateVector(outputs), type, options));
  }

  flatbuffers::FlatBufferBuilder &fbb() { return fbb_; }

  std::vector<std::uint8_t> finish(const std::vector<int> &inputs, const std::vector<int> &outputs,
                                   std::uint32_t version = 3) {
    auto sg = tflite::CreateSubGraph(fbb_, fbb_.CreateVector(tensors_), fbb_.CreateVector(inputs),
                                     fbb_.CreateVector(outputs), fbb_.CreateVector(ops_),
                                     fbb_.CreateString("main"));
    std::vector<flatbuffers::Offset<tflite::SubGraph>> sgs{sg};
    auto model =
        tflite::CreateModel(fbb_, version, fbb_.CreateVector(codes_), fbb_.CreateVector(sgs),
                            fbb_.CreateString("gst-pose test model"), fbb_.CreateVector(buffers_));
    tflite::FinishModelBuffer(fbb_, model);
    return std::vector<std::uint8_t>(fbb_.GetBufferPointer(),
                                     fbb_.GetBufferPointer() + fbb_.GetSize());
  }

 private:
  template <typename T>
  std::uint32_t bytes(const std::vector<T> &v) {
    fbb_.ForceVectorAlignment(v.size() * sizeof(T), 1, 16);
    auto data =
        fbb_.CreateVector(reinterpret_cast<const std::uint8_t *>(v.data()), v.size() * sizeof(T));
    buffers_.push_back(tflite::CreateBuffer(fbb_, data));
    return static_cast<std::uint32_t>(buffers_.size() - 1);
  }
  int add_tensor(const std::vector<int> &shape, tflite::TensorType type, std::uint32_t buffer,
                 const std::string &name, const Quant &q) {
    flatbuffers::Offset<tflite::QuantizationParameters> qp = 0;
    if (!q.scale.empty())
      qp = tflite::CreateQuantizationParameters(fbb_, 0, 0, fbb_.CreateVector(q.scale),
                                                fbb_.CreateVector(q.zero_point),
                                                tflite::QuantizationDetails_NONE, 0, q.axis);
    const std::string n = name.empty() ? "t" + std::to_string(tensors_.size()) : name;
    tensors_.push_back(tflite::CreateTensor(fbb_, fbb_.CreateVector(shape), type, buffer,
                                            fbb_.CreateString(n), qp));
    return static_cast<int>(tensors_.size() - 1);
  }

  flatbuffers::FlatBufferBuilder fbb_;
  std::vector<flatbuffers::Offset<tflite::Buffer>> buffers_;
  std::vector<flatbuffers::Offset<tflite::Tensor>> tensors_;
  std::vector<flatbuffers::Offset<tflite::Operator>> ops_;
  std::vector<flatbuffers::Offset<tflite::OperatorCode>> codes_;
  std::vector<int> code_list_;
};

}  // namespace pose_test
