// Small purpose-built PAF-shaped networks for tests: a Caffe prototxt +
// caffemodel and an ONNX model, written by hand-encoding the few protobuf
// fields OpenCV's importers read (real OpenPose weights are not available here).
//
// Both networks are: 8x8 average pooling, stride 8 (the PAF nets' output
// stride), then a 1x1 convolution 3 -> C with weights from tiny_weight() /
// tiny_bias(), so any output value is known in closed form from the input.
#pragma once

#include <cstdint>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

namespace tiny {

// Protobuf wire format, just enough for NetParameter and ModelProto.
struct Pb {
  std::string b;
  void varint(uint64_t v) {
    while (v >= 0x80) {
      b += static_cast<char>((v & 0x7f) | 0x80);
      v >>= 7;
    }
    b += static_cast<char>(v);
  }
  void key(int field, int wire) { varint((static_cast<uint64_t>(field) << 3) | wire); }
  Pb &u64(int f, uint64_t v) {
    key(f, 0);
    varint(v);
    return *this;
  }
  Pb &str(int f, const std::string &s) {
    key(f, 2);
    varint(s.size());
    b += s;
    return *this;
  }
  Pb &msg(int f, const Pb &m) { return str(f, m.b); }
  Pb &floats(int f, const std::vector<float> &v) {
    std::string raw(v.size() * 4, '\0');
    std::memcpy(&raw[0], v.data(), raw.size());
    return str(f, raw);
  }
  Pb &packed(int f, const std::vector<int64_t> &v) {
    Pb inner;
    for (int64_t x : v) inner.varint(static_cast<uint64_t>(x));
    return str(f, inner.b);
  }
};

inline float tiny_weight(int c, int k) {
  return 0.01f * static_cast<float>((c % 7) + 1) * (k == 0 ? 1.f : k == 1 ? -0.5f : 0.25f);
}
inline float tiny_bias(int c) { return 0.001f * static_cast<float>(c); }

inline bool write_file(const std::string &path, const std::string &data) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << data;
  return static_cast<bool>(out);
}

// Writes <dir>/<name>.prototxt and <dir>/<name>.caffemodel with `channels`
// outputs (78: BODY_25 layout). weight_channels != channels gives a caffemodel
// that does not match its prototxt.
inline bool write_caffe(const std::string &dir, const std::string &name, int channels,
                        int weight_channels = -1) {
  if (weight_channels < 0) weight_channels = channels;
  std::string proto =
      "name: \"tiny\"\n"
      "input: \"image\"\n"
      "input_dim: 1\ninput_dim: 3\ninput_dim: 368\ninput_dim: 432\n"
      "layer {\n  name: \"pool\"\n  type: \"Pooling\"\n  bottom: \"image\"\n  top: \"pool\"\n"
      "  pooling_param {\n    pool: AVE\n    kernel_size: 8\n    stride: 8\n  }\n}\n"
      "layer {\n  name: \"conv\"\n  type: \"Convolution\"\n  bottom: \"pool\"\n  top: "
      "\"net_output\"\n"
      "  convolution_param {\n    num_output: " +
      std::to_string(channels) + "\n    kernel_size: 1\n  }\n}\n";
  std::vector<float> w, bias;
  for (int c = 0; c < weight_channels; ++c) {
    for (int k = 0; k < 3; ++k) w.push_back(tiny_weight(c, k));
    bias.push_back(tiny_bias(c));
  }
  // BlobProto: shape = 7 (BlobShape.dim = 1, packed), data = 5 (packed float).
  Pb wblob, bblob, wshape, bshape;
  wshape.packed(1, {weight_channels, 3, 1, 1});
  wblob.msg(7, wshape).floats(5, w);
  bshape.packed(1, {weight_channels});
  bblob.msg(7, bshape).floats(5, bias);
  // LayerParameter: name = 1, type = 2, bottom = 3, top = 4, blobs = 7.
  Pb pool, conv, net;
  pool.str(1, "pool").str(2, "Pooling").str(3, "image").str(4, "pool");
  conv.str(1, "conv")
      .str(2, "Convolution")
      .str(3, "pool")
      .str(4, "net_output")
      .msg(7, wblob)
      .msg(7, bblob);
  // NetParameter: name = 1, layer = 100.
  net.str(1, "tiny").msg(100, pool).msg(100, conv);
  return write_file(dir + "/" + name + ".prototxt", proto) &&
         write_file(dir + "/" + name + ".caffemodel", net.b);
}

// Writes an ONNX model (opset 11) with `channels` outputs (44: MPI-15 layout).
inline bool write_onnx(const std::string &path, int channels) {
  auto ints_attr = [](const std::string &name, const std::vector<int64_t> &v) {
    Pb a;  // AttributeProto: name = 1, ints = 8, type = 20 (INTS = 7)
    a.str(1, name);
    for (int64_t x : v) a.u64(8, static_cast<uint64_t>(x));
    a.u64(20, 7);
    return a;
  };
  auto tensor = [](const std::string &name, const std::vector<int64_t> &dims,
                   const std::vector<float> &data) {
    Pb t;  // TensorProto: dims = 1, data_type = 2 (FLOAT = 1), float_data = 4, name = 8
    for (int64_t d : dims) t.u64(1, static_cast<uint64_t>(d));
    t.u64(2, 1).floats(4, data).str(8, name);
    return t;
  };
  auto value_info = [](const std::string &name, const std::vector<int64_t> &dims) {
    Pb shape;
    for (int64_t d : dims) {
      Pb dim;
      if (d > 0)
        dim.u64(1, static_cast<uint64_t>(d));
      else
        dim.str(2, "d");
      shape.msg(1, dim);
    }
    Pb tt, type, vi;
    tt.u64(1, 1).msg(2, shape);
    type.msg(1, tt);
    vi.str(1, name).msg(2, type);
    return vi;
  };
  std::vector<float> w, bias;
  for (int c = 0; c < channels; ++c) {
    for (int k = 0; k < 3; ++k) w.push_back(tiny_weight(c, k));
    bias.push_back(tiny_bias(c));
  }
  Pb pool, conv;  // NodeProto: input = 1, output = 2, name = 3, op_type = 4, attribute = 5
  pool.str(1, "image")
      .str(2, "pool")
      .str(3, "pool")
      .str(4, "AveragePool")
      .msg(5, ints_attr("kernel_shape", {8, 8}))
      .msg(5, ints_attr("strides", {8, 8}));
  conv.str(1, "pool").str(1, "W").str(1, "B").str(2, "out").str(3, "conv").str(4, "Conv").msg(
      5, ints_attr("kernel_shape", {1, 1}));
  Pb graph;  // GraphProto: node = 1, name = 2, initializer = 5, input = 11, output = 12
  graph.msg(1, pool)
      .msg(1, conv)
      .str(2, "tiny")
      .msg(5, tensor("W", {channels, 3, 1, 1}, w))
      .msg(5, tensor("B", {channels}, bias))
      .msg(11, value_info("image", {1, 3, 368, 432}))
      .msg(12, value_info("out", {1, channels, 46, 54}));
  Pb opset, model;  // ModelProto: ir_version = 1, graph = 7, opset_import = 8
  opset.str(1, "").u64(2, 11);
  model.u64(1, 7).msg(7, graph).msg(8, opset);
  return write_file(path, model.b);
}

// Expected output of either tiny net for a uniform input of normalised values x[3].
inline float tiny_expected(int c, const float x[3]) {
  return tiny_weight(c, 0) * x[0] + tiny_weight(c, 1) * x[1] + tiny_weight(c, 2) * x[2] +
         tiny_bias(c);
}

}  // namespace tiny
